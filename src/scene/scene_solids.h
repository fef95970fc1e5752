#pragma once
// The scene mesh's solids, to judge bodies against the scene itself rather than the
// search's grid map (scene_map.h): each connected component of the triangle mesh (by
// shared vertex indices, as an OBJ object shares its vertices) is one closed solid. A
// point is inside a solid when a ray from it crosses the solid's surface an odd number
// of times; its depth is its distance to that surface. Solids whose top is at most
// max_climb above the walking level (floor slabs, low steps) are floor, not obstacles:
// feet below the floor are measured on their own (populate's feet_below).
#include <cstdint>
#include <vector>

namespace gm {

struct SceneMesh;

class SceneSolids {
 public:
  static SceneSolids build(const SceneMesh& m, double walking_level, double max_climb);

  // Depth [m] of p (world) inside the deepest obstacle solid containing it; 0 outside all.
  float depth(const float p[3]) const;
  int count() const { return static_cast<int>(solids_.size()); }

 private:
  struct Solid {
    float bmin[3], bmax[3];
    std::vector<float> tris;  // 9 floats (three corners) per triangle
  };
  std::vector<Solid> solids_;
  // Horizontal buckets of kCell metres: the solids whose box overlaps each cell.
  static constexpr float kCell = 0.5f;
  float ox_ = 0, oy_ = 0;
  int nx_ = 0, ny_ = 0;
  std::vector<int32_t> begin_, items_;
};

// Distance from p to the triangle (a, b, c) (Ericson, Real-Time Collision Detection 5.1.5).
float pointTriangleDistance(const float p[3], const float a[3], const float b[3], const float c[3]);

}  // namespace gm
