#include "scene/rooms.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>

#include "core/error.h"
#include "core/fs.h"
#include "scene/navmesh.h"

namespace gm {

namespace {

// Draws that are the same with every standard library (std::uniform_*_distribution is not).
class Draw {
 public:
  Draw(uint64_t seed, int index) {
    uint64_t z = seed * 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(index) + 1;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    rng_.seed(z ^ (z >> 31));
  }
  double uniform(double a, double b) { return a + (b - a) * ((rng_() >> 11) * 0x1.0p-53); }
  int integer(int a, int b) {  // in [a, b]
    return a + static_cast<int>(uniform(0, 1) * (b - a + 1) * (1 - 1e-12));
  }

 private:
  std::mt19937_64 rng_;
};

struct FurnitureKind {
  const char* type;
  double weight;
  double len_min, len_max, dep_min, dep_max, h_min, h_max;  // [m]
  int wall;  // 0 free standing; 1 long side against a wall; 2 short side (a bed's head)
};
constexpr FurnitureKind kKinds[] = {
    {"bed", 0.15, 1.9, 2.1, 0.9, 1.6, 0.45, 0.55, 2},
    {"sofa", 0.12, 1.6, 2.2, 0.8, 0.95, 0.75, 0.85, 1},
    {"cabinet", 0.18, 0.5, 1.2, 0.4, 0.6, 1.2, 2.0, 1},
    {"table", 0.20, 0.8, 1.6, 0.6, 0.9, 0.72, 0.78, 0},
    {"chair", 0.35, 0.42, 0.5, 0.42, 0.5, 0.85, 0.95, 0},
};

struct Rect {
  float x0, y0, x1, y1;
};
bool overlaps(const Rect& a, const Rect& b, float margin) {
  return a.x0 < b.x1 + margin && b.x0 < a.x1 + margin && a.y0 < b.y1 + margin &&
         b.y0 < a.y1 + margin;
}

// The free floor on a 5 cm grid: cells whose centre is at least the agent radius from the
// walls and from every box.
class FloorGrid {
 public:
  FloorGrid(float W, float D, float r) : r_(r) {
    nx_ = static_cast<int>(std::ceil(W / kCell));
    ny_ = static_cast<int>(std::ceil(D / kCell));
    blocked_.assign(static_cast<size_t>(nx_) * ny_, 0);
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) {
        const float x = (i + 0.5f) * kCell, y = (j + 0.5f) * kCell;
        if (x < r || y < r || x > W - r || y > D - r) blocked_[idx(i, j)] = 1;
      }
  }
  // The grid with `b` (grown by the radius) blocked as well.
  FloorGrid with(const Rect& b) const {
    FloorGrid g = *this;
    const int i0 = std::max(0, static_cast<int>((b.x0 - r_) / kCell) - 1);
    const int i1 = std::min(nx_ - 1, static_cast<int>((b.x1 + r_) / kCell) + 1);
    const int j0 = std::max(0, static_cast<int>((b.y0 - r_) / kCell) - 1);
    const int j1 = std::min(ny_ - 1, static_cast<int>((b.y1 + r_) / kCell) + 1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const float x = (i + 0.5f) * kCell, y = (j + 0.5f) * kCell;
        const float dx = std::max({b.x0 - x, 0.f, x - b.x1}),
                    dy = std::max({b.y0 - y, 0.f, y - b.y1});
        if (dx * dx + dy * dy < r_ * r_) g.blocked_[idx(i, j)] = 1;
      }
    return g;
  }
  int64_t freeCells() const { return std::count(blocked_.begin(), blocked_.end(), 0); }
  // Marks (1) the cells reachable from the first point; empty when any point is not reachable.
  std::vector<uint8_t> reach(const std::vector<std::pair<float, float>>& pts) const {
    std::vector<uint8_t> seen(blocked_.size(), 0);
    std::vector<int> stack;
    const int s = cellOf(pts.at(0).first, pts[0].second);
    if (s < 0 || blocked_[s]) return {};
    stack.push_back(s);
    seen[s] = 1;
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      const int i = c % nx_, j = c / nx_;
      const int nb[4][2] = {{i - 1, j}, {i + 1, j}, {i, j - 1}, {i, j + 1}};
      for (const auto& q : nb) {
        if (q[0] < 0 || q[1] < 0 || q[0] >= nx_ || q[1] >= ny_) continue;
        const int k = idx(q[0], q[1]);
        if (!seen[k] && !blocked_[k]) seen[k] = 1, stack.push_back(k);
      }
    }
    for (const auto& p : pts) {
      const int c = cellOf(p.first, p.second);
      if (c < 0 || !seen[c]) return {};
    }
    return seen;
  }
  // Free cells within `d` [m] of a cell marked in `seen` (from reach() on a grid of the same
  // room, e.g. one with a larger radius): the floor that a body centred on those cells covers.
  int64_t covered(const std::vector<uint8_t>& seen, float d) const {
    const int k = static_cast<int>(d / kCell + 1e-4f);
    const float d2 = (d / kCell) * (d / kCell) + 1e-4f;
    std::vector<uint8_t> mark(blocked_.size(), 0);
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) {
        if (!seen[idx(i, j)]) continue;
        for (int b = std::max(0, j - k); b <= std::min(ny_ - 1, j + k); ++b)
          for (int a = std::max(0, i - k); a <= std::min(nx_ - 1, i + k); ++a)
            if ((a - i) * (a - i) + (b - j) * (b - j) <= d2) mark[idx(a, b)] = 1;
      }
    int64_t n = 0;
    for (size_t c = 0; c < mark.size(); ++c) n += mark[c] && !blocked_[c];
    return n;
  }
  static constexpr float kCell = 0.05f;

 private:
  int idx(int i, int j) const { return j * nx_ + i; }
  int cellOf(float x, float y) const {
    const int i = static_cast<int>(x / kCell), j = static_cast<int>(y / kCell);
    return i < 0 || j < 0 || i >= nx_ || j >= ny_ ? -1 : idx(i, j);
  }
  float r_;
  int nx_ = 0, ny_ = 0;
  std::vector<uint8_t> blocked_;
};

float wallLength(int wall, float W, float D) {
  return wall % 2 == 0 ? W : D;
}

// The point 0.5 m inside the middle of a door, and the strip in front of it kept free.
std::pair<float, float> doorFront(const RoomDoor& d, float W, float D) {
  const float m = 0.5f * (d.from + d.to), in = 0.5f;
  switch (d.wall) {
    case 0:
      return {m, in};
    case 1:
      return {W - in, m};
    case 2:
      return {m, D - in};
    default:
      return {in, m};
  }
}
Rect doorClearance(const RoomDoor& d, float W, float D) {
  const float deep = 0.9f;
  switch (d.wall) {
    case 0:
      return {d.from, 0, d.to, deep};
    case 1:
      return {W - deep, d.from, W, d.to};
    case 2:
      return {d.from, D - deep, d.to, D};
    default:
      return {0, d.from, deep, d.to};
  }
}

void addWalls(RandomRoom& room, const RoomsOptions& o) {
  const float W = room.width, D = room.depth, t = static_cast<float>(o.wall_thickness),
              h = static_cast<float>(o.wall_height);
  for (int wall = 0; wall < 4; ++wall) {
    // South and north walls span the corners; east and west fit between them.
    const float lo = wall % 2 == 0 ? -t : 0, hi = wall % 2 == 0 ? wallLength(wall, W, D) + t : D;
    std::vector<std::pair<float, float>> gaps;
    for (const auto& d : room.doors)
      if (d.wall == wall) gaps.emplace_back(d.from, d.to);
    std::sort(gaps.begin(), gaps.end());
    float a = lo;
    gaps.emplace_back(hi, hi);
    for (const auto& g : gaps) {
      if (g.first > a) {
        const float b = g.first;
        switch (wall) {
          case 0:
            addBox(room.mesh, a, -t, 0, b, 0, h);
            break;
          case 1:
            addBox(room.mesh, W, a, 0, W + t, b, h);
            break;
          case 2:
            addBox(room.mesh, a, D, 0, b, D + t, h);
            break;
          default:
            addBox(room.mesh, -t, a, 0, 0, b, h);
            break;
        }
      }
      a = g.second;
    }
  }
}

// One piece at a random place: against a wall (flush with its inner face) or anywhere.
Rect placePiece(Draw& dr, const FurnitureKind& k, float len, float dep, float W, float D) {
  if (k.wall == 0) {
    const bool turn = dr.uniform(0, 1) < 0.5;
    const float a = turn ? dep : len, b = turn ? len : dep;
    const float x = static_cast<float>(dr.uniform(0, std::max(0.f, W - a)));
    const float y = static_cast<float>(dr.uniform(0, std::max(0.f, D - b)));
    return {x, y, x + a, y + b};
  }
  const int wall = dr.integer(0, 3);
  // Extent along the wall and away from it.
  const float along = k.wall == 1 ? len : dep, away = k.wall == 1 ? dep : len;
  const float L = wallLength(wall, W, D);
  const float s = static_cast<float>(dr.uniform(0, std::max(0.f, L - along)));
  switch (wall) {
    case 0:
      return {s, 0, s + along, away};
    case 1:
      return {W - away, s, W, s + along};
    case 2:
      return {s, D - away, s + along, D};
    default:
      return {0, s, away, s + along};
  }
}

}  // namespace

void checkRoomsOptions(const RoomsOptions& o) {
  auto need = [](bool ok, const char* key, const std::string& what) {
    if (!ok) throw ConfigError(std::string("rooms: ") + key + ": expected " + what);
  };
  need(o.count >= 1 && o.count <= 10000, "count", "1 to 10000 rooms");
  need(o.side_min >= 1.5 && o.side_min <= 50, "side_min", "1.5 to 50 m");
  need(o.side_max >= o.side_min && o.side_max <= 50, "side_max", "side_min to 50 m");
  need(o.furniture_max >= 0 && o.furniture_max <= 200, "furniture_max", "0 to 200 pieces");
  need(o.doors_min >= 1 && o.doors_min <= 4, "doors_min", "1 to 4");
  need(o.doors_max >= o.doors_min && o.doors_max <= 4, "doors_max", "doors_min to 4");
  need(o.agent_radius >= 0.05 && o.agent_radius <= 0.5, "agent_radius", "0.05 to 0.5 m");
  need(o.min_reachable > 0 && o.min_reachable <= 1, "min_reachable", "a share in (0, 1]");
  need(o.passage_width == 0 ||
           (o.passage_width > 2 * (o.agent_radius + 0.05) && o.passage_width <= 0.9),
       "passage_width", "0 (off) or more than 2 (agent_radius + 0.05) m, up to 0.9 m");
  need(o.wall_height >= 0.5 && o.wall_height <= 10, "wall_height", "0.5 to 10 m");
  need(o.wall_thickness >= 0.02 && o.wall_thickness <= 1, "wall_thickness", "0.02 to 1 m");
}

RandomRoom makeRandomRoom(const RoomsOptions& o, int index) {
  checkRoomsOptions(o);
  Draw dr(o.seed, index);
  RandomRoom room;
  room.width = static_cast<float>(dr.uniform(o.side_min, o.side_max));
  room.depth = static_cast<float>(dr.uniform(o.side_min, o.side_max));
  const float W = room.width, D = room.depth, r = static_cast<float>(o.agent_radius);
  char name[96];
  std::snprintf(name, sizeof(name), "random room %d (seed %llu)", index,
                static_cast<unsigned long long>(o.seed));
  room.mesh.source = name;

  // Doors on distinct walls, 0.8-1.0 m wide, at least 0.2 m from the corners.
  std::vector<int> walls = {0, 1, 2, 3};
  for (int i = 3; i > 0; --i) std::swap(walls[i], walls[dr.integer(0, i)]);
  const int n_doors = dr.integer(o.doors_min, o.doors_max);
  for (int wall : walls) {
    if (static_cast<int>(room.doors.size()) == n_doors) break;
    const float width = static_cast<float>(dr.uniform(0.8, 1.0)), L = wallLength(wall, W, D);
    if (L < width + 0.4f) continue;
    const float from = static_cast<float>(dr.uniform(0.2, L - 0.2 - width));
    room.doors.push_back({wall, from, from + width});
  }
  if (room.doors.empty())
    throw ConfigError(std::string(name) +
                      ": no wall is long enough for a door (side_min too small)");

  // The free floor: farther than the agent radius from walls and boxes, a little stricter
  // than the bake (5 cm more radius: Recast's voxels close passages that are just as wide as
  // the agent). A piece is kept only while the doors reach that floor (min_reachable of it);
  // with a passage width, by a body that wide: every floor cell (here at the agent radius
  // itself, all the navmesh may hold) lies within half the width of a centre that far from
  // everything (the `wide` grid) joined to the doors, so no narrower passage or niche is left
  // behind. Without one, `wide` is the floor grid itself.
  const bool passage = o.passage_width > 0;
  const float rf = passage ? r : r + 0.05f;
  const float rw = passage ? static_cast<float>(0.5 * o.passage_width) : rf;
  const float sweep = passage ? rw : 0;
  FloorGrid grid(W, D, rf), wide(W, D, rw);
  std::vector<std::pair<float, float>> fronts;
  for (const auto& d : room.doors) fronts.push_back(doorFront(d, W, D));
  const int64_t free0 = grid.freeCells();

  // Pieces: between half of furniture_max and furniture_max are drawn; each is kept where it
  // fits (20 places tried) without cutting the free floor apart.
  double total_w = 0;
  for (const auto& k : kKinds) total_w += k.weight;
  room.furniture_tried =
      o.furniture_max == 0 ? 0 : dr.integer((o.furniture_max + 1) / 2, o.furniture_max);
  std::vector<Rect> placed;
  for (int p = 0; p < room.furniture_tried; ++p) {
    double u = dr.uniform(0, total_w);
    const FurnitureKind* kind = &kKinds[0];
    for (const auto& k : kKinds) {
      kind = &k;
      if ((u -= k.weight) < 0) break;
    }
    const float len = static_cast<float>(dr.uniform(kind->len_min, kind->len_max));
    const float dep = static_cast<float>(dr.uniform(kind->dep_min, kind->dep_max));
    const float h = static_cast<float>(dr.uniform(kind->h_min, kind->h_max));
    for (int attempt = 0; attempt < 20; ++attempt) {
      const Rect b = placePiece(dr, *kind, len, dep, W, D);
      if (b.x0 < -1e-4f || b.y0 < -1e-4f || b.x1 > W + 1e-4f || b.y1 > D + 1e-4f) continue;
      bool clash = false;
      for (const Rect& q : placed) clash = clash || overlaps(b, q, 0.02f);
      for (const auto& d : room.doors) clash = clash || overlaps(b, doorClearance(d, W, D), 0);
      if (clash) continue;
      FloorGrid next = grid.with(b), next_wide = wide.with(b);
      const std::vector<uint8_t> seen = next_wide.reach(fronts);
      if (seen.empty() || next.covered(seen, sweep) < o.min_reachable * next.freeCells()) continue;
      grid = std::move(next);
      wide = std::move(next_wide);
      placed.push_back(b);
      room.furniture.push_back({kind->type, {b.x0, b.y0, 0}, {b.x1, b.y1, h}});
      break;
    }
  }
  const double cell2 = FloorGrid::kCell * FloorGrid::kCell;
  room.free_area = grid.freeCells() * cell2;
  const std::vector<uint8_t> seen = wide.reach(fronts);
  const int64_t reach = seen.empty() ? -1 : grid.covered(seen, sweep);
  if (reach < 0 || free0 <= 0)
    throw CheckError(std::string(name) + ": the doors are not connected (a gamma bug)");
  room.reachable = static_cast<double>(reach) / static_cast<double>(grid.freeCells());

  const float t = static_cast<float>(o.wall_thickness);
  addBox(room.mesh, -t, -t, -0.1f, W + t, D + t, 0);  // the floor slab under the walls
  addWalls(room, o);
  for (const auto& f : room.furniture)
    addBox(room.mesh, f.min[0], f.min[1], f.min[2], f.max[0], f.max[1], f.max[2]);
  computeBounds(room.mesh);
  validateScene(room.mesh);
  return room;
}

std::string navmeshBesidePath(const std::string& obj) {
  const std::filesystem::path p(obj);
  return (p.parent_path() / (p.stem().string() + ".nav.bin")).string();
}

std::optional<NavMesh> navmeshBeside(const std::string& obj, const NavmeshConfig& bake) {
  const std::string path = navmeshBesidePath(obj);
  if (!std::filesystem::exists(path)) return std::nullopt;
  NavMesh n = NavMesh::load(path);  // a damaged file is an error naming it, as in populate
  if (n.bakedFor(bake)) return n;
  return std::nullopt;
}

RoomsWritten writeRandomRooms(const RoomsOptions& o, const std::string& dir) {
  checkRoomsOptions(o);
  std::filesystem::create_directories(dir);
  NavmeshConfig bake;
  bake.agent_radius = o.agent_radius;
  nlohmann::ordered_json j;
  j["generator"] = "gamma scene rooms";
  j["options"] = {{"count", o.count},
                  {"seed", o.seed},
                  {"side_min", o.side_min},
                  {"side_max", o.side_max},
                  {"furniture_max", o.furniture_max},
                  {"doors_min", o.doors_min},
                  {"doors_max", o.doors_max},
                  {"agent_radius", o.agent_radius},
                  {"min_reachable", o.min_reachable},
                  {"passage_width", o.passage_width}};
  j["rooms"] = nlohmann::ordered_json::array();
  RoomsWritten w;
  for (int i = 0; i < o.count; ++i) {
    const RandomRoom room = makeRandomRoom(o, i);
    char stem[32];
    std::snprintf(stem, sizeof(stem), "room_%03d", i);
    const std::string obj = (std::filesystem::path(dir) / (std::string(stem) + ".obj")).string();
    const std::string nav = navmeshBesidePath(obj);
    writeSceneObj(obj, room.mesh);
    const NavMesh nm = NavMesh::bake(room.mesh, bake);
    if (nm.numPolygons() == 0) throw IoError(obj + ": the floor yields no navmesh");
    nm.save(nav);
    nlohmann::ordered_json r;
    r["obj"] = std::string(stem) + ".obj";
    r["navmesh"] = std::filesystem::path(nav).filename().string();
    r["width_m"] = room.width;
    r["depth_m"] = room.depth;
    r["free_area_m2"] = room.free_area;
    r["reachable_share"] = room.reachable;
    r["furniture_tried"] = room.furniture_tried;
    r["doors"] = nlohmann::ordered_json::array();
    static const char* kWall[] = {"south", "east", "north", "west"};
    for (const auto& d : room.doors)
      r["doors"].push_back({{"wall", kWall[d.wall]}, {"from_m", d.from}, {"to_m", d.to}});
    r["furniture"] = nlohmann::ordered_json::array();
    for (const auto& f : room.furniture)
      r["furniture"].push_back({{"type", f.type},
                                {"min", {f.min[0], f.min[1], f.min[2]}},
                                {"max", {f.max[0], f.max[1], f.max[2]}}});
    j["rooms"].push_back(r);
    w.objs.push_back(obj);
    w.navmeshes.push_back(nav);
  }
  w.json = (std::filesystem::path(dir) / "rooms.json").string();
  writeFileAtomic(w.json, j.dump(2) + "\n");
  return w;
}

}  // namespace gm
