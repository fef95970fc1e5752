#pragma once
// Grid maps of a scene for the scene-aware search and the scene metrics (Z up, metres),
// baked from the scene mesh and its navmesh on a regular horizontal grid:
// - solid columns: per cell, the height intervals inside scene geometry, from a vertical
//   ray through the cell centre (watertight meshes: a down-facing surface enters solid,
//   an up-facing one leaves it; vertical faces make their cells solid over their height,
//   so that walls without thickness count too);
// - obstacles: cells with solid anywhere in the body's height band above the walking
//   level (max_climb .. agent_height of the navmesh bake), with a signed horizontal
//   distance to them (negative inside);
// - walkable area: floor a foot may stand on = the navmesh grown back by the agent radius
//   its bake eroded, minus obstacle cells, with a signed distance (negative inside).
// One level: the walking level is the navmesh's lowest height (multi-storey scenes are
// measured on their ground floor).
#include <cstdint>
#include <vector>

namespace gm {

struct SceneMesh;
struct NavmeshConfig;
class NavMesh;

class SceneMap {
 public:
  static SceneMap build(const SceneMesh& scene, const NavMesh& nav, const NavmeshConfig& bake,
                        double cell);

  // Bilinear in the cell-centre samples; outside the grid: far outside.
  float obstacleDistance(float x, float y) const;  // [m] > 0 free, < 0 inside an obstacle
  // The same for a point at height z: below kLowTop above the walking level only the
  // solids that reach that low count (a toe under a table top, a shin under a desk is
  // free; the table's legs, a sofa's base or a wall are not); above it, obstacleDistance.
  float obstacleDistance(float x, float y, float z) const;
  static constexpr float kLowTop = 0.3f;           // [m] above the walking level
  float walkableDistance(float x, float y) const;  // [m] < 0 on the walkable area, > 0 off
  float navmeshDistance(float x, float y) const;   // [m] 0 over the navmesh, else to it
  // (x, y, z) is inside an obstacle: more than `tol` inside horizontally, and within one
  // of the cell's solid intervals vertically. The floor is not an obstacle.
  bool insideObstacle(float x, float y, float z, float tol) const;
  // Change of obstacleDistance from -h to +h [m] along x and y: a central difference, 2h
  // times the gradient; it points away from the nearest obstacle (zero in open space).
  void obstacleChange(float x, float y, float h, float* dx, float* dy) const;
  // The segment keeps `clearance` from obstacles (or, near an end already closer, that
  // end's distance), sampled every half cell.
  bool clearLine(float x0, float y0, float x1, float y1, float clearance) const;
  // Moves (x, y) up the obstacle distance, in steps of a cell, by at most `max_move`, until
  // it is `clearance` from obstacles or at a ridge (the middle of a passage).
  void pushAway(float& x, float& y, float clearance, float max_move) const;

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double cell() const { return cell_; }
  int64_t obstacleCells() const;
  int64_t walkableCells() const;

 private:
  float sample(const std::vector<float>& f, float x, float y, float outside) const;
  int64_t cellIndex(float x, float y) const;  // -1 outside the grid

  int nx_ = 0, ny_ = 0;
  double cell_ = 0.05, ox_ = 0, oy_ = 0;
  std::vector<float> obstacle_, walkable_, navmesh_;  // [ny*nx] distance fields
  std::vector<float> low_;  // obstacle distance of solids reaching below kLowTop (+ a cell)
  float level_ = 0;         // walking level (the navmesh's lowest height)
  std::vector<uint8_t> blocked_;
  std::vector<int32_t> solid_begin_;  // [ny*nx+1] offsets into solid_
  std::vector<float> solid_;          // z0, z1 pairs
};

// Euclidean distance [cells] from every cell to the nearest cell where `target` is set
// (Felzenszwalb-Huttenlocher, exact); a large value when no cell is set.
std::vector<float> distanceTransform(const std::vector<uint8_t>& target, int nx, int ny);

}  // namespace gm
