#pragma once
// PPO for the latent policy (Eq. 10), as the official train_GAMMAPolicy.py does it:
// clipped surrogate + value loss + alpha x robust KL of the policy to N(0, I) (on the
// unclamped log-variance); discounted returns; plain advantages (return - value, no GAE)
// normalised per rollout and step across the clones (`calculate_aes`); separate pools for
// 1-frame and 2-frame steps; up to `passes` passes of shuffled minibatches, stopping after a
// pass whose last minibatch measured an approximate KL >= target_kl before its update.
// Where we differ on purpose: one permutation indexes every tensor of a pool, so states,
// actions, log-probs, returns and advantages stay aligned (the official code shuffles all
// but the returns, so its critic targets belong to other samples).
#include <ATen/core/Tensor.h>

#include <random>
#include <vector>

#include "models/gamma_policy.h"

namespace torch::optim {
class Optimizer;
}

namespace gm {

class GradientReducer;

struct PpoPool {
  at::Tensor states;   // [n,t,402]
  at::Tensor z;        // [n,Z]
  at::Tensor logp;     // [n] at collection
  at::Tensor returns;  // [n]
  at::Tensor adv;      // [n] normalised
  int64_t size() const { return states.defined() ? states.size(0) : 0; }
};

// How advantages are normalised: per (rollout, step) across its clones (official), or
// once over the whole pool (this project's earlier rule, kept for the ablation).
enum class AdvantageNorm { PerStep, Pool };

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

// (return - value) of one step [nodes], normalised (mean, unbiased std) within each of
// `groups` equal, contiguous blocks of nodes (the rollouts), over the alive nodes only;
// a block with fewer than two alive nodes gets zeros. Dead nodes get zeros.
at::Tensor stepAdvantages(const at::Tensor& returns, const at::Tensor& values,
                          const at::Tensor& alive, int64_t groups);

// What a collection recorded, one tensor per step each.
struct PoolSteps {
  std::vector<at::Tensor> states, z, logp, values, returns, alive;  // alive: the row masks
};
// Rows of every step whose mask is set, as one pool. Steps hold `groups` rollouts each
// (episode-major nodes); values at collection give the advantages.
PpoPool makePool(const PoolSteps& steps, int64_t groups,
                 AdvantageNorm norm = AdvantageNorm::PerStep);

// Index sets of one pass: a random permutation cut into minibatches.
std::vector<at::Tensor> minibatchIndices(int64_t n, int64_t size, std::mt19937_64& rng);

// The loss of one minibatch (official calc_loss_policy_val), as named terms.
struct PpoLoss {
  at::Tensor total, policy, value, kld;  // scalars; kld is alpha-free (robust KL)
  at::Tensor approx_kl;                  // mean(old logp - new logp), detached
};
PpoLoss ppoLoss(const PolicyOutput& out, const at::Tensor& z, const at::Tensor& logp_old,
                const at::Tensor& adv, const at::Tensor& returns, const PpoSettings& s);

// Data parallel: `reducer` (made once on the policy, train/grad_reducer.h) sums the
// gradients over ranks while backward runs; required when dist::active().
PpoStats ppoUpdate(GammaPolicy& policy, torch::optim::Optimizer& opt, const PpoPool& pool,
                   const PpoSettings& s, std::mt19937_64& rng, GradientReducer* reducer = nullptr);

}  // namespace gm
