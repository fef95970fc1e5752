#pragma once
// A static scene as a triangle soup in our world frame (Z up, metres), loaded from OBJ
// with tinyobjloader (Y-up files are turned Z-up), and validated: empty meshes,
// degenerate geometry and scenes without an upward-facing floor are clear errors.
#include <string>
#include <vector>

namespace gm {

struct SceneMesh {
  std::vector<float> vertices;  // xyz, Z up
  std::vector<int> triangles;   // 3 indices each
  std::string source;
  float bmin[3] = {0, 0, 0}, bmax[3] = {0, 0, 0};
  int64_t numTriangles() const { return static_cast<int64_t>(triangles.size() / 3); }
};

// A closed box [x0,x1] x [y0,y1] x [z0,z1] with outward faces (counter-clockwise seen from
// outside), appended; and the bounds, recomputed from the vertices.
void addBox(SceneMesh& m, float x0, float y0, float z0, float x1, float y1, float z1);
void computeBounds(SceneMesh& m);

SceneMesh loadSceneObj(const std::string& path, bool y_up = false);
// Throws IoError naming the source when the mesh is unusable for walking.
void validateScene(const SceneMesh& m);
void writeSceneObj(const std::string& path, const SceneMesh& m);  // Z up, atomic

// The project's demo scene: a 16 x 10 m floor with outer walls, three rooms off a
// corridor (walls with door gaps), and box obstacles (tables, cabinets).
SceneMesh makeDemoScene();
// A second scene: a 12 x 9 m flat (living room, kitchen, hall, bedroom, bathroom behind
// a 0.8 m door) full of furniture, with a front door onto an open terrace.
SceneMesh makeApartmentScene();
// A third: an open 18 x 12 m hall with a 4 x 3 grid of columns, benches between them, a
// reception desk, planters and lockers (open space with many small obstacles, no doors).
SceneMesh makeHallScene();

}  // namespace gm
