#pragma once
// The contact score of paper Eq. 11, shared by the metrics (infer/realism.h) and the
// predictor trainer's contact term (train/train_predictor.cpp): one formula, differentiable.
#include <ATen/core/Tensor.h>

namespace gm {

struct ContactOptions {
  double height = 0.05;  // [m] Eq. 11 height threshold
  double speed = 0.075;  // [m/s] Eq. 11 speed threshold
  double fps = 40;       // [Hz]
};

// Eq. 11 on windows [P,F,K,3] (F >= 3): s = exp(-(|min z - floor| - h)+) *
// exp(-(min|v| - v0)+), minima over the markers and frames of each window (the height of
// the lowest marker, so a body sunk into the floor scores below 1), speeds by
// central differences. Returns [P].
at::Tensor contactScore(const at::Tensor& windows, double floor, const ContactOptions& o);

}  // namespace gm
