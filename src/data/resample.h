#pragma once
// Time-based resampling of a motion sequence to a target rate: output frame k is the
// pose at time k / target_fps, with slerp between the two nearest source frames for the
// 22 rotations and linear interpolation for the translation. Source frames that fall
// exactly on an output time are copied unchanged (120 -> 40 fps is every third frame).
#include "data/motion.h"

namespace gm {

MotionSequence resampleMotion(const MotionSequence& in, double target_fps);

// Number of output frames: every k with k / target_fps <= (frames - 1) / fps.
int64_t resampledFrameCount(int64_t frames, double fps, double target_fps);

}  // namespace gm
