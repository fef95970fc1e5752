#include "scene/scene_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "scene/navmesh.h"
#include "scene/scene_config.h"
#include "scene/scene_mesh.h"

namespace gm {

namespace {

constexpr double kInf = 1e20;    // "no target": squared distances stay finite
constexpr double kMargin = 0.5;  // [m] grid beyond the scene's bounds

// 1-D squared distance transform of f (Felzenszwalb & Huttenlocher 2012), in place.
void dt1d(std::vector<double>& f, int n, std::vector<double>& d, std::vector<int>& v,
          std::vector<double>& z) {
  auto cut = [&](int q, int p) {
    return ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * q - 2.0 * p);
  };
  int k = 0;
  v[0] = 0;
  z[0] = -kInf;
  z[1] = kInf;
  for (int q = 1; q < n; ++q) {
    double s = cut(q, v[k]);
    while (s <= z[k]) {
      --k;
      s = cut(q, v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    d[q] = double(q - v[k]) * (q - v[k]) + f[v[k]];
  }
  for (int q = 0; q < n; ++q) f[q] = d[q];
}

struct Crossing {
  float z;
  int sign;  // +1 enters solid going up (down-facing surface), -1 leaves it
};

}  // namespace

std::vector<float> distanceTransform(const std::vector<uint8_t>& target, int nx, int ny) {
  const int n = std::max(nx, ny);
  std::vector<double> f(n), d(n), zz(n + 1), g(static_cast<size_t>(nx) * ny);
  std::vector<int> v(n);
  for (size_t i = 0; i < g.size(); ++i) g[i] = target[i] ? 0.0 : kInf;
  for (int x = 0; x < nx; ++x) {
    for (int y = 0; y < ny; ++y) f[y] = g[static_cast<size_t>(y) * nx + x];
    dt1d(f, ny, d, v, zz);
    for (int y = 0; y < ny; ++y) g[static_cast<size_t>(y) * nx + x] = f[y];
  }
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) f[x] = g[static_cast<size_t>(y) * nx + x];
    dt1d(f, nx, d, v, zz);
    for (int x = 0; x < nx; ++x) g[static_cast<size_t>(y) * nx + x] = f[x];
  }
  std::vector<float> out(g.size());
  for (size_t i = 0; i < g.size(); ++i) out[i] = static_cast<float>(std::sqrt(g[i]));
  return out;
}

SceneMap SceneMap::build(const SceneMesh& scene, const NavMesh& nav, const NavmeshConfig& bake,
                         double cell) {
  GAMMA_CHECK(cell > 0, "SceneMap: cell must be positive");
  SceneMap m;
  m.cell_ = cell;
  m.ox_ = scene.bmin[0] - kMargin;
  m.oy_ = scene.bmin[1] - kMargin;
  m.nx_ = static_cast<int>(std::ceil((scene.bmax[0] - scene.bmin[0] + 2 * kMargin) / cell));
  m.ny_ = static_cast<int>(std::ceil((scene.bmax[1] - scene.bmin[1] + 2 * kMargin) / cell));
  if (static_cast<int64_t>(m.nx_) * m.ny_ > 64ll * 1024 * 1024)
    throw IoError(scene.source + ": scene too large for a " + std::to_string(cell) +
                  " m scene map (raise avoid.map_cell)");
  const int nx = m.nx_, ny = m.ny_;
  const size_t nc = static_cast<size_t>(nx) * ny;
  std::vector<std::vector<Crossing>> cross(nc);
  std::vector<std::vector<std::pair<float, float>>> extra(nc);  // from vertical faces
  auto cx = [&](int i) { return static_cast<float>(m.ox_ + (i + 0.5) * cell); };
  auto cy = [&](int j) { return static_cast<float>(m.oy_ + (j + 0.5) * cell); };
  const float* V = scene.vertices.data();
  for (size_t t = 0; t + 2 < scene.triangles.size(); t += 3) {
    const float* a = V + 3 * scene.triangles[t];
    const float* b = V + 3 * scene.triangles[t + 1];
    const float* c = V + 3 * scene.triangles[t + 2];
    const float e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const float e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const float nz = e1[0] * e2[1] - e1[1] * e2[0];  // twice the signed xy area
    const float nxy = std::hypot(e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2]);
    const float x0 = std::min({a[0], b[0], c[0]}), x1 = std::max({a[0], b[0], c[0]});
    const float y0 = std::min({a[1], b[1], c[1]}), y1 = std::max({a[1], b[1], c[1]});
    const float z0 = std::min({a[2], b[2], c[2]}), z1 = std::max({a[2], b[2], c[2]});
    if (std::abs(nz) > 1e-3f * nxy && std::abs(nz) > 1e-12f) {
      // Vertical ray through every cell centre inside the triangle's projection.
      const int i0 = std::max(0, static_cast<int>(std::ceil((x0 - m.ox_) / cell - 0.5)));
      const int i1 = std::min(nx - 1, static_cast<int>(std::floor((x1 - m.ox_) / cell - 0.5)));
      const int j0 = std::max(0, static_cast<int>(std::ceil((y0 - m.oy_) / cell - 0.5)));
      const int j1 = std::min(ny - 1, static_cast<int>(std::floor((y1 - m.oy_) / cell - 0.5)));
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          const float px = cx(i) - a[0], py = cy(j) - a[1];
          const float u = (px * e2[1] - py * e2[0]) / nz;
          const float w = (e1[0] * py - e1[1] * px) / nz;
          if (u < -1e-6f || w < -1e-6f || u + w > 1 + 1e-6f) continue;
          const float z = a[2] + u * e1[2] + w * e2[2];
          cross[static_cast<size_t>(j) * nx + i].push_back({z, nz > 0 ? -1 : +1});
        }
    }
    if (std::abs(nz) <= 0.2f * nxy && z1 > z0) {
      // Steep face: solid over its height in the cells its edges pass through, sampled a
      // quarter cell behind the face (against its outward normal), so that a face on a
      // cell border marks the cell inside the solid, not the free one beside it.
      const float hx = e1[1] * e2[2] - e1[2] * e2[1], hy = e1[2] * e2[0] - e1[0] * e2[2];
      const float in = static_cast<float>(-0.25 * cell) / std::max(nxy, 1e-12f);
      const float* P[3] = {a, b, c};
      for (int k = 0; k < 3; ++k) {
        const float* p = P[k];
        const float* q = P[(k + 1) % 3];
        const int steps = 1 + static_cast<int>(std::hypot(q[0] - p[0], q[1] - p[1]) / (0.5 * cell));
        for (int s = 0; s <= steps; ++s) {
          const float f = static_cast<float>(s) / steps;
          const int64_t id =
              m.cellIndex(p[0] + f * (q[0] - p[0]) + in * hx, p[1] + f * (q[1] - p[1]) + in * hy);
          if (id >= 0) extra[id].push_back({z0, z1});
        }
      }
    }
  }
  // Solid intervals per cell: parity of the crossings (coplanar duplicates from a shared
  // edge dropped), merged with the steep faces' spans.
  const float zlo = scene.bmin[2], zhi = scene.bmax[2];
  const float band0 = static_cast<float>(nav.minHeight() + bake.max_climb);
  const float band1 = static_cast<float>(nav.minHeight() + bake.agent_height);
  const float low1 = static_cast<float>(nav.minHeight() + kLowTop + cell);
  m.level_ = static_cast<float>(nav.minHeight());
  m.solid_begin_.assign(nc + 1, 0);
  m.blocked_.assign(nc, 0);
  std::vector<uint8_t> blocked_low(nc, 0);
  std::vector<std::pair<float, float>> iv;
  for (size_t id = 0; id < nc; ++id) {
    auto& cr = cross[id];
    std::sort(cr.begin(), cr.end(), [](const Crossing& p, const Crossing& q) {
      return p.z < q.z || (p.z == q.z && p.sign < q.sign);
    });
    std::vector<Crossing> u;
    for (const auto& c : cr)
      if (u.empty() || std::abs(u.back().z - c.z) > 1e-5f || u.back().sign != c.sign)
        u.push_back(c);
    int sum = 0, lowest = 0;
    for (const auto& c : u) lowest = std::min(lowest, sum += c.sign);
    int depth = -lowest;  // solid below the first crossing when it leaves solid
    iv.clear();
    float open = zlo;
    for (const auto& c : u) {
      const int before = depth;
      depth += c.sign;
      if (before <= 0 && depth > 0) open = c.z;
      if (before > 0 && depth <= 0) iv.push_back({open, c.z});
    }
    if (depth > 0) iv.push_back({open, zhi});
    for (const auto& e : extra[id]) iv.push_back(e);
    std::sort(iv.begin(), iv.end());
    std::vector<std::pair<float, float>> merged;
    for (const auto& e : iv) {
      if (!merged.empty() && e.first <= merged.back().second + 1e-4f)
        merged.back().second = std::max(merged.back().second, e.second);
      else
        merged.push_back(e);
    }
    for (const auto& e : merged) {
      m.solid_.insert(m.solid_.end(), {e.first, e.second});
      if (e.second > band0 && e.first < band1) m.blocked_[id] = 1;
      if (e.second > band0 && e.first < low1) blocked_low[id] = 1;
    }
    m.solid_begin_[id + 1] = static_cast<int32_t>(m.solid_.size() / 2);
  }
  // Signed distance fields from cell centres (the boundary lies half a cell out).
  const float half = static_cast<float>(0.5 * cell), fc = static_cast<float>(cell);
  auto signedField = [&](const std::vector<uint8_t>& in) {
    std::vector<uint8_t> out(nc);
    for (size_t i = 0; i < nc; ++i) out[i] = !in[i];
    const auto d_to_in = distanceTransform(in, nx, ny);
    const auto d_to_out = distanceTransform(out, nx, ny);
    std::vector<float> s(nc);
    for (size_t i = 0; i < nc; ++i)
      s[i] = in[i] ? -(d_to_out[i] * fc - half) : d_to_in[i] * fc - half;
    return s;  // < 0 inside
  };
  m.obstacle_ = signedField(m.blocked_);
  m.low_ = signedField(blocked_low);
  std::vector<uint8_t> on_nav(nc);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      float h;
      on_nav[static_cast<size_t>(j) * nx + i] = nav.heightAt(cx(i), cy(j), &h, 1e-3f);
    }
  m.navmesh_ = signedField(on_nav);
  for (auto& v : m.navmesh_) v = std::max(v, 0.f);
  std::vector<uint8_t> walk(nc);
  const float grow = static_cast<float>(bake.agent_radius);
  for (size_t i = 0; i < nc; ++i) walk[i] = !m.blocked_[i] && m.navmesh_[i] <= grow;
  m.walkable_ = signedField(walk);
  return m;
}

int64_t SceneMap::cellIndex(float x, float y) const {
  const int i = static_cast<int>(std::floor((x - ox_) / cell_));
  const int j = static_cast<int>(std::floor((y - oy_) / cell_));
  if (i < 0 || j < 0 || i >= nx_ || j >= ny_) return -1;
  return static_cast<int64_t>(j) * nx_ + i;
}

float SceneMap::sample(const std::vector<float>& f, float x, float y, float outside) const {
  const double u = (x - ox_) / cell_ - 0.5, v = (y - oy_) / cell_ - 0.5;
  if (!(u >= 0 && v >= 0 && u <= nx_ - 1 && v <= ny_ - 1)) return outside;
  const int i = std::min(static_cast<int>(u), nx_ - 2), j = std::min(static_cast<int>(v), ny_ - 2);
  const float fu = static_cast<float>(u - i), fv = static_cast<float>(v - j);
  const float* r0 = &f[static_cast<size_t>(j) * nx_ + i];
  const float* r1 = r0 + nx_;
  return (1 - fv) * ((1 - fu) * r0[0] + fu * r0[1]) + fv * ((1 - fu) * r1[0] + fu * r1[1]);
}

float SceneMap::obstacleDistance(float x, float y) const {
  return sample(obstacle_, x, y, static_cast<float>(kMargin));
}
float SceneMap::obstacleDistance(float x, float y, float z) const {
  return z < level_ + kLowTop ? sample(low_, x, y, static_cast<float>(kMargin))
                              : sample(obstacle_, x, y, static_cast<float>(kMargin));
}
float SceneMap::walkableDistance(float x, float y) const {
  return sample(walkable_, x, y, static_cast<float>(kMargin + 1));
}
float SceneMap::navmeshDistance(float x, float y) const {
  return sample(navmesh_, x, y, static_cast<float>(kMargin + 1));
}

bool SceneMap::insideObstacle(float x, float y, float z, float tol) const {
  if (obstacleDistance(x, y) >= -tol) return false;
  const int64_t id = cellIndex(x, y);
  if (id < 0) return false;
  for (int32_t k = solid_begin_[id]; k < solid_begin_[id + 1]; ++k)
    if (z >= solid_[2 * k] && z <= solid_[2 * k + 1]) return true;
  return false;
}

bool SceneMap::clearLine(float x0, float y0, float x1, float y1, float clearance) const {
  const float want =
      std::min({clearance, obstacleDistance(x0, y0), obstacleDistance(x1, y1)}) - 1e-3f;
  const float len = std::hypot(x1 - x0, y1 - y0);
  const int n = 1 + static_cast<int>(len / (0.5 * cell_));
  for (int i = 0; i <= n; ++i) {
    const float f = static_cast<float>(i) / n;
    if (obstacleDistance(x0 + f * (x1 - x0), y0 + f * (y1 - y0)) < want) return false;
  }
  return true;
}

void SceneMap::obstacleChange(float x, float y, float h, float* gx, float* gy) const {
  *gx = obstacleDistance(x + h, y) - obstacleDistance(x - h, y);
  *gy = obstacleDistance(x, y + h) - obstacleDistance(x, y - h);
}

void SceneMap::pushAway(float& x, float& y, float clearance, float max_move) const {
  const float step = static_cast<float>(cell_);
  float moved = 0;
  while (moved + step <= max_move) {
    const float d = obstacleDistance(x, y);
    if (d >= clearance) return;
    float gx, gy;
    obstacleChange(x, y, step, &gx, &gy);
    const float g = std::hypot(gx, gy);
    if (g < 1e-4f) return;  // no slope: open space
    const float nx = x + step * gx / g, ny = y + step * gy / g;
    if (obstacleDistance(nx, ny) <= d) return;  // a ridge: the middle of a passage
    x = nx, y = ny, moved += step;
  }
}

int64_t SceneMap::obstacleCells() const {
  return std::count(blocked_.begin(), blocked_.end(), 1);
}

int64_t SceneMap::walkableCells() const {
  return std::count_if(walkable_.begin(), walkable_.end(), [](float v) { return v < 0; });
}

}  // namespace gm
