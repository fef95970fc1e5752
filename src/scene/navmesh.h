#pragma once
// Navigation meshes with Recast (bake) and Detour (queries), in our Z-up world frame
// (Recast's Y-up frame stays inside navmesh.cpp). A baked navmesh saves to one file, so a
// scene is baked once.
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "scene/scene_config.h"

class dtNavMesh;

namespace gm {

struct SceneMesh;

enum class PathStatus { Ok, Partial, NoPath };
const char* pathStatusName(PathStatus s);

struct NavPath {
  PathStatus status = PathStatus::NoPath;
  std::vector<float> points;  // xyz corners of the straight path, start first
  double length() const;      // [m]
  std::string message;        // why, for NoPath / Partial
};

// Z-up world <-> Detour's Y-up frame: (x, y, z) <-> (x, z, -y), a proper rotation.
void toDetour(const float* world, float* detour);
void fromDetour(const float* detour, float* world);

class NavMesh {
 public:
  static NavMesh bake(const SceneMesh& scene, const NavmeshConfig& c);
  static NavMesh load(const std::string& path);  // IoError naming the file
  void save(const std::string& path) const;      // atomic

  NavMesh(NavMesh&&) noexcept;
  NavMesh& operator=(NavMesh&&) noexcept;
  ~NavMesh();

  NavPath findPath(const float start[3], const float goal[3]) const;
  // A random point on the navmesh, at most `max_height` above the lowest navmesh point.
  bool randomPoint(std::mt19937_64& rng, float out[3], double max_height) const;
  // Height of the navmesh under (x, y), or false when (x, y) is not over it (within tol).
  bool heightAt(float x, float y, float* z, float tol = 0.05f) const;
  // Horizontal distance from (x, y) to the navmesh (0 over it; `far` beyond 2 m).
  float distanceOff(float x, float y, float far = 2.f) const;
  // The straight line from `from` to `to` stays on the navmesh (Detour raycast from the
  // navmesh point nearest to `from`): a body there can walk straight to `to`.
  bool lineOfWalk(const float from[3], const float to[3]) const;
  int numPolygons() const;
  double minHeight() const { return min_height_; }
  // Polygon outlines (xyz loops) for drawing.
  std::vector<std::vector<float>> polygonOutlines() const;
  double bakeSeconds() const { return bake_seconds_; }
  // The Detour navmesh itself (Y up), for DetourCrowd (scene/crowd.cpp).
  dtNavMesh* detour() const;
  // The agent this navmesh was baked for (from Detour's tile header) equals c's, so that a
  // saved navmesh is not reused after the bake settings changed.
  bool bakedFor(const NavmeshConfig& c) const;

 private:
  NavMesh();
  void initFromData(unsigned char* data, int size);
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double min_height_ = 0, bake_seconds_ = 0;
};

}  // namespace gm
