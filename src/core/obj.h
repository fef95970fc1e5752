#pragma once
// Wavefront OBJ output for meshes and point sets (Y-up, as OBJ viewers expect).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace gm {

struct ObjObject {
  std::string name;
  std::vector<float> vertices;                // x y z, x y z, ...
  std::vector<std::array<int64_t, 3>> faces;  // 0-based, into this object's vertices
  bool points = false;                        // write the vertices as point elements
};

// Writes all objects into one OBJ file, atomically.
void writeObj(const std::string& path, const std::vector<ObjObject>& objects);

}  // namespace gm
