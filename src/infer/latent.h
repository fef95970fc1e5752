#pragma once
// Where the CVAE latents come from. Random generation draws z ~ N(0, I); the policy
// (src/rl) implements the same interface and sees what it needs to act: each
// candidate's seed markers and goal in its own canonical frame.
#include <ATen/core/Generator.h>
#include <ATen/core/Tensor.h>

#include <cstdint>

namespace gm {

struct LatentRequest {
  int t_his = 1;      // seed frames of the predictor that will decode z (1 or 2)
  int64_t depth = 0;  // primitive index in the sequence (0 = first)
  at::Tensor seed;    // [N,t_his,K*3] candidate seeds, canonical frame
  at::Tensor goal;    // [N,3] goal in the candidate's canonical frame, or undefined
  int64_t z_dim = 0;
  // Each candidate's canonical frame in the world (columns of frame_R: its axes; frame_t
  // [N,1,3]: its origin, the pelvis), for a source that looks at the scene.
  at::Tensor frame_R, frame_t;
  // Rows come in runs of `repeat` equal seeds and goals (the children of one search node):
  // a source may look at the first row of each run only.
  int64_t repeat = 1;
};

// The first row of each run of `k` consecutive rows of `a` [n*k,...] -> [n,...] (a view).
at::Tensor firstOfRuns(const at::Tensor& a, int64_t k);

class LatentSource {
 public:
  virtual ~LatentSource() = default;
  virtual at::Tensor sample(const LatentRequest& request) = 0;  // [N,z_dim]
};

// z ~ N(0, std^2 I) from its own generator: the same seed gives the same latents.
class GaussianLatent : public LatentSource {
 public:
  explicit GaussianLatent(uint64_t seed, double std = 1.0);
  at::Tensor sample(const LatentRequest& request) override;

 private:
  at::Generator gen_;
  double std_;
};

// The children of each search node drawn from two sources: in every run of `repeat` rows
// the last round(share * repeat) come from `b`, the others from `a` (both are asked for
// every row, so that each source's generator advances the same whatever the share).
class MixedLatent : public LatentSource {
 public:
  MixedLatent(LatentSource& a, LatentSource& b, double share);
  at::Tensor sample(const LatentRequest& request) override;

 private:
  LatentSource& a_;
  LatentSource& b_;
  double share_;
};

}  // namespace gm
