#pragma once
// The waypoint follower (`crowd.enabled: false`, the default): where each body of a
// populate batch heads, level by level (not in the paper, which
// walks one body in an empty world): the waypoints of its navmesh path (advanceWaypoint),
// an escape step after a level it stood (every candidate rejected), and a detour out of
// deadlocks: a body that stood kPatience of its last kWindow levels (two bodies face to face in a
// door, a body pressed against a corner) heads for a random free point near it for up to
// kDetourLevels levels, then plans its path again from where it is. The random choice
// breaks the symmetry that holds both bodies of a deadlock. A body standing at its goal
// that blocks a stuck one steps aside the same way and comes back (makeWay). A body within
// goal_radius of its goal takes neither the escape step nor a detour: it heads for the goal.
#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "scene/navmesh.h"

namespace gm {

class SceneMap;

// How a body moves on along its waypoints (advanceWaypoint).
struct WaypointRule {
  double thresh = 0.75;                // [m] past a waypoint within this
  const NavMesh* lookahead = nullptr;  // look ahead along straight lines on this navmesh
  const SceneMap* map = nullptr;       // keep `clearance` from the obstacles of this map
  double clearance = 0;                // [m]
};
// Path following: the index of the waypoint a body with pelvis (x, y) heads for, from
// `next` (>= 1; 0 is the start). It advances past waypoints within `r.thresh` (with a
// scene map: farther than 0.3 m only when the straight line to the next one keeps 0.25 m,
// or `clearance` if less, from obstacles) and, with a navmesh for look-ahead, to the
// farthest later waypoint the body can walk to in a straight line on the navmesh (and,
// with a scene map, `clearance` from obstacles along it). Never beyond the last point.
size_t advanceWaypoint(const NavPath& path, size_t next, float x, float y, const WaypointRule& r);

// Where detours may go: on `nav`, clear of `map`'s obstacles, `sep` [m] + 0.3 m from others.
struct DetourScene {
  const NavMesh& nav;
  const SceneMap& map;
  double sep = 0.6;
};
// A detour for body k (pelvis xy[2k..2k+1]): a random point 0.6-1.5 m away, on the
// navmesh, 0.45 m from obstacles, in a clear line from the body (0.3 m) and `sep` + 0.3 m
// from every other body. With `away` (a body index), the farthest from that body of the
// 40 draws; else the first found. False when 40 draws find none.
bool pickDetour(const DetourScene& s, const std::vector<float>& xy, int k, std::mt19937_64& rng,
                float out[2], int away = -1);

// The step out of a stand (every candidate rejected) for body k of n, whose xy positions are
// xy[stride*i], xy[stride*i+1]: a point 0.8 m away from the nearest obstacle and from bodies
// within 1.2 m (turned 60 degrees to the right), leaning towards (gx, gy).
std::array<float, 2> escapeStep(const SceneMap& map, const float* xy, size_t stride, size_t n,
                                size_t k, float gx, float gy);

// What the waypoint follower reads of a population's config (populate.cpp fills it).
struct PathFollowOptions {
  double waypoint_thresh = 0.75;  // [m] advance to the next waypoint within this
  bool lookahead = true;          // head for the farthest waypoint in a straight line
  bool avoid = true;              // the scene terms are on: corner rule, detours, stepping aside
  double clearance = 0.35;        // [m] wanted from obstacles along a look-ahead line ...
  double agent_radius = 0.25;     // [m] ... on top of the navmesh's agent radius
  double min_separation = 0.6;    // [m] kept between bodies (detour targets, stepping aside)
  bool interact = true;           // bodies see each other
  double goal_radius = 0;  // [m] this near its goal a body heads for it: no escape, no detour
};

class PathFollower {
 public:
  // A body is stuck when it stood kPatience of its last kWindow levels: a body that
  // stands, takes an escape step and stands again (face to face in a door) counts too.
  static constexpr int kPatience = 3, kWindow = 6, kDetourLevels = 10;

  PathFollower(const PathFollowOptions& o, const NavMesh& nav, const SceneMap& map,
               std::vector<NavPath> paths, uint64_t seed);

  // The point [x, y, z] body k heads for this level, from every body's pelvis xy `cur`
  // and the floor height under body k; `arrived`: it stands at its goal (no waypoint
  // advance, no detour).
  std::array<float, 3> target(int k, const std::vector<float>& cur, float floor, bool arrived);
  // After the level: whether body k stood with every candidate rejected.
  void stood(int k, bool stood);
  // Body k, stuck kPatience levels beside body o that stands at its goal (a body waiting
  // in a passage blocks it): o steps aside to a free point away from k (a detour, then back
  // to its goal) and k waits for it instead of detouring. False when o finds no such point.
  bool makeWay(int o, int k, const std::vector<float>& cur);
  // One level for every body: a body stuck kPatience levels beside one standing at its
  // goal asks it to step aside (clearing its `arrived` flag), then each body's target
  // [3B] into `goal`, from the pelvis positions `pelvis` [3B] and floor heights [B].
  void level(const std::vector<float>& pelvis, const float* floor, bool* arrived, float* goal);
  // Levels body k stood among its last kWindow (since its last detour).
  int stoodRun(int k) const { return __builtin_popcount(stood_[k]); }

  bool detouring(int k) const { return detour_left_[k] > 0; }
  const NavPath& path(int k) const { return paths_[k]; }
  size_t waypoint(int k) const { return wp_[k]; }

 private:
  PathFollowOptions o_;
  const NavMesh& nav_;
  const SceneMap& map_;
  std::vector<NavPath> paths_;
  std::vector<size_t> wp_;
  std::vector<uint8_t> stuck_;   // stood last level
  std::vector<uint32_t> stood_;  // bit i: stood i levels ago (kWindow bits)
  std::vector<int> detour_left_;
  std::vector<float> detour_;  // xy per body
  std::mt19937_64 rng_;
};

}  // namespace gm
