#pragma once
// `gamma evaluate control`: the Table-1 protocol (paper 4.2). Fixed character-goal pairs,
// `env.clones` clones each (or, for top-K rows, one tree per pair keeping K nodes of
// clones/K children each); stop when a clone reaches the goal or after max_depth
// primitives. Steps (fewest primitives to the goal, over successful pairs), success rate,
// average final distance of all clones/nodes, contact score (Eq. 11, mean over primitives).
#include <string>
#include <vector>

#include "rl/rl_config.h"

namespace gm {

struct ControlRowResult {
  std::string name;
  double steps = 0;  // mean over successful pairs (NaN if none)
  double success = 0, avg_dist = 0, contact = 0;
  int64_t pairs = 0;
  double seconds = 0;
};

struct ControlResult {
  std::vector<ControlRowResult> rows;
  std::string markdown, csv_path, md_path;
};

ControlResult runEvaluateControl(const EvaluateControlConfig& c, bool quiet = false);

}  // namespace gm
