#pragma once
// `gamma evaluate scene`: the same planned population (bodies, starts, goals, seeds) run
// once per variant of the scene terms, and the scene metrics side by side: reach rate,
// time to goal, walked / navmesh path length, frames with a marker or the pelvis inside
// obstacles, feet off the walkable area, body-body distances, contact and skating.
// Writes table.csv, table.json and table.md, and every variant's population (with its
// top-down PNG) in a folder of its name.
#include <string>
#include <vector>

#include "core/config.h"

namespace gm {

struct SceneRow {
  std::string name;
  int bodies = 0, reached = 0, unreachable = 0;
  double reach_rate = 0;         // reached / bodies with a full path
  double time_to_goal = 0;       // [s] median over the reached
  double path_ratio = 0;         // median walked / navmesh path length over the reached
  double marker_inside = 0;      // mean share of walking frames with a marker in an obstacle
  int64_t pelvis_inside = 0;     // frames with a pelvis inside an obstacle, all bodies
  double feet_off_walkable = 0;  // mean share of walking frames
  double feet_off_navmesh = 0;   // mean share of walking frames
  int64_t overlap_frames = 0;    // body-pair frames closer than avoid.min_separation
  double min_distance = -1;      // [m] closest pelvis pair
  double contact = 0;            // median of the bodies' Eq. 11 medians
  double skating = 0;            // mean foot-skating ratio
  int64_t stood = 0;             // primitives stood before a goal (all candidates rejected)
  double body_seconds_per_second = 0;
  std::string png;
};

std::vector<SceneRow> runEvaluateScene(const EvaluateSceneConfig& c, bool quiet = false);

}  // namespace gm
