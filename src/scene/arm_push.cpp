#include "scene/arm_push.h"

#include <ATen/ATen.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "body/marker_set.h"
#include "core/error.h"
#include "scene/scene_map.h"
#include "scene/scene_search.h"

namespace gm {

ArmChains armChains(const MarkerSet& markers) {
  ArmChains out;
  // The finger and thumb tips lie beyond their markers on the line from the wrist (the
  // limb capsules' tip rule, LimbCapsules::kTipAt).
  static const char* kPoints[] = {"BCEP", "ELB", "ELBIN", "FRM2", "FRM2IN",
                                  "OWR",  "IWR", "FIN",   "THMB"};
  for (const char* side : {"L", "R"}) {
    const std::string s(side);
    ArmChains::Arm a;
    a.shoulder = markers.indexOf(s + "SHO");
    for (const char* p : kPoints)
      if (int64_t i = markers.indexOf(s + p); i >= 0) a.points.push_back(i);
    const int64_t owr = markers.indexOf(s + "OWR"), iwr = markers.indexOf(s + "IWR");
    const int64_t fin = markers.indexOf(s + "FIN"), thmb = markers.indexOf(s + "THMB");
    if (owr >= 0 && fin >= 0) a.tips.push_back({owr, fin});
    if (iwr >= 0 && thmb >= 0) a.tips.push_back({iwr, thmb});
    if (a.shoulder >= 0 && (owr >= 0 || iwr >= 0)) out.arms.push_back(std::move(a));
  }
  return out;
}

namespace {

// One push of one arm of one frame q [K,3]; false when it is clear (or cannot be moved).
bool pushOnce(const SceneMap& map, const ArmChains::Arm& arm, const ArmPushOptions& o,
              float& budget, float* q) {
  const float* sho = q + 3 * arm.shoulder;
  float need = 0, px = 0, py = 0, reach = 0;
  auto consider = [&](float x, float y, float z) {
    const float n = o.clearance - map.obstacleDistance(x, y);
    if (n > need) {
      need = n, px = x, py = y;
      reach = std::sqrt((x - sho[0]) * (x - sho[0]) + (y - sho[1]) * (y - sho[1]) +
                        (z - sho[2]) * (z - sho[2]));
    }
  };
  for (int64_t i : arm.points) consider(q[3 * i], q[3 * i + 1], q[3 * i + 2]);
  for (const auto& t : arm.tips) {
    const float* a = q + 3 * t[0];
    const float* b = q + 3 * t[1];
    for (float f : LimbCapsules::kTipAt)
      consider(a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2]));
  }
  if (need <= 1e-4f || reach < 0.05f || budget <= 0) return false;
  float gx = 0, gy = 0;
  map.obstacleChange(px, py, static_cast<float>(map.cell()), &gx, &gy);
  const float g = std::hypot(gx, gy);
  if (g < 1e-6f) return false;  // no way out known (deep inside, or a ridge)
  const float step = std::min(need, budget);
  budget -= step;
  const float ux = step * gx / g, uy = step * gy / g;
  for (int64_t i : arm.points) {
    float* m = q + 3 * i;
    const float r =
        std::sqrt((m[0] - sho[0]) * (m[0] - sho[0]) + (m[1] - sho[1]) * (m[1] - sho[1]) +
                  (m[2] - sho[2]) * (m[2] - sho[2]));
    const float w = std::min(1.f, r / reach);
    m[0] += w * ux, m[1] += w * uy;
  }
  return true;
}

}  // namespace

int64_t pushArms(const SceneMap& map, const ArmChains& arms, const ArmPushOptions& o,
                 at::Tensor& markers) {
  if (o.clearance <= 0 || arms.arms.empty()) return 0;
  GAMMA_CHECK(markers.dim() == 4 && markers.size(3) == 3 && markers.scalar_type() == at::kFloat &&
                  markers.is_contiguous(),
              "pushArms: markers must be a contiguous float [N,F,K,3] tensor");
  const int64_t rows = markers.size(0) * markers.size(1), K = markers.size(2);
  float* base = markers.data_ptr<float>();
  int64_t moved = 0;
  for (int64_t r = 0; r < rows; ++r) {
    float* q = base + r * K * 3;
    for (const auto& arm : arms.arms) {
      float budget = o.max_push;
      bool any = false;
      for (int it = 0; it < o.iterations; ++it)
        if (pushOnce(map, arm, o, budget, q))
          any = true;
        else
          break;
      moved += any;
    }
  }
  return moved;
}

}  // namespace gm
