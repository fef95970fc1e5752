#include "rl/policy_latent.h"

#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include <cmath>

#include "core/error.h"
#include "models/marker_predictor.h"

namespace gm {

at::Tensor policyState(const at::Tensor& seed, const at::Tensor& goal) {
  return at::cat({seed, goalFeatures(seed, goal)}, 2);
}

at::Tensor OpenFloorMap::sample(const at::Tensor& frame_R, const at::Tensor&) const {
  return at::ones({frame_R.size(0), cells_ * cells_});
}

PolicyLatent::PolicyLatent(GammaPolicy policy, uint64_t seed, bool use_mean, bool record,
                           const FloorMapSource* floor)
    : policy_(std::move(policy)),
      gen_(at::make_generator<at::CPUGeneratorImpl>(seed)),
      use_mean_(use_mean),
      record_(record),
      floor_(floor) {
  const auto& o = policy_->options;
  GAMMA_CHECK(o.map_cells() == 0 || floor_, "this policy sees a walkability map (map_cells ",
              o.map_cells(), "): it needs the scene's floor");
  GAMMA_CHECK(o.map_cells() == 0 || (floor_->cells() == o.map_cells() &&
                                     std::abs(floor_->extent() - o.map_extent()) < 1e-9),
              "the floor map's cells and extent differ from the policy's");
}

at::Tensor PolicyLatent::sample(const LatentRequest& r) {
  GAMMA_CHECK(r.goal.defined(), "the policy needs a goal for every candidate");
  torch::NoGradGuard ng;
  // The policy acts once per run of equal states; each row draws its own z.
  const int64_t N = r.seed.size(0), k = r.repeat > 1 && N % r.repeat == 0 ? r.repeat : 1;
  auto s = policyState(r.seed, r.goal);
  if (policy_->options.map_cells() > 0) {
    GAMMA_CHECK(r.frame_R.defined() && r.frame_t.defined(),
                "a policy with a walkability map needs each candidate's frame");
    auto m = floor_->sample(firstOfRuns(r.frame_R, k), firstOfRuns(r.frame_t, k));
    if (k > 1) m = m.repeat_interleave(k, 0);
    s = at::cat({s, m.unsqueeze(1).expand({-1, s.size(1), -1}).to(s.dtype())}, 2);
  }
  PolicyOutput o = policy_->forward(firstOfRuns(s, k));
  if (k > 1) {
    o.mu = o.mu.repeat_interleave(k, 0);
    o.logvar = o.logvar.repeat_interleave(k, 0);
    o.value = o.value.repeat_interleave(k, 0);
  }
  auto z = use_mean_ ? o.mu : o.mu + at::randn(o.mu.sizes(), gen_) * at::exp(0.5 * o.logvar);
  if (record_) {
    Step st;
    st.t_his = r.t_his;
    st.states = s;
    st.z = z;
    st.logp = gaussianLogProb(z, o.mu, o.logvar);
    st.value = o.value;
    steps.push_back(std::move(st));
  }
  return z;
}

PolicyLatents::PolicyLatents(GammaPolicy main, GammaPolicy fast, double fast_share, uint64_t seed,
                             bool use_mean, const FloorMapFactory& floor) {
  main_ = make(main, seed, use_mean, floor);
  if (!main_ || fast.is_empty()) return;
  fast_ = make(fast, seed ^ 0xfa57ull, use_mean, floor);
  mixed_ = std::make_unique<MixedLatent>(*main_, *fast_, fast_share);
}

std::unique_ptr<PolicyLatent> PolicyLatents::make(GammaPolicy p, uint64_t seed, bool use_mean,
                                                  const FloorMapFactory& floor) {
  if (p.is_empty()) return nullptr;
  const FloorMapSource* map = nullptr;
  if (p->options.map_cells() > 0) {
    floors_.push_back(floor(p->options));
    map = floors_.back().get();
  }
  return std::make_unique<PolicyLatent>(p, seed, use_mean, false, map);
}

LatentSource* PolicyLatents::source() {
  if (mixed_) return mixed_.get();
  return main_.get();
}

}  // namespace gm
