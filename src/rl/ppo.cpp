#include "rl/ppo.h"

#include <torch/optim/optimizer.h>
#include <torch/torch.h>

#include <algorithm>
#include <numeric>

#include "train/losses.h"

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

PpoPool makePool(const std::vector<at::Tensor>& states, const std::vector<at::Tensor>& z,
                 const std::vector<at::Tensor>& logp, const std::vector<at::Tensor>& values,
                 const std::vector<at::Tensor>& returns, const std::vector<at::Tensor>& alive) {
  std::vector<at::Tensor> s, zz, lp, v, R;
  for (size_t d = 0; d < states.size(); ++d) {
    auto idx = alive[d].nonzero().squeeze(1);
    if (idx.numel() == 0) continue;
    s.push_back(states[d].index_select(0, idx));
    zz.push_back(z[d].index_select(0, idx));
    lp.push_back(logp[d].index_select(0, idx));
    v.push_back(values[d].index_select(0, idx));
    R.push_back(returns[d].index_select(0, idx));
  }
  PpoPool p;
  if (s.empty()) return p;
  p.states = at::cat(s);
  p.z = at::cat(zz);
  p.logp = at::cat(lp);
  p.returns = at::cat(R);
  auto a = p.returns - at::cat(v);
  p.adv = p.size() > 1 ? (a - a.mean()) / (a.std() + 1e-8) : a * 0;
  return p;
}

std::vector<at::Tensor> minibatchIndices(int64_t n, int64_t size, std::mt19937_64& rng) {
  std::vector<int64_t> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  std::vector<at::Tensor> out;
  for (int64_t i = 0; i < n; i += size) {
    std::vector<int64_t> b(perm.begin() + i, perm.begin() + std::min(n, i + size));
    out.push_back(at::tensor(b, at::kLong));
  }
  return out;
}

PpoStats ppoUpdate(GammaPolicy& policy, torch::optim::Optimizer& opt, const PpoPool& pool,
                   const PpoSettings& s, std::mt19937_64& rng) {
  PpoStats st;
  const int64_t n = pool.size();
  if (n == 0) return st;
  st.samples = n;
  for (int pass = 0; pass < s.passes; ++pass) {
    double pl = 0, vl = 0, kl = 0;
    for (const auto& idx : minibatchIndices(n, s.minibatch, rng)) {
      auto out = policy->forward(pool.states.index_select(0, idx));
      auto logp = gaussianLogProb(pool.z.index_select(0, idx), out.mu, out.logvar);
      auto ratio = at::exp(logp - pool.logp.index_select(0, idx));
      auto A = pool.adv.index_select(0, idx);
      auto surr = at::min(ratio * A, ratio.clamp(1 - s.clip, 1 + s.clip) * A);
      auto policy_loss = -surr.mean();
      auto value_loss = (out.value - pool.returns.index_select(0, idx)).pow(2).mean();
      auto kld = robustKld(gaussianKld(out.mu, out.logvar));
      auto loss = policy_loss + value_loss + s.kld_weight * kld;
      opt.zero_grad();
      loss.backward();
      opt.step();
      const double w = static_cast<double>(idx.numel()) / n;
      pl += w * policy_loss.item<double>();
      vl += w * value_loss.item<double>();
      kl += w * kld.item<double>();
    }
    st.policy_loss = pl;
    st.value_loss = vl;
    st.kld = kl;
    st.passes = pass + 1;
    // Approximate KL of the updated policy to the collecting one, over the whole pool.
    torch::NoGradGuard ng;
    auto out = policy->forward(pool.states);
    st.approx_kl = (pool.logp - gaussianLogProb(pool.z, out.mu, out.logvar)).mean().item<double>();
    if (st.approx_kl >= s.target_kl) break;
  }
  return st;
}

}  // namespace gm
