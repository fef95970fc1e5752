#include "scene/walkability.h"

#include <ATen/ATen.h>

#include "core/error.h"
#include "scene/scene_map.h"

namespace gm {

bool walkableFloor(const SceneMap& map, float x, float y, float margin) {
  return map.walkableDistance(x, y) < -margin;
}

WalkabilityMap::WalkabilityMap(const SceneMap& map, int64_t cells, double extent, double margin)
    : map_(map), cells_(cells), extent_(extent), margin_(static_cast<float>(margin)) {
  GAMMA_CHECK(cells > 0 && extent > 0 && margin >= 0,
              "a walkability map needs cells, an extent and a margin >= 0");
}

at::Tensor WalkabilityMap::sample(const at::Tensor& R_in, const at::Tensor& t_in) const {
  const int64_t N = R_in.size(0), C = cells_;
  GAMMA_CHECK(R_in.dim() == 3 && t_in.numel() == N * 3, "walkability map: frames [N,3,3], [N,1,3]");
  auto R = R_in.to(at::kFloat).contiguous();
  auto t = t_in.to(at::kFloat).reshape({N, 3}).contiguous();
  auto out = at::empty({N, C * C}, at::kFloat);
  const float* r = R.data_ptr<float>();
  const float* o = t.data_ptr<float>();
  float* m = out.data_ptr<float>();
  const double step = extent_ / static_cast<double>(C);
  for (int64_t n = 0; n < N; ++n) {
    const float* Rn = r + 9 * n;  // row-major: Rn[3 * i + j] is world axis i of local axis j
    for (int64_t iy = 0; iy < C; ++iy)
      for (int64_t ix = 0; ix < C; ++ix) {
        const float lx = static_cast<float>((ix + 0.5) * step - 0.5 * extent_);
        const float ly = static_cast<float>((iy + 0.5) * step - 0.5 * extent_);
        const float wx = o[3 * n] + Rn[0] * lx + Rn[1] * ly;
        const float wy = o[3 * n + 1] + Rn[3] * lx + Rn[4] * ly;
        m[n * C * C + iy * C + ix] = walkableFloor(map_, wx, wy, margin_) ? 1.f : -1.f;
      }
  }
  return out;
}

}  // namespace gm
