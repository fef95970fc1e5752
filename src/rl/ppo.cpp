#include "rl/ppo.h"

#include <torch/optim/optimizer.h>
#include <torch/torch.h>

#include <algorithm>
#include <numeric>

#include "core/dist.h"
#include "core/error.h"
#include "train/grad_reducer.h"
#include "train/losses.h"
#include "train/trainer.h"

namespace gm {

std::vector<at::Tensor> discountedReturns(const std::vector<at::Tensor>& r,
                                          const std::vector<at::Tensor>& alive, double discount) {
  const size_t D = r.size();
  std::vector<at::Tensor> out(D);
  at::Tensor next;
  for (size_t k = D; k-- > 0;) {
    out[k] = r[k].clone();
    if (k + 1 < D) out[k] += discount * next * alive[k + 1].to(r[k].scalar_type());
    next = out[k];
  }
  return out;
}

at::Tensor stepAdvantages(const at::Tensor& returns, const at::Tensor& values,
                          const at::Tensor& alive, int64_t groups) {
  const int64_t n = returns.size(0);
  GAMMA_CHECK(groups >= 1 && n % groups == 0, "stepAdvantages: ", n, " nodes do not split into ",
              groups, " rollouts");
  auto m = alive.to(returns.scalar_type()).reshape({groups, -1});
  auto a = (returns - values).reshape({groups, -1}) * m;
  auto cnt = m.sum(1, true);
  auto mean = a.sum(1, true) / cnt.clamp_min(1);
  auto var = ((a - mean).pow(2) * m).sum(1, true) / (cnt - 1).clamp_min(1);
  // Official: (ae - ae.mean()) / (ae.std() + 1e-10), std unbiased.
  auto adv = (a - mean) / (var.sqrt() + 1e-10) * m;
  return at::where(cnt >= 2, adv, at::zeros_like(adv)).reshape({n});
}

PpoPool makePool(const PoolSteps& steps, int64_t groups, AdvantageNorm norm) {
  const std::vector<at::Tensor>&states = steps.states, &z = steps.z, &logp = steps.logp,
        &values = steps.values, &returns = steps.returns, &alive = steps.alive;
  std::vector<at::Tensor> s, zz, lp, A, R;
  for (size_t d = 0; d < states.size(); ++d) {
    auto idx = alive[d].nonzero().squeeze(1);
    if (idx.numel() == 0) continue;
    const at::Tensor adv = norm == AdvantageNorm::PerStep
                               ? stepAdvantages(returns[d], values[d], alive[d], groups)
                               : returns[d] - values[d];
    s.push_back(states[d].index_select(0, idx));
    zz.push_back(z[d].index_select(0, idx));
    lp.push_back(logp[d].index_select(0, idx));
    A.push_back(adv.index_select(0, idx));
    R.push_back(returns[d].index_select(0, idx));
  }
  PpoPool p;
  if (!s.empty()) {
    p.states = at::cat(s);
    p.z = at::cat(zz);
    p.logp = at::cat(lp);
    p.returns = at::cat(R);
    p.adv = at::cat(A);
  }
  if (norm == AdvantageNorm::Pool) {
    // Mean and unbiased std over the pools of all ranks (every rank takes part, even with
    // an empty pool; one rank: the pool's own).
    auto m = at::zeros({3}, at::kDouble);
    if (p.size() > 0) {
      auto a = p.adv.to(at::kDouble);
      m[0] = a.sum();
      m[1] = (a * a).sum();
      m[2] = static_cast<double>(p.size());
    }
    dist::allreduceSum(m);
    const double n = m[2].item<double>(), mean = n > 0 ? m[0].item<double>() / n : 0;
    const double var = n > 1 ? (m[1].item<double>() - n * mean * mean) / (n - 1) : 0;
    if (p.size() > 0)
      p.adv = n > 1 ? (p.adv - mean) / (std::sqrt(std::max(var, 0.0)) + 1e-8) : p.adv * 0;
  }
  return p;
}

namespace {
std::vector<int64_t> shuffled(int64_t n, std::mt19937_64& rng) {
  std::vector<int64_t> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  return perm;
}
}  // namespace

std::vector<at::Tensor> minibatchIndices(int64_t n, int64_t size, std::mt19937_64& rng) {
  const std::vector<int64_t> perm = shuffled(n, rng);
  std::vector<at::Tensor> out;
  for (int64_t i = 0; i < n; i += size) {
    std::vector<int64_t> b(perm.begin() + i, perm.begin() + std::min(n, i + size));
    out.push_back(at::tensor(b, at::kLong));
  }
  return out;
}

PpoLoss ppoLoss(const PolicyOutput& out, const at::Tensor& z, const at::Tensor& logp_old,
                const at::Tensor& adv, const at::Tensor& returns, const PpoSettings& s) {
  PpoLoss l;
  // The density uses the clamped log-variance (the official act_distrib), the KL the raw one.
  auto logp = gaussianLogProb(z, out.mu, out.logvar);
  auto ratio = at::exp(logp - logp_old);
  // Batch means through dist::shardMean: under data-parallel training every rank's terms
  // are those of the whole minibatch (the KLD before its nonlinear robust transform, the
  // approximate KL that decides the early stop). An empty part contributes 0.
  auto mean = [](const at::Tensor& x) { return dist::shardMean(x.numel() ? x.mean() : x.sum()); };
  l.policy = -mean(at::min(ratio * adv, ratio.clamp(1 - s.clip, 1 + s.clip) * adv));
  l.value = mean((out.value - returns).pow(2));
  const at::Tensor& lv = out.logvar_raw.defined() ? out.logvar_raw : out.logvar;
  l.kld = robustKld(dist::shardMean(gaussianKld(out.mu, lv)));
  l.total = l.policy + l.value + s.kld_weight * l.kld;
  l.approx_kl = mean(logp_old - logp).detach();
  return l;
}

PpoStats ppoUpdate(GammaPolicy& policy, torch::optim::Optimizer& opt, const PpoPool& pool,
                   const PpoSettings& s, std::mt19937_64& rng, GradientReducer* reducer) {
  PpoStats st;
  const int64_t n = pool.size();
  GAMMA_CHECK(reducer || !dist::active(),
              "ppoUpdate: data-parallel training sums the gradients through a GradientReducer");
  // Data parallel: every rank cuts its own pool into the number of minibatches one process
  // would cut the pools of all ranks into, so all ranks step together; each minibatch's
  // terms and gradients are those of the union of the ranks' parts.
  int64_t N = n;
  if (dist::world() > 1) {
    auto t = at::full({1}, static_cast<double>(n), at::kDouble);
    dist::allreduceSum(t);
    N = static_cast<int64_t>(t.item<double>());
  }
  if (N == 0) return st;
  st.samples = N;
  for (int pass = 0; pass < s.passes; ++pass) {
    double pl = 0, vl = 0, kl = 0;
    std::vector<at::Tensor> parts;
    at::Tensor totals;  // [M] rows of each minibatch over all ranks
    if (dist::world() == 1) {
      parts = minibatchIndices(n, s.minibatch, rng);
    } else {
      const int64_t M = (N + s.minibatch - 1) / s.minibatch;
      auto perm = at::tensor(shuffled(n, rng), at::kLong);
      totals = at::zeros({M}, at::kDouble);
      for (int64_t k = 0, at_ = 0; k < M; ++k) {
        const int64_t size = n / M + (k < n % M ? 1 : 0);
        parts.push_back(perm.narrow(0, at_, size));
        totals[k] = static_cast<double>(size);
        at_ += size;
      }
      dist::allreduceSum(totals);
    }
    for (size_t k = 0; k < parts.size(); ++k) {
      const at::Tensor& idx = parts[k];
      const int64_t total =
          totals.defined() ? static_cast<int64_t>(totals[k].item<double>()) : idx.numel();
      dist::ShardScope scope(dist::Shard{0, idx.numel(), std::max<int64_t>(1, total)});
      // A rank whose pool is empty still takes part, with zero rows.
      const auto& o = policy->options;
      const bool none = pool.size() == 0;
      auto out = policy->forward(none ? at::zeros({0, 1, o.inputDim()})
                                      : pool.states.index_select(0, idx));
      PpoLoss l = ppoLoss(out, none ? at::zeros({0, o.z_dim()}) : pool.z.index_select(0, idx),
                          none ? at::zeros({0}) : pool.logp.index_select(0, idx),
                          none ? at::zeros({0}) : pool.adv.index_select(0, idx),
                          none ? at::zeros({0}) : pool.returns.index_select(0, idx), s);
      if (reducer) {
        reducer->begin();
        l.total.backward();
        reducer->finish();
      } else {
        opt.zero_grad();
        l.total.backward();
      }
      opt.step();
      const double w = static_cast<double>(total) / N;
      pl += w * l.policy.item<double>();
      vl += w * l.value.item<double>();
      kl += w * l.kld.item<double>();
      // Official: the KL check reads the last minibatch of the pass, measured before its
      // update (kld_thresh of calc_loss_policy_val).
      st.approx_kl = l.approx_kl.item<double>();
    }
    st.policy_loss = pl;
    st.value_loss = vl;
    st.kld = kl;
    st.passes = pass + 1;
    if (st.approx_kl >= s.target_kl) break;
  }
  return st;
}

}  // namespace gm
