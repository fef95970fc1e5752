#pragma once
// `gamma evaluate scene` with `protocol: single`: DIMOS's locomotion protocol (Zhao et al.,
// ICCV 2023). In every scene of `scenes` (OBJ files, or folders such as `gamma scene rooms`
// writes), pairs_per_scene random start-goal pairs on the navmesh (min_path apart, each
// with a complete path), one body per pair, the bodies simulated together for speed but
// each as if alone (populate's interact: false). A pair succeeds when the pelvis ends a
// primitive within goal_thresh (horizontal) of the goal within max_seconds. Per variant, per
// scene and over all scenes ("all"): success, time_s (to the goal, successful pairs),
// final_dist_m (all pairs), contact (Eq. 11 on the foot markers, mean of the bodies'
// medians), feet_in_navmesh (share of walking frames with every foot marker over the
// navmesh of scene.measure_radius, DIMOS's tight one, or the scene's; the CSV and Markdown
// add DIMOS's own measure, the ankle and foot joints over it, and the markers over the
// navmesh the paths are planned on),
// marker_in_obstacle (share of walking frames with a marker more than 2 cm inside
// the scene mesh's solids) and walked_over_path (pelvis path / navmesh path, successful
// pairs). Pairs without a complete navmesh path are skipped, counted and reported.
#include <string>
#include <vector>

#include "scene/scene_config.h"

namespace gm {

struct SingleRow {
  std::string variant, scene;  // scene: the OBJ's stem, or "all"
  int pairs = 0, skipped = 0;  // skipped: no complete path (not in the shares below)
  double success = 0, time_s = 0, final_dist_m = 0, contact = 0, feet_in_navmesh = 0,
         marker_in_obstacle = 0, walked_over_path = 0;
  double foot_joints_in_navmesh = 0;  // DIMOS's "loco pene" (CSV and Markdown only)
  double final_dist_joints_m = 0;     // DIMOS's own: the nearest joint (CSV, Markdown)
  double feet_in_path_navmesh = 0;    // feet_in_navmesh on scene.bake's navmesh (CSV, Markdown)
  double body_seconds_per_second = 0;
};

// The OBJs of `entries` (files as given, folders' *.obj sorted by name). ConfigError naming
// the entry when it is missing or a folder holds no OBJ.
std::vector<std::string> expandScenes(const std::vector<std::string>& entries);

// Writes OUTPUT_DIR/table.{json,csv,md} (json: a list of rows with variant, scene and the
// seven metrics) and each population under OUTPUT_DIR/VARIANT/SCENE.
std::vector<SingleRow> runEvaluateSingle(const EvaluateSceneConfig& c, bool quiet = false);

}  // namespace gm
