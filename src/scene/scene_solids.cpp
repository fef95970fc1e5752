#include "scene/scene_solids.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "scene/scene_mesh.h"

namespace gm {

namespace {

struct V3 {
  float x, y, z;
};
V3 sub(V3 a, V3 b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
V3 add(V3 a, V3 b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
V3 mul(V3 a, float s) {
  return {a.x * s, a.y * s, a.z * s};
}
float dot(V3 a, V3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
V3 cross(V3 a, V3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
V3 load(const float* p) {
  return {p[0], p[1], p[2]};
}

// Whether the ray o + t d (t > 0) crosses the triangle (Moller-Trumbore).
bool rayHits(V3 o, V3 d, const float* t) {
  const V3 a = load(t), e1 = sub(load(t + 3), a), e2 = sub(load(t + 6), a);
  const V3 pv = cross(d, e2);
  const float det = dot(e1, pv);
  if (std::fabs(det) < 1e-12f) return false;
  const float inv = 1.f / det;
  const V3 s = sub(o, a);
  const float u = dot(s, pv) * inv;
  if (u < 0 || u > 1) return false;
  const V3 q = cross(s, e1);
  const float v = dot(d, q) * inv;
  if (v < 0 || u + v > 1) return false;
  return dot(e2, q) * inv > 0;
}

int find(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace

float pointTriangleDistance(const float pp[3], const float aa[3], const float bb[3],
                            const float cc[3]) {
  const V3 p = load(pp), a = load(aa), b = load(bb), c = load(cc);
  const V3 ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  auto len = [&](V3 q) { return std::sqrt(dot(sub(p, q), sub(p, q))); };
  const float d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return len(a);
  const V3 bp = sub(p, b);
  const float d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return len(b);
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return len(add(a, mul(ab, d1 / (d1 - d3))));
  const V3 cp = sub(p, c);
  const float d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return len(c);
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return len(add(a, mul(ac, d2 / (d2 - d6))));
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return len(add(b, mul(sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6)))));
  const float den = 1.f / (va + vb + vc);
  return len(add(a, add(mul(ab, vb * den), mul(ac, vc * den))));
}

SceneSolids SceneSolids::build(const SceneMesh& m, double walking_level, double max_climb) {
  const int nv = static_cast<int>(m.vertices.size() / 3);
  const int64_t nt = m.numTriangles();
  std::vector<int> parent(nv);
  std::iota(parent.begin(), parent.end(), 0);
  for (int64_t t = 0; t < nt; ++t) {
    const int* f = &m.triangles[3 * t];
    for (int k = 1; k < 3; ++k) parent[find(parent, f[k])] = find(parent, f[0]);
  }
  std::vector<int> solid_of(nv, -1);
  std::vector<Solid> all;
  for (int64_t t = 0; t < nt; ++t) {
    const int* f = &m.triangles[3 * t];
    int& s = solid_of[find(parent, f[0])];
    if (s < 0) {
      s = static_cast<int>(all.size());
      all.emplace_back();
      std::fill(all.back().bmin, all.back().bmin + 3, 1e30f);
      std::fill(all.back().bmax, all.back().bmax + 3, -1e30f);
    }
    Solid& so = all[s];
    for (int k = 0; k < 3; ++k) {
      const float* v = &m.vertices[3 * f[k]];
      so.tris.insert(so.tris.end(), v, v + 3);
      for (int i = 0; i < 3; ++i)
        so.bmin[i] = std::min(so.bmin[i], v[i]), so.bmax[i] = std::max(so.bmax[i], v[i]);
    }
  }
  SceneSolids out;
  for (auto& s : all)
    if (s.bmax[2] > walking_level + max_climb + 1e-4) out.solids_.push_back(std::move(s));
  if (out.solids_.empty()) return out;
  float lo[2] = {1e30f, 1e30f}, hi[2] = {-1e30f, -1e30f};
  for (const auto& s : out.solids_)
    for (int i = 0; i < 2; ++i)
      lo[i] = std::min(lo[i], s.bmin[i]), hi[i] = std::max(hi[i], s.bmax[i]);
  out.ox_ = lo[0], out.oy_ = lo[1];
  out.nx_ = std::max(1, static_cast<int>(std::ceil((hi[0] - lo[0]) / kCell)) + 1);
  out.ny_ = std::max(1, static_cast<int>(std::ceil((hi[1] - lo[1]) / kCell)) + 1);
  std::vector<std::vector<int32_t>> cells(static_cast<size_t>(out.nx_) * out.ny_);
  for (size_t i = 0; i < out.solids_.size(); ++i) {
    const Solid& s = out.solids_[i];
    const int x0 = static_cast<int>((s.bmin[0] - out.ox_) / kCell),
              x1 = static_cast<int>((s.bmax[0] - out.ox_) / kCell);
    const int y0 = static_cast<int>((s.bmin[1] - out.oy_) / kCell),
              y1 = static_cast<int>((s.bmax[1] - out.oy_) / kCell);
    for (int y = y0; y <= std::min(y1, out.ny_ - 1); ++y)
      for (int x = x0; x <= std::min(x1, out.nx_ - 1); ++x)
        cells[static_cast<size_t>(y) * out.nx_ + x].push_back(static_cast<int32_t>(i));
  }
  out.begin_.push_back(0);
  for (const auto& c : cells) {
    out.items_.insert(out.items_.end(), c.begin(), c.end());
    out.begin_.push_back(static_cast<int32_t>(out.items_.size()));
  }
  return out;
}

float SceneSolids::depth(const float p[3]) const {
  if (solids_.empty()) return 0;
  const int x = static_cast<int>(std::floor((p[0] - ox_) / kCell));
  const int y = static_cast<int>(std::floor((p[1] - oy_) / kCell));
  if (x < 0 || y < 0 || x >= nx_ || y >= ny_) return 0;
  const size_t c = static_cast<size_t>(y) * nx_ + x;
  float deepest = 0;
  // A direction off the axes, so that the ray does not run along box edges and faces.
  const V3 dir{0.5773f, 0.4082f, 0.7071f}, o = load(p);
  for (int32_t j = begin_[c]; j < begin_[c + 1]; ++j) {
    const Solid& s = solids_[items_[j]];
    if (p[0] < s.bmin[0] || p[0] > s.bmax[0] || p[1] < s.bmin[1] || p[1] > s.bmax[1] ||
        p[2] < s.bmin[2] || p[2] > s.bmax[2])
      continue;
    const size_t n = s.tris.size() / 9;
    int hits = 0;
    for (size_t t = 0; t < n; ++t) hits += rayHits(o, dir, &s.tris[9 * t]);
    if (!(hits & 1)) continue;
    float d = 1e30f;
    for (size_t t = 0; t < n; ++t)
      d = std::min(
          d, pointTriangleDistance(p, &s.tris[9 * t], &s.tris[9 * t + 3], &s.tris[9 * t + 6]));
    deepest = std::max(deepest, d);
  }
  return deepest;
}

}  // namespace gm
