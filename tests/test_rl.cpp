// Goal-driven policy: reward terms on hand-made configurations, PPO on a toy problem,
// minibatch alignment, episodes and the control evaluation on small random networks.
#include <ATen/ATen.h>
#include <gtest/gtest.h>
#include <torch/optim/adam.h>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/error.h"
#include "core/fs.h"
#include "infer/infer_config.h"
#include "infer/latent.h"
#include "infer/models.h"
#include "infer/synthesizer.h"
#include "models/checkpoint.h"
#include "models/gamma_policy.h"
#include "models/load.h"
#include "rl/episodes.h"
#include "rl/evaluate_control.h"
#include "rl/policy_latent.h"
#include "rl/ppo.h"
#include "rl/rewards.h"
#include "rl/rl_config.h"
#include "rl/train_policy.h"
#include "test_models.h"
#include "test_util.h"
#include "train/losses.h"

namespace gm {
namespace {

// One primitive of 10 frames, 2 markers: pelvis walking +x at 1 m/s on flat ground,
// hips across the x axis so the body faces +y... unless rotated.
struct Walk {
  at::Tensor markers = at::zeros({1, 10, 2, 3});
  at::Tensor joints = at::zeros({1, 10, 3, 3});
  at::Tensor pose = at::zeros({1, 10, 63});
};

Walk walkX(double dz = 0) {
  Walk w;
  for (int f = 0; f < 10; ++f) {
    const float x = static_cast<float>(f / 40.0);
    const float z = 0.9f + static_cast<float>(dz * f / 9.0);
    // pelvis, left hip (+y side), right hip (-y side): x axis = left->right = -y, so the
    // facing y axis = z cross x = +x.
    w.joints[0][f][0] = at::tensor({x, 0.f, z});
    w.joints[0][f][1] = at::tensor({x, 0.1f, z});
    w.joints[0][f][2] = at::tensor({x, -0.1f, z});
    w.markers[0][f][0] = at::tensor({x, 0.f, 0.02f});
    w.markers[0][f][1] = at::tensor({0.f, 0.f, 0.02f});  // a planted foot
  }
  return w;
}

TEST(Rewards, TermsOnHandMadeConfigurations) {
  RewardConfig w;
  w.weight_vposer = 0;
  Walk a = walkX();
  // Goal straight ahead: path and orientation rewards are 1.
  auto ahead = at::tensor({5.f, 0.f, 0.f}).reshape({1, 3});
  StepRewards r = stepRewards(a.markers, a.joints, a.pose, ahead, w, nullptr, 40);
  EXPECT_NEAR(r.path.item<double>(), 1.0, 1e-6);
  EXPECT_NEAR(r.ori.item<double>(), 1.0, 1e-6);
  // Planted marker (speed 0) and no pelvis height change: contact reward 1.
  EXPECT_NEAR(r.contact.item<double>(), 1.0, 1e-6);
  EXPECT_NEAR(r.dist.item<double>(), 5.0 - 9.0 / 40.0, 1e-5);
  EXPECT_NEAR(r.total.item<double>(), 1 + 0.5 + 1, 1e-5);
  // Goal behind: both 0. Goal to the side: both 1/2.
  auto behind = at::tensor({-5.f, 0.f, 0.f}).reshape({1, 3});
  r = stepRewards(a.markers, a.joints, a.pose, behind, w, nullptr, 40);
  EXPECT_NEAR(r.path.item<double>(), 0.0, 1e-6);
  EXPECT_NEAR(r.ori.item<double>(), 0.0, 1e-6);
  auto side = at::tensor({9.f / 40.f, 5.f, 0.f}).reshape({1, 3});
  r = stepRewards(a.markers, a.joints, a.pose, side, w, nullptr, 40);
  EXPECT_NEAR(r.ori.item<double>(), 0.5, 1e-5);
  // Pelvis rising 0.1 m within the primitive: exp(-0.1).
  Walk b = walkX(0.1);
  r = stepRewards(b.markers, b.joints, b.pose, ahead, w, nullptr, 40);
  EXPECT_NEAR(r.contact.item<double>(), std::exp(-0.1), 1e-5);
  // Every marker moving at 1 m/s (no planted foot): exp(-1).
  b = walkX();
  b.markers.select(2, 1).copy_(b.markers.select(2, 0));
  r = stepRewards(b.markers, b.joints, b.pose, ahead, w, nullptr, 40);
  EXPECT_NEAR(r.contact.item<double>(), std::exp(-1.0), 1e-4);
  // Goal bonus (Eq. 9): (L - d)/L, 1 once within the threshold, 0 beyond L (official
  // L = goal_disturb_sigma = 10 m, the env default).
  EXPECT_EQ(PolicyEnvConfig{}.bonus_range, 10);
  auto gb = goalBonus(at::tensor({5.0, 0.5, 12.0, 2.5}), 10, 0.75);
  EXPECT_NEAR(gb[0].item<double>(), 0.5, 1e-9);
  EXPECT_NEAR(gb[1].item<double>(), 1.0, 1e-9);
  EXPECT_NEAR(gb[2].item<double>(), 0.0, 1e-9);
  EXPECT_NEAR(gb[3].item<double>(), 0.75, 1e-9);
}

TEST(Rewards, ProgressPaysTheClosingSpeed) {
  RewardConfig w;
  w.weight_vposer = 0;
  w.weight_progress = 2;
  w.progress_speed = 2.5;
  Walk a = walkX();  // the pelvis walks 1 m/s along x for 9 frames at 40 fps
  auto ahead = at::tensor({5.f, 0.f, 0.f}).reshape({1, 3});
  StepRewards r = stepRewards(a.markers, a.joints, a.pose, ahead, w, nullptr, 40);
  EXPECT_NEAR(r.progress.item<double>(), 1.0 / 2.5, 1e-5);
  EXPECT_NEAR(r.total.item<double>(), 1 + 0.5 + 1 + 2 * 0.4, 1e-5);
  // Walking away earns nothing (clamped at 0, not negative).
  auto behind = at::tensor({-5.f, 0.f, 0.f}).reshape({1, 3});
  r = stepRewards(a.markers, a.joints, a.pose, behind, w, nullptr, 40);
  EXPECT_NEAR(r.progress.item<double>(), 0.0, 1e-6);
  // Passing a goal 0.1 m ahead ends 0.125 m beyond it: no progress.
  auto near = at::tensor({0.1f, 0.f, 0.f}).reshape({1, 3});
  r = stepRewards(a.markers, a.joints, a.pose, near, w, nullptr, 40);
  EXPECT_NEAR(r.progress.item<double>(), 0.0, 1e-6);
  // Faster than progress_speed: the whole term, no more.
  w.progress_speed = 0.5;
  r = stepRewards(a.markers, a.joints, a.pose, ahead, w, nullptr, 40);
  EXPECT_NEAR(r.progress.item<double>(), 1.0, 1e-6);
}

TEST(Rewards, ArrivePaysForRestNearTheGoal) {
  RewardConfig w;
  w.weight_vposer = 0;
  w.weight_arrive = 3;
  w.arrive_radius = 1.0;
  w.arrive_speed = 0.5;
  Walk a = walkX();  // 1 m/s along x, the pelvis ends at x = 0.225
  auto near = at::tensor({0.5f, 0.f, 0.f}).reshape({1, 3});
  StepRewards r = stepRewards(a.markers, a.joints, a.pose, near, w, nullptr, 40);
  EXPECT_NEAR(r.arrive.item<double>(), std::exp(-1.0 / 0.5), 1e-5);  // walking: exp(-v/s)
  EXPECT_NEAR(r.total.item<double>(),
              r.path.item<double>() + 0.5 * r.ori.item<double>() + r.contact.item<double>() +
                  3 * std::exp(-2.0),
              1e-5);
  // Standing still at the goal: the whole term. Slowing over the last frames counts, the
  // speed earlier in the primitive does not.
  Walk s = walkX();
  s.joints.narrow(1, 7, 3).copy_(s.joints.narrow(1, 7, 1).expand({1, 3, 3, 3}));
  r = stepRewards(s.markers, s.joints, s.pose, near, w, nullptr, 40);
  EXPECT_NEAR(r.arrive.item<double>(), 1.0, 1e-6);
  // Beyond the radius nothing, walking or standing.
  auto far = at::tensor({5.f, 0.f, 0.f}).reshape({1, 3});
  for (const Walk* x : {&a, &s})
    EXPECT_NEAR(
        stepRewards(x->markers, x->joints, x->pose, far, w, nullptr, 40).arrive.item<double>(), 0.0,
        1e-9);
  // Off by default: the paper's reward.
  EXPECT_EQ(RewardConfig{}.weight_arrive, 0);
}

TEST(Rewards, RestTakesThePlaceOfTravelAtTheGoal) {
  RewardConfig w;
  w.weight_vposer = 0;
  w.weight_progress = 2;
  w.arrive_speed = 0.5;
  Walk a = walkX();  // 1 m/s along x from x = 0
  Walk s = walkX();  // the same, standing still over its last three frames
  s.joints.narrow(1, 7, 3).copy_(s.joints.narrow(1, 7, 1).expand({1, 3, 3, 3}));
  auto ahead = at::tensor({0.3f, 0.f, 0.f}).reshape({1, 3});
  // Off: walking straight at the goal earns the whole path term, standing less.
  StepRewards walk = stepRewards(a.markers, a.joints, a.pose, ahead, w, nullptr, 40);
  EXPECT_NEAR(walk.path.item<double>(), 1.0, 1e-5);
  // On, the primitive starting 0.3 m from the goal: rest pays, travel does not.
  w.rest_radius = 0.5;
  walk = stepRewards(a.markers, a.joints, a.pose, ahead, w, nullptr, 40);
  EXPECT_NEAR(walk.path.item<double>(), std::exp(-1.0 / 0.5), 1e-5);
  EXPECT_NEAR(walk.progress.item<double>(), std::exp(-1.0 / 0.5), 1e-5);
  StepRewards rest = stepRewards(s.markers, s.joints, s.pose, ahead, w, nullptr, 40);
  EXPECT_NEAR(rest.path.item<double>(), 1.0, 1e-6);
  EXPECT_NEAR(rest.progress.item<double>(), 1.0, 1e-6);
  EXPECT_GT(rest.total.item<double>(), walk.total.item<double>() + 2 * (1 - std::exp(-2.0)));
  // Graded: the standing body ends at x = 0.175, 0.125 m short of the goal: 1 - 0.125 / 0.5.
  w.rest_graded = true;
  rest = stepRewards(s.markers, s.joints, s.pose, ahead, w, nullptr, 40);
  EXPECT_NEAR(rest.path.item<double>(), 0.75, 1e-5);
  EXPECT_NEAR(rest.progress.item<double>(), 0.75, 1e-5);
  w.rest_graded = false;
  // A primitive starting beyond the radius keeps the paper's terms.
  auto far = at::tensor({5.f, 0.f, 0.f}).reshape({1, 3});
  walk = stepRewards(a.markers, a.joints, a.pose, far, w, nullptr, 40);
  EXPECT_NEAR(walk.path.item<double>(), 1.0, 1e-5);
  EXPECT_NEAR(walk.progress.item<double>(), 1.0 / 2.5, 1e-5);
}

TEST(Rewards, PolicyStateHoldsUnitVectorsToTheGoal) {
  auto seed = at::tensor({0.f, 0.f, 0.f, 1.f, 0.f, 0.f}).reshape({1, 1, 6});
  auto goal = at::tensor({0.f, 2.f, 0.f}).reshape({1, 3});
  auto s = policyState(seed, goal);
  ASSERT_EQ(s.size(2), 12);
  EXPECT_TRUE(at::allclose(s[0][0].narrow(0, 0, 6), seed[0][0]));
  EXPECT_TRUE(at::allclose(s[0][0].narrow(0, 6, 3), at::tensor({0.f, 1.f, 0.f})));
  const float r5 = static_cast<float>(1 / std::sqrt(5.0));
  EXPECT_TRUE(at::allclose(s[0][0].narrow(0, 9, 3), at::tensor({-r5, 2 * r5, 0.f}), 1e-5));
}

TEST(Ppo, ReturnsAreDiscountedAndMasked) {
  // Two nodes, three steps; node 1 stops after step 1.
  std::vector<at::Tensor> r = {at::tensor({1.0, 1.0}), at::tensor({1.0, 2.0}),
                               at::tensor({1.0, 5.0})};
  std::vector<at::Tensor> a = {at::ones({2}, at::kBool), at::ones({2}, at::kBool),
                               at::tensor({1, 0}).to(at::kBool)};
  auto R = discountedReturns(r, a, 0.5);
  EXPECT_NEAR(R[0][0].item<double>(), 1 + 0.5 + 0.25, 1e-12);
  EXPECT_NEAR(R[1][1].item<double>(), 2.0, 1e-12);  // no bootstrap from the dead step
  EXPECT_NEAR(R[0][1].item<double>(), 1 + 0.5 * 2, 1e-12);
}

TEST(Ppo, MinibatchesKeepStatesActionsAndReturnsAligned) {
  // Row i carries the value i in every tensor: any misalignment shows up.
  const int64_t n = 103;
  auto ids = at::arange(n, at::kFloat);
  std::vector<at::Tensor> states = {ids.reshape({n, 1, 1}).expand({n, 1, 4}).contiguous()};
  std::vector<at::Tensor> z = {ids.reshape({n, 1}).expand({n, 3}).contiguous()};
  std::vector<at::Tensor> alive = {at::ones({n}, at::kBool)};
  PpoPool p = makePool({states, z, {ids}, {at::zeros({n})}, {ids}, alive}, 1);
  std::mt19937_64 rng(5);
  int64_t seen = 0;
  for (const auto& idx : minibatchIndices(n, 16, rng)) {
    auto s = p.states.index_select(0, idx).select(2, 0).select(1, 0);
    EXPECT_TRUE(at::equal(s, p.returns.index_select(0, idx)));
    EXPECT_TRUE(at::equal(s, p.z.index_select(0, idx).select(1, 2)));
    EXPECT_TRUE(at::equal(s, p.logp.index_select(0, idx)));
    seen += idx.numel();
  }
  EXPECT_EQ(seen, n);
  // Advantages are normalised returns - values here.
  EXPECT_NEAR(p.adv.mean().item<double>(), 0.0, 1e-5);
  EXPECT_NEAR(p.adv.std().item<double>(), 1.0, 1e-4);
}

// Official calculate_aes: (return - value) normalised per step across the clones of one
// rollout, not over the whole pool.
TEST(Ppo, AdvantagesAreNormalisedPerRolloutAndStep) {
  // Two rollouts of three clones, two steps. Step 0: rollout 0 has a = 1, 2, 3 (mean 2,
  // std 1), rollout 1 has a = 10, 20, 30 (mean 20, std 10); both give -1, 0, 1.
  auto R0 = at::tensor({1.0, 2.0, 3.0, 10.0, 20.0, 30.0});
  auto V0 = at::zeros({6}, at::kDouble);
  auto all = at::ones({6}, at::kBool);
  auto a0 = stepAdvantages(R0, V0, all, 2);
  auto want = at::tensor({-1.0, 0.0, 1.0, -1.0, 0.0, 1.0});
  EXPECT_TRUE(at::allclose(a0, want, 1e-9, 1e-9)) << a0;
  // Values are subtracted first; a dead node is left out of its rollout's statistics.
  auto R1 = at::tensor({5.0, 7.0, 100.0, 4.0, 4.0, 6.0});
  auto V1 = at::tensor({1.0, 1.0, 0.0, 0.0, 0.0, 0.0});
  auto alive1 = at::tensor({1, 1, 0, 1, 1, 1}).to(at::kBool);
  auto a1 = stepAdvantages(R1, V1, alive1, 2);
  const double s2 = std::sqrt(2.0), s43 = std::sqrt(4.0 / 3.0);  // stds of {4,6}, {4,4,6}
  auto want1 = at::tensor(
      {-1 / s2, 1 / s2, 0.0, (4 - 14.0 / 3) / s43, (4 - 14.0 / 3) / s43, (6 - 14.0 / 3) / s43});
  EXPECT_TRUE(at::allclose(a1, want1, 1e-6, 1e-6)) << a1;
  // In a pool: each step keeps its own normalisation (pool-wide would mix the steps'
  // offsets: step 0 here is all below step 1).
  std::vector<at::Tensor> st = {at::zeros({6, 1, 2}), at::zeros({6, 1, 2})};
  std::vector<at::Tensor> z = {at::zeros({6, 1}), at::zeros({6, 1})};
  std::vector<at::Tensor> lp = {at::zeros({6}), at::zeros({6})};
  std::vector<at::Tensor> v = {at::zeros({6}), at::zeros({6})};
  std::vector<at::Tensor> ret = {R0.to(at::kFloat), (R0 + 1000).to(at::kFloat)};
  PpoPool p = makePool({st, z, lp, v, ret, {all, all}}, 2);
  ASSERT_EQ(p.size(), 12);
  EXPECT_TRUE(at::allclose(p.adv, at::cat({want, want}).to(at::kFloat), 1e-5, 1e-5)) << p.adv;
  PpoPool q = makePool({st, z, lp, v, ret, {all, all}}, 2, AdvantageNorm::Pool);
  EXPECT_LT(q.adv.narrow(0, 0, 6).max().item<double>(), q.adv.narrow(0, 6, 6).min().item<double>());
  EXPECT_THROW(stepAdvantages(R0, V0, all, 4), CheckError);
}

// The KL regulariser reads the unclamped log-variance (official), so a variance outside
// [min_logvar, max_logvar] is still pulled back, while the clamped one gives the density.
TEST(Ppo, KlGradientReachesALogVarianceBeyondTheClamp) {
  PolicyOutput out;
  out.mu = at::zeros({2, 3});
  out.logvar_raw = at::full({2, 3}, 4.0).set_requires_grad(true);  // beyond +2.5
  out.logvar = out.logvar_raw.clamp(-2.5, 2.5);
  out.value = at::zeros({2});
  auto z = at::ones({2, 3});
  PpoSettings s;
  PpoLoss l = ppoLoss(out, z, gaussianLogProb(z, out.mu, out.logvar).detach(), at::ones({2}),
                      at::zeros({2}), s);
  l.total.backward();
  auto g = out.logvar_raw.grad();
  ASSERT_TRUE(g.defined());
  // d/dlv of 10 * robust(0.5 * mean(-1 - lv + exp(lv))) at lv = 4: positive (pulls down).
  const double k = 0.5 * (-1 - 4 + std::exp(4.0));
  const double want = 10 * k / std::sqrt(1 + k * k) * 0.5 * (std::exp(4.0) - 1) / 6;
  EXPECT_NEAR(g[0][0].item<double>(), want, 1e-3 * want);
  EXPECT_EQ(l.approx_kl.item<double>(), 0.0);  // same policy as at collection
  // The KL is the one of the raw log-variance.
  EXPECT_NEAR(l.kld.item<double>(), std::sqrt(1 + k * k) - 1, 1e-3);
}

// The KL early stop reads the last minibatch of a pass before its update (official): on
// the first pass that is the collecting policy itself, so the KL is exactly 0.
TEST(Ppo, KlEarlyStopReadsTheLastMinibatchBeforeItsUpdate) {
  torch::manual_seed(3);
  GammaPolicyOptions o;
  o.state_dim(4).h_dim(16).z_dim(2).n_blocks(1);
  GammaPolicy pi(o);
  torch::optim::Adam opt(pi->parameters(), torch::optim::AdamOptions(1e-2));
  auto states = at::randn({32, 1, 4});
  at::Tensor zz, logp, v;
  {
    torch::NoGradGuard ng;
    auto out = pi->forward(states);
    zz = out.mu + at::randn(out.mu.sizes());
    logp = gaussianLogProb(zz, out.mu, out.logvar);
    v = out.value;
  }
  auto pool =
      makePool({{states}, {zz}, {logp}, {v}, {-zz.pow(2).sum(1)}, {at::ones({32}, at::kBool)}}, 4);
  PpoSettings s;
  s.minibatch = 32;  // one minibatch per pass
  s.target_kl = 0;
  std::mt19937_64 rng(2);
  PpoStats st = ppoUpdate(pi, opt, pool, s, rng);
  EXPECT_EQ(st.passes, 1);
  EXPECT_EQ(st.approx_kl, 0.0);
  s.target_kl = 10;
  st = ppoUpdate(pi, opt, pool, s, rng);
  EXPECT_EQ(st.passes, 3);
  EXPECT_NE(st.approx_kl, 0.0);  // the policy moved during the first passes
}

// Training episodes (official use_early_stop false) run every clone for the whole
// horizon, also after it reached the goal; the Eq. 9 bonus of each clone is the same on
// every step, from its closest approach and L = env.bonus_range.
TEST(Episodes, TrainingRunsClonesPastTheGoalWithAConstantBonus) {
  InferenceModels m = test::loadTiny();
  PolicyEnvConfig env;
  env.episodes = 2;
  env.clones = 3;
  env.max_depth = 4;
  env.goal_thresh = 50;  // every clone is at the goal from its first primitive on
  const Episodes ep = makeEpisodes(m, env, 11, 0, env.episodes);
  RewardConfig only_bonus{0, 0, 0, 0, 1};
  auto run = [&](RolloutOptions::Stop stop, const PolicyEnvConfig& e) {
    Synthesizer synth(m, SynthesisConfig{}, SearchConfig{}, false);
    synth.start(ep.bodies);
    GaussianLatent z(5);
    return runEpisodes(synth, z, ep, rolloutOptions(e, stop, only_bonus), nullptr);
  };
  Rollout never = run(RolloutOptions::Stop::Never, env);
  EXPECT_EQ(never.steps, 4);
  for (int d = 0; d < 4; ++d) {
    EXPECT_TRUE(never.alive[d].all().item<bool>()) << "step " << d;
    EXPECT_TRUE(at::allclose(never.reward[d], at::ones({6}))) << never.reward[d];
  }
  EXPECT_TRUE((never.reached_step == 1).all().item<bool>());
  // The earlier rule ends each clone at the goal: one step only.
  EXPECT_EQ(run(RolloutOptions::Stop::CloneAtGoal, env).steps, 1);
  // Goals out of reach: the bonus is ((L - d*) / L)+ of each clone's closest approach,
  // the same on every step; L comes from the config.
  for (double L : {10.0, 30.0}) {
    PolicyEnvConfig far = env;
    far.goal_thresh = 0.75;
    far.bonus_range = L;
    Rollout r = run(RolloutOptions::Stop::Never, far);
    auto want = ((L - r.min_dist) / L).clamp_min(0);
    for (int d = 0; d < r.steps; ++d)
      EXPECT_TRUE(at::allclose(r.reward[d], want, 1e-5, 1e-6)) << "L " << L << " step " << d;
  }
  // And the trainer uses that rule unless asked for the old one.
  const TrainPolicyConfig defaults;
  EXPECT_FALSE(defaults.stop_at_goal);
}

TEST(Ppo, ToyProblemImprovesTheObjective) {
  // One-step bandit: reward = -|z - target|^2 with target = (1.5, -1, ...). PPO must move
  // the policy mean toward the target and raise the mean reward.
  torch::manual_seed(0);
  GammaPolicyOptions o;
  o.state_dim(4).h_dim(32).z_dim(2).n_blocks(1);
  GammaPolicy pi(o);
  torch::optim::Adam opt(pi->parameters(), torch::optim::AdamOptions(3e-3));
  auto target = at::tensor({1.5f, -1.0f});
  auto states = at::ones({256, 1, 4});
  PpoSettings s;
  s.kld_weight = 0.0;
  s.minibatch = 64;
  s.target_kl = 1.0;
  std::mt19937_64 rng(1);
  auto mean_reward = [&] {
    torch::NoGradGuard ng;
    auto out = pi->forward(states.narrow(0, 0, 1));
    return -(out.mu[0] - target).pow(2).sum().item<double>();
  };
  // One PPO iteration: sample 256 actions, reward them, update.
  auto iterate = [&] {
    at::Tensor z, logp, v;
    {
      torch::NoGradGuard ng;
      auto out = pi->forward(states);
      z = out.mu + at::randn(out.mu.sizes()) * at::exp(0.5 * out.logvar);
      logp = gaussianLogProb(z, out.mu, out.logvar);
      v = out.value;
    }
    auto r = -(z - target).pow(2).sum(1);
    ppoUpdate(pi, opt, makePool({{states}, {z}, {logp}, {v}, {r}, {at::ones({256}, at::kBool)}}, 1),
              s, rng);
  };
  const double before = mean_reward();
  for (int it = 0; it < 60; ++it) iterate();
  const double after = mean_reward();
  EXPECT_GT(after, before + 1.0) << "before " << before << " after " << after;
  EXPECT_GT(after, -0.3);
  // With a large KL weight the policy instead stays near N(0, I).
  s.kld_weight = 100;
  for (int it = 0; it < 40; ++it) iterate();
  torch::NoGradGuard ng;
  EXPECT_LT(pi->forward(states.narrow(0, 0, 1)).mu.abs().max().item<double>(), 0.8);
}

TEST(Ppo, LogProbMatchesTheGaussianDensity) {
  auto z = at::tensor({0.5, -1.0}, at::kDouble).reshape({1, 2});
  auto mu = at::tensor({0.0, 0.0}, at::kDouble).reshape({1, 2});
  auto lv = at::tensor({0.0, std::log(4.0)}, at::kDouble).reshape({1, 2});
  const double want = -0.5 * 0.25 - 0.5 * std::log(2 * M_PI) +
                      (-0.5 * 1.0 / 4.0 - 0.5 * std::log(4.0) - 0.5 * std::log(2 * M_PI));
  EXPECT_NEAR(gaussianLogProb(z, mu, lv).item<double>(), want, 1e-12);
}

TEST(Policy, TrainingRunsResumesAndFeedsTheControlTable) {
  const std::string dir = test::scratchDir("rl_train");
  std::ofstream(dir + "/p.yaml") << test::tinyModelsYaml()
                                 << "env: {episodes: 2, clones: 4, max_depth: 5}\n"
                                    "model: {h_dim: 32, n_blocks: 1}\n"
                                    "ppo: {num_epochs: 3, save_every: 2, minibatch: 16}\n"
                                    "output_dir: pol\n";
  TrainPolicyConfig c = loadTrainPolicyConfig(dir + "/p.yaml");
  TrainFlags f;
  f.quiet = true;
  f.stop_after = 2;
  PolicyTrainResult a = trainPolicy(c, f);
  EXPECT_EQ(a.epochs_run, 2);
  ASSERT_EQ(a.log.size(), 2u);
  EXPECT_GT(a.log[0].env_steps_per_s, 0);
  EXPECT_GE(a.log[0].success, 0);
  EXPECT_LE(a.log[0].success, 1);
  f.stop_after = -1;
  f.resume = true;
  PolicyTrainResult b = trainPolicy(c, f);
  EXPECT_EQ(b.epochs_run, 1);
  EXPECT_EQ(b.log[0].epoch, 3);
  EXPECT_TRUE(std::filesystem::exists(dir + "/pol/training.png"));
  // The log keeps one row per epoch across the resume.
  std::ifstream in(dir + "/pol/log.csv");
  int lines = 0;
  for (std::string l; std::getline(in, l);) ++lines;
  EXPECT_EQ(lines, 4);

  std::ofstream(dir + "/e.yaml")
      << test::tinyModelsYaml()
      << "env: {episodes: 3, clones: 4, max_depth: 4}\n"
         "rows:\n  - {name: random, latent: gaussian}\n"
         "  - {name: policy, policy: pol/checkpoints/last.pt}\n"
         "  - {name: policy top2, policy: pol/checkpoints/last.pt, keep: 2}\n"
         // Children from a second policy: none of them (the row above again), half of them.
         "  - {name: mixed none, policy: pol/checkpoints/last.pt, keep: 2,\n"
         "     fast_policy: pol/checkpoints/epoch-0002.pt, fast_share: 0}\n"
         "  - {name: mixed half, policy: pol/checkpoints/last.pt, keep: 2,\n"
         "     fast_policy: pol/checkpoints/epoch-0002.pt, fast_share: 0.5}\n"
         // The row's own synthesis keys: the floor anchor moves the bodies, so the row
         // differs from the same row without it.
         "  - {name: anchored, policy: pol/checkpoints/last.pt, keep: 2,\n"
         "     synthesis: {floor_anchor: true}}\n"
         // The row's own search keys: a goal term 1000 times the official one picks
         // other children than row 2's.
         "  - {name: pulled, policy: pol/checkpoints/last.pt, keep: 2,\n"
         "     search: {weight_goal: 50}}\n"
         "output_dir: eval\n";
  ControlResult r = runEvaluateControl(loadEvaluateControlConfig(dir + "/e.yaml"), true);
  ASSERT_EQ(r.rows.size(), 7u);
  EXPECT_NE(r.rows[6].avg_dist, r.rows[2].avg_dist);
  EXPECT_DOUBLE_EQ(r.rows[3].avg_dist, r.rows[2].avg_dist);
  EXPECT_DOUBLE_EQ(r.rows[3].contact, r.rows[2].contact);
  EXPECT_NE(r.rows[4].avg_dist, r.rows[2].avg_dist);
  EXPECT_NE(r.rows[5].avg_dist, r.rows[2].avg_dist);
  for (const auto& row : r.rows) {
    EXPECT_EQ(row.pairs, 3);
    EXPECT_GE(row.success, 0);
    EXPECT_LE(row.success, 1);
    EXPECT_GT(row.avg_dist, 0);
    EXPECT_GT(row.contact, 0);
    EXPECT_LE(row.contact, 1);
  }
  EXPECT_NE(r.markdown.find("| policy top2 |"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir + "/eval/table1.csv"));
}

TEST(Policy, PatienceStopsWhenSuccessStopsImprovingAndKeepsTheBestEpoch) {
  const std::string dir = test::scratchDir("rl_patience");
  std::ofstream(dir + "/p.yaml") << test::tinyModelsYaml()
                                 << "env: {episodes: 2, clones: 4, max_depth: 5}\n"
                                    "model: {h_dim: 32, n_blocks: 1}\n"
                                    "ppo: {num_epochs: 30, patience: 2, save_every: 50,\n"
                                    "      minibatch: 16}\n"
                                    "output_dir: pol\n";
  TrainPolicyConfig c = loadTrainPolicyConfig(dir + "/p.yaml");
  TrainFlags f;
  f.quiet = true;
  PolicyTrainResult a = trainPolicy(c, f);
  // The log, read back: the first epoch of the highest success, and the run's length.
  std::ifstream in(dir + "/pol/log.csv");
  std::string line;
  std::getline(in, line);
  std::vector<double> success;
  while (std::getline(in, line)) success.push_back(std::stod(line.substr(line.find(',') + 1)));
  ASSERT_FALSE(success.empty());
  const int best =
      1 + static_cast<int>(std::max_element(success.begin(), success.end()) - success.begin());
  const int want = std::min(30, best + 2);
  EXPECT_EQ(static_cast<int>(success.size()), want);
  EXPECT_EQ(a.epochs_run, want);
  EXPECT_EQ(a.best_epoch, best);
  EXPECT_EQ(a.converged, want < 30);
  EXPECT_EQ(readCheckpointInfo(a.best, "policy").epoch, best);
  EXPECT_EQ(readCheckpointInfo(dir + "/pol/checkpoints/last.pt", "policy").epoch, want);
  // Resumed after converging, it trains nothing more.
  if (a.converged) {
    f.resume = true;
    PolicyTrainResult b = trainPolicy(c, f);
    EXPECT_EQ(b.epochs_run, 0);
    EXPECT_TRUE(b.converged);
    EXPECT_EQ(b.best_epoch, best);
    EXPECT_EQ(readCheckpointInfo(b.checkpoint, "policy").epoch, want);
  }
}

TEST(Policy, DataParallelPpoSplitsEpisodesAndIsDeterministic) {
  // Two local ranks, each collecting 2 of the 4 episodes (pool-normalised advantages, so
  // the mean and std are reduced across ranks too): the job completes, rank 0 writes one
  // log row per epoch, and the same seed and rank count give the same weights.
  const std::string dir = test::scratchDir("rl_dp");
  for (const char* run : {"a", "b"}) {
    std::ofstream(dir + "/" + run + ".yaml")
        << test::tinyModelsYaml()
        << "env: {episodes: 4, clones: 4, max_depth: 4}\n"
           "model: {h_dim: 32, n_blocks: 1}\n"
           "ppo: {num_epochs: 2, save_every: 1, minibatch: 8, advantage_norm: pool}\n"
           "output_dir: "
        << run << "\n";
    std::string out;
    ASSERT_EQ(test::runCommand("OPENBLAS_NUM_THREADS=1 " + std::string(GAMMA_CLI_PATH) +
                                   " train policy --quiet --nproc 2 --config " + dir + "/" + run +
                                   ".yaml",
                               &out),
              0)
        << out;
    EXPECT_NE(out.find("data parallel: 2 ranks"), std::string::npos) << out;
  }
  std::ifstream in(dir + "/a/log.csv");
  int lines = 0;
  for (std::string l; std::getline(in, l);) ++lines;
  EXPECT_EQ(lines, 3);
  InferenceModels models = test::loadTiny();
  GammaPolicy a =
      loadGammaPolicy(dir + "/a/checkpoints/last.pt", models.numMarkers(), models.zDim());
  GammaPolicy b =
      loadGammaPolicy(dir + "/b/checkpoints/last.pt", models.numMarkers(), models.zDim());
  auto pa = a->parameters(), pb = b->parameters();
  ASSERT_EQ(pa.size(), pb.size());
  for (size_t i = 0; i < pa.size(); ++i) EXPECT_TRUE(at::equal(pa[i], pb[i])) << i;
}

TEST(Policy, DataParallelEvaluationAndGenerationEqualOneProcess) {
  // evaluate control and generate on two local ranks: each rank takes every other batch
  // (the same pairs, bodies and latents one process uses), rank 0 writes the results, and
  // they are those of one process.
  const std::string dir = test::scratchDir("rl_dp_infer");
  const std::string cli = "OPENBLAS_NUM_THREADS=1 " + std::string(GAMMA_CLI_PATH);
  for (const char* run : {"one", "two"}) {
    std::ofstream(dir + "/c_" + run + ".yaml")
        << test::tinyModelsYaml()
        << "env: {episodes: 5, clones: 3, max_depth: 4}\n"
           "rows:\n  - {name: random, latent: gaussian}\n  - {name: top, latent: gaussian, "
           "keep: 2}\nbatch_episodes: 2\noutput_dir: c_"
        << run << "\n";
    std::ofstream(dir + "/g_" + run + ".yaml")
        << test::tinyModelsYaml()
        << "num_sequences: 5\nbatch: 2\nduration: 1\nwrite: {npz: true, details: false, "
           "glb: false}\noutput_dir: g_"
        << run << "\n";
  }
  std::string out;
  ASSERT_EQ(
      test::runCommand(cli + " evaluate control --quiet --config " + dir + "/c_one.yaml", &out), 0)
      << out;
  ASSERT_EQ(test::runCommand(
                cli + " evaluate control --quiet --nproc 2 --config " + dir + "/c_two.yaml", &out),
            0)
      << out;
  ASSERT_EQ(test::runCommand(cli + " generate --quiet --config " + dir + "/g_one.yaml", &out), 0)
      << out;
  ASSERT_EQ(
      test::runCommand(cli + " generate --quiet --nproc 2 --config " + dir + "/g_two.yaml", &out),
      0)
      << out;
  auto table = [](const std::string& f) {  // the CSV without its seconds column
    std::ifstream in(f);
    std::string all, l;
    while (std::getline(in, l)) all += l.substr(0, l.rfind(',')) + "\n";
    return all;
  };
  const std::string t1 = table(dir + "/c_one/table1.csv");
  EXPECT_EQ(std::count(t1.begin(), t1.end(), '\n'), 3) << t1;
  EXPECT_EQ(t1, table(dir + "/c_two/table1.csv"));
  auto seqs = [](const std::string& f) {
    return test::fileSection(f, "\"sequences\"", "\"stage_seconds\"");
  };
  const std::string s1 = seqs(dir + "/g_one/summary.json");
  EXPECT_NE(s1.find("seq_0004"), std::string::npos) << s1;
  EXPECT_EQ(s1, seqs(dir + "/g_two/summary.json"));
  for (int i = 0; i < 5; ++i)
    EXPECT_TRUE(std::filesystem::exists(dir + "/g_two/seq_000" + std::to_string(i) + ".npz")) << i;
}

TEST(Policy, ConfigErrorsNameTheKey) {
  const std::string dir = test::scratchDir("rl_cfg");
  // The config at `path` must fail to load with an error that names `key`.
  auto expectError = [](const std::string& path, const std::string& key) {
    try {
      loadEvaluateControlConfig(path);
      ADD_FAILURE() << path << " loaded without error";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  std::ofstream(dir + "/e.yaml") << test::tinyModelsYaml()
                                 << "rows:\n  - {name: x}\noutput_dir: o\n";
  expectError(dir + "/e.yaml", "rows[0].policy");
  std::ofstream(dir + "/f.yaml") << test::tinyModelsYaml()
                                 << "rows:\n  - {name: x, policy: p.pt, fast_policy: f.pt}\n"
                                    "output_dir: o\n";
  expectError(dir + "/f.yaml", "rows[0].fast_policy");  // keep 0: no children to share
  std::ofstream(dir + "/p.yaml") << test::tinyModelsYaml() << "ppo: {clip: 3}\noutput_dir: o\n";
  EXPECT_THROW(loadTrainPolicyConfig(dir + "/p.yaml"), ConfigError);
  // A row's synthesis keys override the top-level ones, key by key; the others inherit.
  std::ofstream(dir + "/s.yaml") << test::tinyModelsYaml()
                                 << "synthesis: {reproj_factor: 0.3, latent_std: 1.5}\n"
                                    "rows:\n  - {name: a, latent: gaussian}\n"
                                    "  - {name: b, latent: gaussian, synthesis: {floor_anchor: "
                                    "true, latent_std: 2}}\noutput_dir: o\n";
  const EvaluateControlConfig s = loadEvaluateControlConfig(dir + "/s.yaml");
  ASSERT_EQ(s.rows.size(), 2u);
  EXPECT_FALSE(s.rows[0].synthesis.floor_anchor);
  EXPECT_DOUBLE_EQ(s.rows[0].synthesis.latent_std, 1.5);
  EXPECT_TRUE(s.rows[1].synthesis.floor_anchor);
  EXPECT_DOUBLE_EQ(s.rows[1].synthesis.latent_std, 2.0);
  EXPECT_DOUBLE_EQ(s.rows[1].synthesis.reproj_factor, 0.3);
  // The resolved config keeps each row's synthesis and reads back to the same rows.
  std::ofstream(dir + "/s2.yaml") << toYaml(s);
  const EvaluateControlConfig s2 = loadEvaluateControlConfig(dir + "/s2.yaml");
  EXPECT_TRUE(s2.rows[1].synthesis.floor_anchor);
  EXPECT_FALSE(s2.rows[0].synthesis.floor_anchor);
  EXPECT_DOUBLE_EQ(s2.rows[1].synthesis.latent_std, 2.0);
  // So do a row's search keys, key by key, and the resolved config keeps them.
  std::ofstream(dir + "/q.yaml") << test::tinyModelsYaml()
                                 << "search: {weight_goal: 0.1}\n"
                                    "rows:\n  - {name: a, latent: gaussian}\n"
                                    "  - {name: b, latent: gaussian, keep: 1, search: "
                                    "{goal_near: 0.3, weight_goal_near: 5}}\noutput_dir: o\n";
  const EvaluateControlConfig q = loadEvaluateControlConfig(dir + "/q.yaml");
  EXPECT_DOUBLE_EQ(q.rows[0].search.goal_near, 0.0);
  EXPECT_DOUBLE_EQ(q.rows[0].search.weight_goal, 0.1);
  EXPECT_DOUBLE_EQ(q.rows[1].search.goal_near, 0.3);
  EXPECT_DOUBLE_EQ(q.rows[1].search.weight_goal_near, 5.0);
  EXPECT_DOUBLE_EQ(q.rows[1].search.weight_goal, 0.1);
  std::ofstream(dir + "/q2.yaml") << toYaml(q);
  const EvaluateControlConfig q2 = loadEvaluateControlConfig(dir + "/q2.yaml");
  EXPECT_DOUBLE_EQ(q2.rows[1].search.goal_near, 0.3);
  EXPECT_DOUBLE_EQ(q2.rows[0].search.goal_near, 0.0);
  std::ofstream(dir + "/q3.yaml") << test::tinyModelsYaml()
                                  << "rows:\n  - {name: a, latent: gaussian, search: "
                                     "{goal_neer: 0.3}}\noutput_dir: o\n";
  expectError(dir + "/q3.yaml", "rows[0].search.goal_neer");
  // Unknown synthesis keys in a row are errors naming the row.
  std::ofstream(dir + "/s3.yaml") << test::tinyModelsYaml()
                                  << "rows:\n  - {name: a, latent: gaussian, synthesis: "
                                     "{floor_ankor: true}}\noutput_dir: o\n";
  expectError(dir + "/s3.yaml", "rows[0].synthesis.floor_ankor");
}

}  // namespace
}  // namespace gm
