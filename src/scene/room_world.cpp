#include "scene/room_world.h"

#include <ATen/ATen.h>

#include <cmath>
#include <optional>
#include <random>

#include "core/error.h"
#include "scene/navmesh.h"
#include "scene/rooms.h"
#include "scene/scene_map.h"
#include "scene/scene_mesh.h"
#include "scene/walkability.h"

namespace gm {

struct RoomWorld::Room {
  SceneMesh mesh;
  NavMesh nav;
  SceneMap map;
  std::unique_ptr<WalkabilityMap> floor;
};

namespace {

NavMesh navmeshOf(const std::string& obj, const SceneMesh& mesh, const NavmeshConfig& bake) {
  std::optional<NavMesh> beside = navmeshBeside(obj, bake);
  return beside ? std::move(*beside) : NavMesh::bake(mesh, bake);
}

}  // namespace

RoomWorld::RoomWorld(const std::vector<std::string>& rooms, const PolicyRoomsConfig& c,
                     int64_t map_cells, double map_extent, double map_margin)
    : c_(c), margin_(static_cast<float>(map_margin)) {
  if (rooms.empty()) throw ConfigError("rooms.scenes: no room to train in");
  NavmeshConfig bake;
  bake.agent_radius = c.agent_radius;
  for (const auto& obj : rooms) {
    SceneMesh mesh = loadSceneObj(obj);
    NavMesh nav = navmeshOf(obj, mesh, bake);
    SceneMap map = SceneMap::build(mesh, nav, bake, 0.05);
    rooms_.push_back(
        std::unique_ptr<Room>(new Room{std::move(mesh), std::move(nav), std::move(map), nullptr}));
    if (map_cells > 0)
      rooms_.back()->floor =
          std::make_unique<WalkabilityMap>(rooms_.back()->map, map_cells, map_extent, map_margin);
  }
}

RoomWorld::~RoomWorld() = default;

int RoomWorld::rooms() const {
  return static_cast<int>(rooms_.size());
}

const FloorMapSource* RoomWorld::floor() const {
  return rooms_[current_]->floor.get();
}

EpisodePlacement RoomWorld::place(uint64_t seed, int64_t first, int64_t E, int64_t clones) {
  std::mt19937_64 pick(seed * 6364136223846793005ull + static_cast<uint64_t>(first) + 1);
  current_ = static_cast<int>(pick() % rooms_.size());
  const Room& r = *rooms_[current_];
  const double max_h = 0.25;  // floor points only, not the tops of furniture
  EpisodePlacement p;
  paths_.clear();
  next_.clear();
  for (int64_t e = first; e < first + E; ++e) {
    std::mt19937_64 rng(seed * 2862933555777941757ull + static_cast<uint64_t>(e) * 31 + 7);
    float s[3] = {0, 0, 0}, g[3] = {0, 0, 0};
    NavPath path;
    for (int tries = 0; tries < 200 && path.status != PathStatus::Ok; ++tries) {
      if (!r.nav.randomPoint(rng, s, max_h) || !r.nav.randomPoint(rng, g, max_h))
        throw IoError(r.mesh.source + ": no walkable navmesh point for episodes");
      if (std::hypot(g[0] - s[0], g[1] - s[1]) < c_.min_path) continue;
      path = r.nav.findPath(s, g);
      if (path.status == PathStatus::Ok && path.points.size() < 6) path.status = PathStatus::NoPath;
    }
    if (path.status != PathStatus::Ok)
      throw IoError(r.mesh.source + ": no start-goal pair " + std::to_string(c_.min_path) +
                    " m apart with a path in 200 draws");
    p.start.insert(p.start.end(), {s[0], s[1]});
    p.floor.push_back(s[2]);
    p.facing.push_back(std::atan2(path.points[4] - s[1], path.points[3] - s[0]));
    p.goal.insert(p.goal.end(), {g[0], g[1], g[2]});
    for (int64_t k = 0; k < clones; ++k) {
      paths_.push_back(path.points);
      next_.push_back(1);
    }
  }
  return p;
}

at::Tensor RoomWorld::heading(const at::Tensor& pelvis) {
  const int64_t B = pelvis.size(0);
  GAMMA_CHECK(static_cast<size_t>(B) == paths_.size(), "room world: ", B, " bodies, ",
              paths_.size(), " placed");
  auto pel = pelvis.to(at::kFloat).contiguous();
  const float* q = pel.data_ptr<float>();
  auto out = at::empty({B, 3}, at::kFloat);
  float* h = out.data_ptr<float>();
  for (int64_t b = 0; b < B; ++b) {
    const auto& pts = paths_[b];
    size_t& n = next_[b];
    const size_t last = pts.size() / 3 - 1;
    while (n < last &&
           std::hypot(pts[3 * n] - q[3 * b], pts[3 * n + 1] - q[3 * b + 1]) < c_.waypoint_thresh)
      ++n;
    std::copy(&pts[3 * n], &pts[3 * n] + 3, h + 3 * b);
  }
  return out;
}

at::Tensor RoomWorld::collision(const at::Tensor& feet) const {
  const SceneMap& map = rooms_[current_]->map;
  auto f = feet.to(at::kFloat).contiguous();  // [M,L,F,3]
  const int64_t M = f.size(0), L = f.size(1), F = f.size(2);
  const float* p = f.data_ptr<float>();
  auto out = at::empty({M}, at::kFloat);
  const float cell = 0.1f;
  for (int64_t m = 0; m < M; ++m) {
    double blocked = 0;
    for (int64_t l = 0; l < L; ++l) {
      float x0 = 1e30f, y0 = 1e30f, x1 = -1e30f, y1 = -1e30f;
      for (int64_t k = 0; k < F; ++k) {
        const float* v = p + ((m * L + l) * F + k) * 3;
        x0 = std::min(x0, v[0]), x1 = std::max(x1, v[0]);
        y0 = std::min(y0, v[1]), y1 = std::max(y1, v[1]);
      }
      // The centres of the 0.1 m cells (on the world grid) inside the box.
      for (float y = (std::floor(y0 / cell) + 0.5f) * cell; y <= y1; y += cell)
        for (float x = (std::floor(x0 / cell) + 0.5f) * cell; x <= x1; x += cell)
          if (x >= x0 && y >= y0) blocked += !walkableFloor(map, x, y, margin_);
    }
    out[m] = static_cast<float>(std::exp(-2.0 * blocked / static_cast<double>(L)));
  }
  return out;
}

}  // namespace gm
