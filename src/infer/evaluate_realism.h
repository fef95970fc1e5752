#pragma once
// `gamma evaluate realism`: per-primitive contact scores (Eq. 11) of generated motion
// for each configured variant and of held-out real data, through the same code; plus
// foot skating, jitter, pose-prior plausibility and the pelvis-speed distribution. CSV,
// JSON and box plots of contact (Fig. 3) and speed.
#include <string>
#include <vector>

#include "infer/infer_config.h"
#include "infer/realism.h"

namespace gm {

struct RealismRow {
  std::string name;
  Quartiles contact;
  Quartiles pelvis_speed;  // [m/s] horizontal, per 10-frame window (windowPelvisSpeeds)
  Quartiles foot_height;   // [m] per frame, lowest foot marker above the floor (floating or
                           // sinking shows here: Eq. 11 and the skating ratio accept 5 cm)
  double skating = 0;      // share of contact frames that skate
  double jerk = 0;         // m/s^3
  double prior_norm = 0;   // mean |pose-prior encoder mean| (lower = more typical); -1 n/a
  double body_seconds_per_second = 0;  // generation rate (0 for real data)
  RunPersistence runs;                 // consecutive windows at run_speed and faster
};

struct RealismResult {
  std::vector<RealismRow> rows;
  std::string csv, json, png;  // written files
};

RealismResult runEvaluateRealism(const EvaluateRealismConfig& c, bool quiet = false);

}  // namespace gm
