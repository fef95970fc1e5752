#include "scene/scene_search.h"

#include <ATen/ATen.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "body/marker_set.h"
#include "core/error.h"
#include "scene/scene_map.h"

namespace gm {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();

// Deepest penetration [m] of the capsule samples of one frame's markers q [K,3]: the
// capsule's radius less the sample's obstacle distance (<= 0: clear).
float capsuleDepth(const SceneMap& map, const float* q, const LimbCapsules& l, float* closest) {
  float deepest = -1e9f;
  auto at = [&](const std::array<int64_t, 2>& s, float t) {
    const float* a = q + 3 * s[0];
    const float* b = q + 3 * s[1];
    const float d = map.obstacleDistance(a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]),
                                         a[2] + t * (b[2] - a[2]));
    deepest = std::max(deepest, l.radius - d);
    if (closest) *closest = std::min(*closest, d - l.radius);
  };
  for (const auto& s : l.segments)
    for (int i = 1; i <= l.samples; ++i)
      at(s, static_cast<float>(i) / static_cast<float>(l.samples + 1));
  // The finger and thumb tips beyond their markers, on the line from the wrist, and the
  // face beyond the forehead markers, on the line from the back of the head.
  for (const auto& s : l.tips)
    for (float t : LimbCapsules::kTipAt) at(s, t);
  return deepest;
}

}  // namespace

LimbCapsules limbCapsules(const MarkerSet& markers, double radius) {
  LimbCapsules l;
  l.radius = static_cast<float>(radius);
  if (radius <= 0) return l;
  static const char* kPairs[][2] = {
      {"SHO", "BCEP"}, {"BCEP", "ELB"}, {"ELB", "FRM2"}, {"FRM2", "OWR"}, {"ELBIN", "IWR"},
      {"OWR", "FIN"},  {"IWR", "THMB"}, {"FIN", "THMB"}, {"OWR", "IWR"},  {"SHO", "BSH"},
      {"KNE", "TIB"},  {"TIB", "ANK"},  {"ANK", "TOE"},  {"HEE", "TOE"},  {"MT1", "MT5"},
      {"HEE", "MT1"},  {"HEE", "MT5"},  {"MT5", "TOE"},  {"MT1", "TOE"},  {"FHD", "BHD"}};
  // The same pairs on both sides; the finger and thumb tips and the face lie past their
  // markers (FIN, THMB, FHD): sampled beyond them.
  static const char* kTips[][2] = {{"OWR", "FIN"}, {"IWR", "THMB"}, {"BHD", "FHD"}};
  auto add = [&](const auto& pairs, std::vector<std::array<int64_t, 2>>& out) {
    for (const char* side : {"L", "R"})
      for (const auto& p : pairs) {
        const int64_t a = markers.indexOf(std::string(side) + p[0]);
        const int64_t b = markers.indexOf(std::string(side) + p[1]);
        if (a >= 0 && b >= 0) out.push_back({a, b});
      }
  };
  add(kPairs, l.segments);
  add(kTips, l.tips);
  return l;
}

ScenePenetration scenePenetration(const SceneMap& map, const at::Tensor& markers,
                                  const std::vector<int64_t>& feet, const LimbCapsules* limbs) {
  auto mk = markers.to(at::kFloat).contiguous();
  const int64_t B = mk.size(0), K = mk.size(1);
  const float* M = mk.data_ptr<float>();
  ScenePenetration p;
  p.depth.assign(B, 0.f);
  p.off_walkable.assign(B, 0.f);
  for (int64_t b = 0; b < B; ++b) {
    const float* q = M + b * K * 3;
    for (int64_t k = 0; k < K; ++k)
      p.depth[b] =
          std::max(p.depth[b], -map.obstacleDistance(q[3 * k], q[3 * k + 1], q[3 * k + 2]));
    if (limbs && !limbs->segments.empty())
      p.depth[b] = std::max(p.depth[b], capsuleDepth(map, q, *limbs, nullptr));
    for (int64_t k : feet)
      p.off_walkable[b] = std::max(p.off_walkable[b], map.walkableDistance(q[3 * k], q[3 * k + 1]));
  }
  return p;
}

at::Tensor sceneCandidateCost(const SceneJudge& judge, const at::Tensor& markers,
                              const at::Tensor& joints, int first, const ScenePenetration* now,
                              const std::vector<int64_t>* bodies) {
  const SceneMap& map = judge.map;
  const std::vector<int64_t>& feet = judge.feet;
  const AvoidConfig& c = judge.c;
  const LimbCapsules* limbs = judge.limbs;
  auto mk = markers.to(at::kFloat).contiguous();
  auto jt = joints.to(at::kFloat).contiguous();
  const int64_t N = mk.size(0), L = mk.size(1), K = mk.size(2);
  GAMMA_CHECK(jt.size(0) == N && jt.size(1) == L, "sceneCandidateCost: markers and joints differ");
  auto out = at::empty({N});
  float* o = out.data_ptr<float>();
  const float* M = mk.data_ptr<float>();
  const float* J = jt.data_ptr<float>();
  const int64_t J3 = jt.size(2);
  const int64_t blocks = bodies ? static_cast<int64_t>(bodies->size())
                         : now  ? static_cast<int64_t>(now->depth.size())
                                : 1;
  const int64_t per_body = N / std::max<int64_t>(blocks, 1);
  const float clear = static_cast<float>(c.clearance);
  for (int64_t n = 0; n < N; ++n) {
    const int64_t b = bodies ? (*bodies)[n / per_body] : n / per_body;  // the row's body
    // A body that already overlaps may move, as long as it goes no deeper.
    float pen = static_cast<float>(c.penetration_slack);
    float walk = static_cast<float>(c.walkable_slack);
    // The pelvis keeps to the navmesh (baked for the body's clearance): a body that
    // cuts a door's corner ends with a shoulder in the jamb and no way on.
    float pelvis_walk = kInf;  // off unless judged below
    if (now) {
      pen = std::max(pen, now->depth[b]);
      walk = std::max(walk, now->off_walkable[b]);
      if (c.pelvis_slack > 0 && !now->pelvis_off.empty())
        pelvis_walk = std::max(static_cast<float>(c.pelvis_slack), now->pelvis_off[b]);
    }
    bool reject = false;
    float closest = 1e9f;  // smallest obstacle distance of any marker
    float feet_off = 0;    // sum over the new frames of the feet's largest navmesh distance
    for (int64_t f = first; f < L && !reject; ++f) {
      const float* pf = J + ((n * L + f) * J3) * 3;
      if (pelvis_walk < kInf && map.navmeshDistance(pf[0], pf[1]) > pelvis_walk) {
        reject = true;
        break;
      }
      const float* q = M + ((n * L + f) * K) * 3;
      for (int64_t k = 0; k < K; ++k) {
        const float d = map.obstacleDistance(q[3 * k], q[3 * k + 1], q[3 * k + 2]);
        closest = std::min(closest, d);
        if (d < -pen) {
          reject = true;
          break;
        }
      }
      for (int64_t k : feet)
        if (!reject && map.walkableDistance(q[3 * k], q[3 * k + 1]) > walk) reject = true;
      if (c.weight_feet_off_navmesh > 0) {
        float off = 0;
        for (int64_t k : feet) off = std::max(off, map.navmeshDistance(q[3 * k], q[3 * k + 1]));
        feet_off += off;
      }
      if (!reject && limbs && !limbs->segments.empty() &&
          capsuleDepth(map, q, *limbs, &closest) > pen)
        reject = true;
    }
    const float* p = J + ((n * L + L - 1) * J3) * 3;
    float w_clear = static_cast<float>(c.weight_clearance);
    if (c.clearance_fade > 0 && judge.goals) {
      const float* g = judge.goals + 3 * b;
      w_clear *= std::min(
          1.f, std::hypot(p[0] - g[0], p[1] - g[1]) / static_cast<float>(c.clearance_fade));
    }
    o[n] = reject ? kInf
                  : static_cast<float>(c.weight_off_navmesh) * map.navmeshDistance(p[0], p[1]) +
                        w_clear * std::max(0.f, clear - closest) +
                        static_cast<float>(c.weight_feet_off_navmesh) * feet_off /
                            static_cast<float>(std::max<int64_t>(1, L - first));
  }
  return out;
}

void growStuckSlack(ScenePenetration& now, const std::vector<int>& run, const AvoidConfig& a) {
  if (a.stuck_slack <= 0 || a.stuck_slack_max <= 0) return;
  for (size_t k = 0; k < run.size() && k < now.depth.size(); ++k) {
    if (run[k] <= 0) continue;
    const float extra = static_cast<float>(std::min(a.stuck_slack * run[k], a.stuck_slack_max));
    now.depth[k] = std::max(now.depth[k], static_cast<float>(a.penetration_slack) + extra);
    now.off_walkable[k] =
        std::max(now.off_walkable[k], static_cast<float>(a.walkable_slack) + extra);
  }
}

at::Tensor trackCost(const at::Tensor& joints, const float* track,
                     const std::vector<int64_t>& bodies, double weight) {
  auto jt = joints.to(at::kFloat).contiguous();
  const int64_t N = jt.size(0), L = jt.size(1), J3 = jt.size(2);
  GAMMA_CHECK(!bodies.empty() && N % static_cast<int64_t>(bodies.size()) == 0,
              "trackCost: the candidate rows do not split evenly over the bodies");
  const int64_t per_body = N / static_cast<int64_t>(bodies.size());
  auto out = at::empty({N});
  float* o = out.data_ptr<float>();
  const float* J = jt.data_ptr<float>();
  for (int64_t n = 0; n < N; ++n) {
    const float* p = J + ((n * L + L - 1) * J3) * 3;  // pelvis, last frame
    const float* t = track + 3 * bodies[n / per_body];
    o[n] = static_cast<float>(weight) * std::hypot(p[0] - t[0], p[1] - t[1]);
  }
  return out;
}

at::Tensor separationSelect(at::Tensor& cost, const at::Tensor& joints, const at::Tensor& nodes,
                            const at::Tensor& standing, int first, int keep, double min_separation,
                            double personal_space) {
  cost = cost.to(at::kFloat).contiguous();
  auto jt = joints.to(at::kFloat).contiguous();
  auto nd = nodes.to(at::kFloat).contiguous();
  auto st = standing.to(at::kBool).contiguous();
  const int64_t B = cost.size(0), m = cost.size(1), L = jt.size(1), J3 = jt.size(2);
  const int64_t npb = nd.size(1), C = m / npb, F = L - first;
  keep = static_cast<int>(std::min<int64_t>(keep, m));
  float* cs = cost.data_ptr<float>();
  const float* J = jt.data_ptr<float>();
  const float* P0 = nd.data_ptr<float>();  // [B,npb,2]
  const bool* S = st.data_ptr<bool>();
  const float sep = static_cast<float>(min_separation);
  const float space = static_cast<float>(personal_space);
  // Where every body may be in each new frame: its kept nodes standing until it has
  // chosen, then its chosen candidates (any of them may end up on its traced path).
  std::vector<std::vector<float>> paths(B);  // per body: (#paths * F * 2)
  for (int64_t b = 0; b < B; ++b)
    for (int64_t j = 0; j < npb; ++j)
      for (int64_t f = 0; f < F; ++f)
        paths[b].insert(paths[b].end(), {P0[(b * npb + j) * 2], P0[(b * npb + j) * 2 + 1]});
  auto pel = [&](int64_t n, int64_t f) { return J + ((n * L + first + f) * J3) * 3; };
  auto sel = at::empty({B * keep}, at::kLong);
  int64_t* out = sel.data_ptr<int64_t>();
  // Body b's clear candidates (up to `keep`, cheapest first) against every other body's
  // paths as they stand.
  std::vector<std::vector<int64_t>> orders(B);
  auto clearOnes = [&](int64_t b) {
    std::vector<int64_t> ok;
    const float* cb = cs + b * m;
    for (int64_t i : orders[b]) {
      if (std::isinf(cb[i])) break;
      const int64_t n = b * m + i;
      const float* from = &P0[(b * npb + i / C) * 2];  // the candidate's parent node
      bool clear = true;
      for (int64_t o = 0; o < B && clear; ++o) {
        if (o == b) continue;
        const auto& po = paths[o];
        for (size_t q0 = 0; q0 < po.size() && clear; q0 += 2 * F) {
          const float now = std::hypot(from[0] - po[q0], from[1] - po[q0 + 1]);
          float dmin = 1e9f, end = 0;
          for (int64_t f = 0; f < F; ++f) {
            const float* p = pel(n, f);
            end = std::hypot(p[0] - po[q0 + 2 * f], p[1] - po[q0 + 2 * f + 1]);
            dmin = std::min(dmin, end);
          }
          if (dmin < sep && dmin < now) clear = false;
          // Personal space, judged where the primitive ends: bodies stop short of each
          // other there, which leaves the frames in between room to sway (a body held
          // at exactly the separation between two others could not move at all: every
          // candidate's pelvis sways a centimetre or two towards one of them).
          if (end < space && end < now) clear = false;
        }
      }
      if (clear) ok.push_back(i);
      if (static_cast<int>(ok.size()) == keep) break;
    }
    return ok;
  };
  auto take = [&](int64_t b, const std::vector<int64_t>& ok) {
    for (int k = 0; k < keep; ++k)
      out[b * keep + k] = b * m + ok[std::min<size_t>(k, ok.size() - 1)];
    paths[b].clear();
    for (int64_t i : ok)
      for (int64_t f = 0; f < F; ++f) {
        const float* p = pel(b * m + i, f);
        paths[b].insert(paths[b].end(), {p[0], p[1]});
      }
  };
  std::vector<int64_t> refused;  // bodies with finite candidates that all came too close
  for (int64_t b = 0; b < B; ++b) {
    float* cb = cs + b * m;
    orders[b].resize(m);
    std::iota(orders[b].begin(), orders[b].end(), 0);
    std::stable_sort(orders[b].begin(), orders[b].end(),
                     [&](int64_t x, int64_t y) { return cb[x] < cb[y]; });
    const std::vector<int64_t> ok = S[b] ? std::vector<int64_t>{} : clearOnes(b);
    if (ok.empty()) {
      if (!S[b] && !std::isinf(cb[orders[b][0]])) refused.push_back(b);
      for (int k = 0; k < keep; ++k) out[b * keep + k] = b * m + orders[b][0];
      continue;  // it stands (for now): its paths stay its nodes' places
    }
    take(b, ok);
  }
  // A second pass for the refused: the bodies after one in the order were judged as if
  // they stood where they are, though many of them walk on (a body behind another in a
  // queue refused every step towards the other's place now). Against what every other
  // body has chosen since, some of its candidates are clear; each one taken is judged
  // against everything chosen before it, so every pair still keeps the separation.
  for (int64_t b : refused) {
    const std::vector<int64_t> ok = clearOnes(b);
    if (ok.empty())
      cs[b * m + orders[b][0]] = kInf;  // stands
    else
      take(b, ok);
  }
  return sel;
}

}  // namespace gm
