#pragma once
// Populating a scene (paper 5, Fig. 1): bodies of random gender and shape walk navmesh
// paths between their starts and goals with the policy and the tree search. The command
// reads as plan (shape, start, goal, path per body) -> simulate (batches of bodies led by a
// crowd of one DetourCrowd agent each, the search judging every candidate against the
// scene and the other bodies, standing once at the goal) -> measure -> write: per body an npz and a
// primitive HDF5, one scene GLB with every body, a top-down PNG, and a JSON/CSV summary.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "scene/scene_config.h"

namespace gm {

struct PopulatedBody {
  int index = 0;
  std::string gender, path_status, note;
  bool reached = false;            // within goal_thresh of the real goal (an "ok" path only)
  bool reached_path_end = false;   // a partial path's end reached (the goal is unreachable)
  double seconds = 0;              // motion written (standing at the goal included)
  double time_to_goal = -1;        // [s] until reached (-1: not reached)
  double path_length = 0;          // [m] the scene navmesh's shortest path (0: none complete)
  bool wide_path = false;          // walked a path planned on the navmesh of avoid.plan_radius
  double walked = 0;               // [m] pelvis path (xy) until reached, or in all
  double contact = 0;              // median Eq. 11 over primitives
  double contact_feet = 0;         // ... of the foot markers only (DIMOS's contact)
  double skating = 0;              // foot-skating ratio (infer/realism.h) while walking
  double feet_outside = 0;         // share of frames with a foot marker off the navmesh
  double foot_joints_outside = 0;  // ... with a foot joint off it (DIMOS's "loco pene")
  // (both judged on scene.measure_radius's navmesh when set); feet_outside_path_navmesh:
  // feet_outside on the navmesh the paths are planned on (scene.bake), whatever it says
  double feet_outside_path_navmesh = 0;
  double feet_off_walkable = 0;  // share of frames with a foot marker off the walkable area
  double feet_below = 0;         // share of frames with a foot marker below the floor
  double marker_inside = 0;      // share of frames with a marker inside an obstacle
  double marker_in_solid = 0;    // ... judged against the scene mesh's solids, not the map
  double mesh_inside = 0;        // share of frames with a body vertex > 2 cm in the scene mesh
  double mesh_depth = 0;         // [m] deepest body vertex inside the scene mesh
  std::array<float, 3> mesh_deepest{};  // where (world), when mesh_depth > 0
  double mesh_deepest_s = 0;            // [s] ... and when
  std::string mesh_deepest_part;        // ... and of which part: its vertex's strongest
                                        // skinning joint (SMPL-X names; "" when none inside)
  int64_t pelvis_inside = 0;            // frames with the pelvis inside an obstacle
  double min_distance = -1;             // [m] closest pelvis of another body (-1: alone)
  int64_t overlap_frames = 0;           // frames closer than avoid.min_separation to another body
  int64_t stood = 0;             // primitives stood before the goal (every candidate rejected)
  int64_t stood_scene = 0;       // of those, every candidate rejected by the scene (the rest:
                                 // by the separation from other bodies)
  int64_t waited = 0;            // primitives stood before the goal as the crowd's plan stood
  double correction_mean = 0;    // [m] crowd agent moved to the body after a primitive: mean
  double correction_max = 0;     // [m] ... and largest
  int64_t big_corrections = 0;   // ... primitives with more than 0.1 m
  double final_dist = 0;         // [m] to the goal
  double final_dist_joints = 0;  // [m] nearest of the 55 joints to it (DIMOS's last_dist)
  std::string missed;            // why it did not reach its goal (missedCause; "" if it did)
};

// Why a body did not reach its goal, from how it spent the `primitives` it walked: "" when
// it reached it; "no path" without a full navmesh path; else the largest of three counts,
// when it is at least a quarter of them: primitives stood with every candidate rejected by
// the scene ("scene"), stood with every candidate rejected by the separation from other
// bodies ("bodies"), waited for the crowd's plan ("waited"); else "near" when it ended within
// `near` [m] of the goal (out of time on its way in), else "far" (it walked on without
// closing: detours round others, a plan that led it away). Counted per seed by
// `gamma evaluate scene` (docs/inference.md).
std::string missedCause(const PopulatedBody& b, int64_t primitives, double near);

struct PopulateResult {
  std::vector<PopulatedBody> bodies;
  int reached = 0, unreachable = 0;  // goals reached; bodies without a full path
  int wide_paths = 0;                // bodies whose path was planned on avoid.plan_radius's navmesh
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

// Frames of a stitched sequence up to the end of primitive `prim` (t_his per primitive:
// the first keeps its 10 frames, later ones add 10 - t_his).
int64_t framesThrough(const std::vector<int>& t_his, int64_t prim);

}  // namespace gm
