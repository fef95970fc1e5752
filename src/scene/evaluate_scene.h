#pragma once
// `gamma evaluate scene`: the same planned populations (bodies, starts, goals) run once
// per variant of the scene terms and per seed, and the scene metrics side by side: reach
// rate, time to goal, walked / navmesh path length, penetration of the posed body meshes
// into the scene mesh, markers or the pelvis inside obstacles, feet off the walkable area,
// body-body distances, contact, skating, and how well the bodies followed the crowd.
// Writes table.csv, table.json and table.md (a row per variant and seed, and per variant
// the total over the seeds, seed "all"), and every population (with its top-down PNG) in
// a folder VARIANT/seed_S.
#include <string>
#include <vector>

#include "scene/scene_config.h"

namespace gm {

struct PopulateResult;

struct SceneRow {
  std::string name;
  std::string seed;  // the seed, or "all" for the total over the seeds
  int bodies = 0, reached = 0, unreachable = 0;
  double reach_rate = 0;          // reached / bodies with a full path
  double time_to_goal = 0;        // [s] median over the reached
  double path_ratio = 0;          // mean walked / navmesh path length over the reached
  double path_speed = 0;          // [m/s] mean navmesh path length / time to goal, the reached
  double mesh_inside = 0;         // mean share of walking frames with a vertex > 2 cm inside
  double mesh_depth = 0;          // [m] deepest vertex inside the scene mesh, all bodies
  std::string mesh_deepest_part;  // ... its body part (PopulatedBody::mesh_deepest_part)
  double marker_inside = 0;       // mean share of walking frames with a marker in an obstacle
  int64_t pelvis_inside = 0;      // frames with a pelvis inside an obstacle, all bodies
  double feet_off_walkable = 0;   // mean share of walking frames
  double feet_off_navmesh = 0;    // mean share of walking frames
  int64_t overlap_frames = 0;     // body-pair frames closer than avoid.min_separation
  double min_distance = -1;       // [m] closest pelvis pair
  double contact = 0;             // median of the bodies' Eq. 11 medians
  double skating = 0;             // mean foot-skating ratio
  int64_t stood = 0;              // primitives stood before a goal (all candidates rejected)
  int64_t stood_scene = 0;        // of those, every candidate rejected by the scene
  int64_t waited = 0;             // primitives stood before a goal as the crowd's plan stood
  double correction = 0;          // [m] mean crowd re-sync distance
  // The bodies with a full path that missed their goals, by cause (missedCause, populate.h):
  // stood by the scene, stood by the other bodies, waited for the plan, out of time near
  // the goal, far from it.
  int missed_scene = 0, missed_bodies = 0, missed_waited = 0, missed_near = 0, missed_far = 0;
  double body_seconds_per_second = 0;
  std::string png;  // the population's top-down PNG (empty for "all")
};

// The population config of a variant: the base with the variant's overrides.
PopulateConfig variantConfig(const PopulateConfig& base, const SceneVariant& v);

// One row over the populations `runs` (one per seed of a variant).
SceneRow summariseScene(const std::string& name, const std::string& seed,
                        const std::vector<const PopulateResult*>& runs);

std::vector<SceneRow> runEvaluateScene(const EvaluateSceneConfig& c, bool quiet = false);

}  // namespace gm
