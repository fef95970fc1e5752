#pragma once
// Motion-realism metrics (paper 4.1): the contact score of Eq. 11 per primitive, and
// foot skating, jitter and pose-prior plausibility. The same functions score generated
// and real motion, both through body-model markers in world coordinates (Z up).
#include <ATen/core/Tensor.h>

#include <vector>

#include "core/contact.h"  // ContactOptions, contactScore (Eq. 11)

namespace gm {

// A stitched motion [T,K,3] cut into consecutive 10-frame windows [P,10,K,3].
at::Tensor primitiveWindows(const at::Tensor& markers, int64_t frames = 10);

// Share of contact frames that skate: frames where some foot marker is within `height`
// of the floor and every such marker moves faster than `speed` horizontally, over the
// frames with a foot marker within `height`. feet [T,6,3].
double footSkatingRatio(const at::Tensor& feet, double floor, const ContactOptions& o);

// Mean jerk magnitude of markers [T,K,3] (third differences), m/s^3.
double meanJerk(const at::Tensor& markers, double fps);

// Median, quartiles and mean of a score list.
struct Quartiles {
  double q1 = 0, median = 0, q3 = 0, mean = 0;
  double p10 = 0, p90 = 0;  // 10th and 90th percentiles
  int64_t count = 0;
};
Quartiles quartiles(std::vector<double> v);

// Horizontal pelvis speed [m/s] of each consecutive `frames`-frame window of stitched
// parameters [T,93] (translation = pelvis up to a constant offset): |xy(last) - xy(first)|
// / ((frames - 1) / fps). Real primitives and generated motion are cut the same way.
std::vector<double> windowPelvisSpeeds(const at::Tensor& params, double fps, int64_t frames = 10);

// Whether a run goes on: over pairs of consecutive windows of one motion whose first window
// is at least run_speed [m/s], how many there are and in how many the second is that fast
// too. A model whose runs fade into walks shows it here while its speed quantiles still
// hold the first seconds of every run.
struct RunPersistence {
  int64_t fast = 0, kept = 0;
  double share() const;  // kept / fast; NaN without fast windows
};
void countRunPersistence(const std::vector<double>& speeds, double run_speed, RunPersistence& p);

}  // namespace gm
