#pragma once
// Populating a scene (paper 5, Fig. 1): bodies of random gender and shape walk navmesh
// paths between their starts and goals with the policy and the tree search. The command
// reads as plan (shape, start, goal, path per body) -> simulate (batches of bodies, the
// search judging every candidate against the scene and the other bodies, waypoints with
// look-ahead, standing once at the goal) -> measure -> write: per body an npz and a
// primitive HDF5, one scene GLB with every body, a top-down PNG, and a JSON/CSV summary.
#include <cstdint>
#include <string>
#include <vector>

#include "core/config.h"

namespace gm {

struct NavPath;
class NavMesh;
class SceneMap;

struct PopulatedBody {
  int index = 0;
  std::string gender, path_status, note;
  bool reached = false;           // within goal_thresh of the real goal (an "ok" path only)
  bool reached_path_end = false;  // a partial path's end reached (the goal is unreachable)
  double seconds = 0;             // motion written (standing at the goal included)
  double time_to_goal = -1;       // [s] until reached (-1: not reached)
  double path_length = 0;         // [m] navmesh path
  double walked = 0;              // [m] pelvis path (xy) until reached, or in all
  double contact = 0;             // median Eq. 11 over primitives
  double skating = 0;             // foot-skating ratio (infer/realism.h) while walking
  double feet_outside = 0;        // share of frames with a foot marker off the navmesh
  double feet_off_walkable = 0;   // share of frames with a foot marker off the walkable area
  double feet_below = 0;          // share of frames with a foot marker below the floor
  double marker_inside = 0;       // share of frames with a marker inside an obstacle
  int64_t pelvis_inside = 0;      // frames with the pelvis inside an obstacle
  double min_distance = -1;       // [m] closest pelvis of another body (-1: alone)
  int64_t overlap_frames = 0;     // frames closer than avoid.min_separation to another body
  int64_t stood = 0;              // primitives stood before the goal (every candidate rejected)
  double final_dist = 0;          // [m] to the goal
};

struct PopulateResult {
  std::vector<PopulatedBody> bodies;
  int reached = 0, unreachable = 0;  // goals reached; bodies without a full path
  double bake_seconds = 0;           // 0 when the navmesh was loaded
  double map_seconds = 0;            // scene map
  double wall_seconds = 0;           // synthesis
  double body_seconds = 0;           // motion synthesised (until the goal when reached)
  int64_t redraws = 0;               // re-draws of all candidates of a body
  std::string summary_json, glb, png;
};

PopulateResult runPopulate(const PopulateConfig& c, bool quiet = false);
// "R of N bodies reached their goals; U goals unreachable ..." (one or two lines).
std::string populateSummaryText(const PopulateResult& r);

// Path following: the index of the waypoint a body with pelvis (x, y) heads for, from
// `next` (>= 1; 0 is the start). It advances past waypoints within `thresh` (with a scene
// map: farther than 0.3 m only when the straight line to the next one keeps 0.25 m, or
// `clearance` if less, from obstacles) and, with a
// navmesh for look-ahead, to the farthest later waypoint the body can walk to in a
// straight line on the navmesh (and, with a scene map, `clearance` from obstacles along
// it). Never beyond the last point.
size_t advanceWaypoint(const NavPath& path, size_t next, float x, float y, double thresh,
                       const NavMesh* lookahead, const SceneMap* map = nullptr,
                       double clearance = 0);

// Frames of a stitched sequence up to the end of primitive `prim` (t_his per primitive:
// the first keeps its 10 frames, later ones add 10 - t_his).
int64_t framesThrough(const std::vector<int>& t_his, int64_t prim);

}  // namespace gm
