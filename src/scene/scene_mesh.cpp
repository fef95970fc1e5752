#include "scene/scene_mesh.h"

#include <tiny_obj_loader.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/error.h"
#include "core/fs.h"

namespace gm {

void computeBounds(SceneMesh& m) {
  for (int k = 0; k < 3; ++k) m.bmin[k] = 1e30f, m.bmax[k] = -1e30f;
  for (size_t i = 0; i < m.vertices.size(); ++i) {
    m.bmin[i % 3] = std::min(m.bmin[i % 3], m.vertices[i]);
    m.bmax[i % 3] = std::max(m.bmax[i % 3], m.vertices[i]);
  }
}

void addBox(SceneMesh& m, float x0, float y0, float z0, float x1, float y1, float z1) {
  const int b = static_cast<int>(m.vertices.size() / 3);
  const float c[8][3] = {{x0, y0, z0}, {x1, y0, z0}, {x1, y1, z0}, {x0, y1, z0},
                         {x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}};
  for (const auto& v : c) m.vertices.insert(m.vertices.end(), v, v + 3);
  const int f[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                        {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  for (const auto& t : f)
    for (int k = 0; k < 3; ++k) m.triangles.push_back(b + t[k]);
}

SceneMesh loadSceneObj(const std::string& path, bool y_up) {
  if (!fileExists(path)) throw IoError(path + ": scene mesh not found");
  tinyobj::ObjReaderConfig cfg;
  cfg.triangulate = true;
  tinyobj::ObjReader r;
  if (!r.ParseFromFile(path, cfg)) throw IoError(path + ": cannot read OBJ (" + r.Error() + ")");
  SceneMesh m;
  m.source = path;
  const auto& v = r.GetAttrib().vertices;
  for (size_t i = 0; i + 2 < v.size(); i += 3) {
    if (y_up) {
      m.vertices.insert(m.vertices.end(), {v[i], -v[i + 2], v[i + 1]});
    } else {
      m.vertices.insert(m.vertices.end(), {v[i], v[i + 1], v[i + 2]});
    }
  }
  for (const auto& shape : r.GetShapes()) {
    size_t off = 0;
    for (size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
      const int n = shape.mesh.num_face_vertices[f];
      if (n == 3)
        for (int k = 0; k < 3; ++k) m.triangles.push_back(shape.mesh.indices[off + k].vertex_index);
      off += n;
    }
  }
  computeBounds(m);
  validateScene(m);
  return m;
}

void validateScene(const SceneMesh& m) {
  if (m.vertices.empty() || m.triangles.empty())
    throw IoError(m.source + ": scene mesh is empty (no triangles)");
  const int nv = static_cast<int>(m.vertices.size() / 3);
  int64_t good = 0, up = 0;
  for (size_t t = 0; t + 2 < m.triangles.size(); t += 3) {
    const int* i = &m.triangles[t];
    for (int k = 0; k < 3; ++k)
      if (i[k] < 0 || i[k] >= nv)
        throw IoError(m.source + ": triangle " + std::to_string(t / 3) + " uses vertex " +
                      std::to_string(i[k]) + ", but there are " + std::to_string(nv));
    const float* a = &m.vertices[3 * i[0]];
    const float* b = &m.vertices[3 * i[1]];
    const float* c = &m.vertices[3 * i[2]];
    const float e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const float e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const float n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                        e1[0] * e2[1] - e1[1] * e2[0]};
    const float len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (len < 1e-10f) continue;
    ++good;
    if (n[2] / len > 0.7f) ++up;  // within about 45 degrees of up
  }
  if (good == 0) throw IoError(m.source + ": every triangle is degenerate (zero area)");
  if (up == 0)
    throw IoError(m.source +
                  ": floor not found: no upward-facing triangles (is the file Y-up? set "
                  "scene.y_up; or are the floor faces wound clockwise?)");
}

void writeSceneObj(const std::string& path, const SceneMesh& m) {
  std::ostringstream os;
  os << "# gamma scene (Z up, metres)\n";
  char b[96];
  for (size_t i = 0; i + 2 < m.vertices.size(); i += 3) {
    std::snprintf(b, sizeof(b), "v %.4f %.4f %.4f\n", m.vertices[i], m.vertices[i + 1],
                  m.vertices[i + 2]);
    os << b;
  }
  for (size_t t = 0; t + 2 < m.triangles.size(); t += 3)
    os << "f " << m.triangles[t] + 1 << " " << m.triangles[t + 1] + 1 << " "
       << m.triangles[t + 2] + 1 << "\n";
  writeFileAtomic(path, os.str());
}

namespace {
// A W x H floor slab (its top face is the walkable floor at z = 0) and outer walls of
// height `wall` and thickness `t`.
void addShell(SceneMesh& m, float W, float H, float wall, float t) {
  addBox(m, 0, 0, -0.1f, W, H, 0);
  addBox(m, 0, 0, 0, W, t, wall);
  addBox(m, 0, H - t, 0, W, H, wall);
  addBox(m, 0, 0, 0, t, H, wall);
  addBox(m, W - t, 0, 0, W, H, wall);
}
}  // namespace

SceneMesh makeDemoScene() {
  SceneMesh m;
  m.source = "demo scene";
  const float W = 16, H = 10, wall = 2.5f, t = 0.1f;
  addShell(m, W, H, wall, t);
  // A corridor along y in [4, 6]; rooms south (y < 4) and north (y > 6).
  // South wall of the corridor with two doors (x in [3,4.2] and [11,12.2]).
  addBox(m, 0, 4 - t, 0, 3, 4, wall);
  addBox(m, 4.2f, 4 - t, 0, 11, 4, wall);
  addBox(m, 12.2f, 4 - t, 0, W, 4, wall);
  // North wall of the corridor with one door (x in [7, 8.2]).
  addBox(m, 0, 6, 0, 7, 6 + t, wall);
  addBox(m, 8.2f, 6, 0, W, 6 + t, wall);
  // South rooms split at x = 8.
  addBox(m, 8, 0, 0, 8 + t, 4, wall);
  // Obstacles: tables and cabinets.
  addBox(m, 2, 1, 0, 3.6f, 2, 0.75f);
  addBox(m, 5.5f, 0.5f, 0, 6.5f, 2.5f, 0.75f);
  addBox(m, 10, 1.5f, 0, 12.5f, 2.3f, 0.9f);
  addBox(m, 14, 0.3f, 0, 15.5f, 1, 1.8f);
  addBox(m, 3, 7.5f, 0, 5, 8.5f, 0.75f);
  addBox(m, 9, 7, 0, 10, 9, 0.75f);
  addBox(m, 12.5f, 8, 0, 14.5f, 9.5f, 1.2f);
  addBox(m, 6, 4.7f, 0, 6.6f, 5.3f, 1.0f);  // a pillar in the corridor
  computeBounds(m);
  return m;
}

SceneMesh makeHallScene() {
  SceneMesh m;
  m.source = "hall scene";
  const float W = 18, H = 12, wall = 3.0f, t = 0.1f;
  addShell(m, W, H, wall, t);
  // Columns (0.5 m square) on a 4 x 3 grid.
  for (float x : {3.f, 7.f, 11.f, 15.f})
    for (float y : {3.f, 6.f, 9.f}) addBox(m, x - 0.25f, y - 0.25f, 0, x + 0.25f, y + 0.25f, wall);
  // Benches (1.8 x 0.45 m, 0.45 m high) between the columns of the two inner rows.
  for (float x : {5.f, 9.f, 13.f})
    for (float y : {4.5f, 7.5f}) addBox(m, x - 0.9f, y - 0.225f, 0, x + 0.9f, y + 0.225f, 0.45f);
  // A reception desk in a corner, two planters and a row of lockers along the north wall.
  addBox(m, 0.8f, 10.2f, 0, 3.2f, 11.0f, 1.1f);
  addBox(m, 8.6f, 1.0f, 0, 9.4f, 1.8f, 0.9f);
  addBox(m, 16.0f, 5.6f, 0, 16.8f, 6.4f, 0.9f);
  addBox(m, 6.0f, H - t - 0.5f, 0, 12.0f, H - t, 1.9f);
  computeBounds(m);
  return m;
}

SceneMesh makeApartmentScene() {
  SceneMesh m;
  m.source = "apartment scene";
  const float wall = 2.5f;
  auto w = [&](float x0, float y0, float x1, float y1) { addBox(m, x0, y0, 0, x1, y1, wall); };
  // Floor: the flat (12 x 9 m) and a terrace east of it (x in [12, 14], open edges).
  addBox(m, 0, 0, -0.1f, 14, 9, 0);
  // Exterior walls; the front door (y in [6, 7]) opens onto the terrace.
  w(0, 0, 12, 0.1f);
  w(0, 8.9f, 12, 9);
  w(0, 0, 0.1f, 9);
  w(11.9f, 0, 12, 6);
  w(11.9f, 7, 12, 9);
  // Living room (x < 7.5, y < 5); north wall with the bedroom door (x in [2, 2.9]) and
  // the bathroom door (x in [6, 6.8], 0.8 m).
  w(0, 4.95f, 2, 5.05f);
  w(2.9f, 4.95f, 6, 5.05f);
  w(6.8f, 4.95f, 8.05f, 5.05f);
  // Kitchen (x > 7.5, y < 4): door to the living room (y in [1.5, 2.5]) and to the hall
  // (x in [10, 11]); the hall (x > 8, y > 4) opens to the living room at x = 7.5, y in [4, 5].
  w(7.45f, 0, 7.55f, 1.5f);
  w(7.45f, 2.5f, 7.55f, 4.05f);
  w(7.45f, 3.95f, 10, 4.05f);
  w(11, 3.95f, 12, 4.05f);
  // Bedroom (x < 5, y > 5) and bathroom (5 < x < 8, y > 5).
  w(4.95f, 5, 5.05f, 9);
  w(7.95f, 5, 8.05f, 9);
  // Furniture: living room (sofa, coffee table, dining table and chairs, shelf).
  addBox(m, 0.5f, 0.3f, 0, 2.7f, 1.2f, 0.8f);
  addBox(m, 1.0f, 1.8f, 0, 2.2f, 2.5f, 0.45f);
  addBox(m, 4, 2, 0, 5.6f, 3, 0.75f);
  addBox(m, 4.2f, 1.45f, 0, 4.65f, 1.9f, 0.9f);
  addBox(m, 4.95f, 1.45f, 0, 5.4f, 1.9f, 0.9f);
  addBox(m, 4.2f, 3.1f, 0, 4.65f, 3.55f, 0.9f);
  addBox(m, 4.95f, 3.1f, 0, 5.4f, 3.55f, 0.9f);
  addBox(m, 6.9f, 0.1f, 0, 7.4f, 1.2f, 1.8f);
  // Kitchen: counter along the south wall, an island.
  addBox(m, 7.55f, 0.1f, 0, 11.9f, 0.7f, 0.9f);
  addBox(m, 9, 2, 0, 11, 2.9f, 0.9f);
  // Bedroom: bed, wardrobe, desk; bathroom: tub, sink; hall: cabinet, bench; terrace planter.
  addBox(m, 0.1f, 6.5f, 0, 2.1f, 8.9f, 0.55f);
  addBox(m, 3.8f, 8.3f, 0, 4.9f, 8.9f, 2.0f);
  addBox(m, 3.5f, 5.05f, 0, 4.9f, 5.7f, 0.75f);
  addBox(m, 5.05f, 7.5f, 0, 7.9f, 8.9f, 0.6f);
  addBox(m, 7.3f, 5.6f, 0, 7.9f, 6.4f, 0.85f);
  addBox(m, 11.4f, 8, 0, 11.9f, 8.9f, 1.2f);
  addBox(m, 8.1f, 7, 0, 8.6f, 8.5f, 0.45f);
  addBox(m, 13, 1, 0, 13.6f, 1.6f, 0.8f);
  computeBounds(m);
  return m;
}

}  // namespace gm
