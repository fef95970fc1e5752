#pragma once
// The policy as the synthesizer's latent source: builds the Eq. 3 state of every
// candidate from its canonical seed and goal, samples z ~ pi(z|s) (or takes the mean),
// and optionally records (state, z, log-prob, value) for PPO.
#include <ATen/core/Generator.h>

#include <vector>

#include "infer/latent.h"
#include "models/gamma_policy.h"

namespace gm {

// Eq. 3: [seed markers | unit vectors from each marker to the goal], [N,t,2*K*3].
at::Tensor policyState(const at::Tensor& seed, const at::Tensor& goal);

class PolicyLatent : public LatentSource {
 public:
  PolicyLatent(GammaPolicy policy, uint64_t seed, bool use_mean = false, bool record = false);
  at::Tensor sample(const LatentRequest& request) override;

  struct Step {
    int t_his = 1;
    at::Tensor states, z, logp, value;  // [N,t,402], [N,Z], [N], [N]
  };
  std::vector<Step> steps;  // one per sample() call when recording

 private:
  GammaPolicy policy_;
  at::Generator gen_;
  bool use_mean_, record_;
};

}  // namespace gm
