#pragma once
// Procedural locomotion for any SMPL-X-format body: walking at varied speeds and step
// lengths, curved paths, turns on the spot, starting and stopping, standing with weight
// shifts, backward and sideways stepping. Footsteps are planned along a root path, the
// stance foot stays planted, swing feet follow smooth arcs, the legs are solved with
// two-bone IK on the body's own bone lengths, and the pelvis height is the highest one
// (up to the standing height) from which both legs reach their feet.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "body/body_model.h"
#include "body/marker_set.h"
#include "data/data_config.h"
#include "data/motion.h"

namespace gm {

struct LocomotionOptions {
  double duration = 20;                     // [s]
  double fps = 120;                         // [Hz]
  double speed_min = 0.5, speed_max = 1.8;  // [m/s] walking speeds
};

struct Locomotion {
  MotionSequence seq;
  std::vector<uint8_t> stance_left, stance_right;  // per frame: foot planted
  double max_leg_extension = 0;       // max over frames of hip-ankle distance / leg length
  double min_pelvis_ratio = 1;        // min over frames of pelvis height / straight-leg height
  double min_pelvis_time = 0;         // [s] when that happens
  std::vector<std::string> segments;  // the plan, e.g. "walk 1.32 m/s, 0.20 rad/s, 2.5 s"
};

// `model` must be the body of `gender`; betas has the model's num_betas entries.
Locomotion synthesizeLocomotion(const BodyModel& model, Gender gender,
                                const std::vector<float>& betas, const LocomotionOptions& opts,
                                std::mt19937_64& rng);

// Foot-contact statistics of a sequence through the body model and marker set.
struct GaitStats {
  int64_t frames = 0, stance_samples = 0;
  double stance_speed_mean = 0, stance_speed_p95 = 0, stance_speed_max = 0;  // [m/s]
  double lowest_mean = 0, lowest_min = 0, lowest_max = 0;  // [m] lowest foot marker height
  double pelvis_min = 0, pelvis_max = 0;                   // [m] pelvis height
  double max_leg_extension = 0;
  double min_pelvis_ratio = 1;                // pelvis height / straight-leg standing height
  std::vector<double> stance_speeds, lowest;  // raw samples (for aggregation)
};
GaitStats measureGait(const BodyModel& model, const Locomotion& loco, const MarkerSet& markers);
GaitStats mergeGait(const std::vector<GaitStats>& parts);

struct SynthReport {
  int64_t sequences = 0, frames = 0;
  GaitStats stats;
  std::string output_dir, report_json, config_yaml;
  double seconds = 0;
};

SynthReport runDataSynth(const DataSynthConfig& config);
std::string formatSynthReport(const SynthReport& r);

}  // namespace gm
