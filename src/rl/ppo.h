#pragma once
// PPO for the latent policy (Eq. 10): clipped surrogate + value loss + alpha x robust KL of
// the policy to N(0, I); discounted returns; plain normalised advantages (as the official
// code); separate pools for 1-frame and 2-frame steps; passes of shuffled minibatches with
// an early stop on the approximate KL. One permutation indexes every tensor of a pool, so
// states, actions, log-probs, returns and advantages stay aligned (the official code
// shuffles all but the returns).
#include <ATen/core/Tensor.h>

#include <random>
#include <vector>

#include "models/gamma_policy.h"

namespace torch::optim {
class Optimizer;
}

namespace gm {

struct PpoPool {
  at::Tensor states;   // [n,t,402]
  at::Tensor z;        // [n,Z]
  at::Tensor logp;     // [n] at collection
  at::Tensor returns;  // [n]
  at::Tensor adv;      // [n] normalised
  int64_t size() const { return states.defined() ? states.size(0) : 0; }
};

struct PpoSettings {
  double clip = 0.2, kld_weight = 10.0, target_kl = 0.02;
  int passes = 3;
  int64_t minibatch = 1024;
};

struct PpoStats {
  double policy_loss = 0, value_loss = 0, kld = 0, approx_kl = 0;
  int passes = 0;
  int64_t samples = 0;
};

// Discounted returns over steps d (rewards [nodes] per step) with masks: a step counts
// when alive; the return of step d bootstraps from step d+1 only while that is alive.
std::vector<at::Tensor> discountedReturns(const std::vector<at::Tensor>& rewards,
                                          const std::vector<at::Tensor>& alive, double discount);

// Rows of every step with t_his == t whose mask is set, as one pool; values at collection
// give the advantages.
PpoPool makePool(const std::vector<at::Tensor>& states, const std::vector<at::Tensor>& z,
                 const std::vector<at::Tensor>& logp, const std::vector<at::Tensor>& values,
                 const std::vector<at::Tensor>& returns, const std::vector<at::Tensor>& alive);

// Index sets of one pass: a random permutation cut into minibatches.
std::vector<at::Tensor> minibatchIndices(int64_t n, int64_t size, std::mt19937_64& rng);

PpoStats ppoUpdate(GammaPolicy& policy, torch::optim::Optimizer& opt, const PpoPool& pool,
                   const PpoSettings& s, std::mt19937_64& rng);

}  // namespace gm
