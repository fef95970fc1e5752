// The shipped default models (models/default) on the default synthetic body: a
// two-body population on short paths through the demo scene reaches its goals, and a
// short policy training on them raises the near-goal success ratio.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <filesystem>
#include <fstream>

#include "infer/generate.h"
#include "infer/infer_config.h"
#include "infer/models.h"
#include "infer/synthesizer.h"
#include "models/load.h"
#include "rl/episodes.h"
#include "rl/policy_latent.h"
#include "rl/rl_config.h"
#include "rl/train_policy.h"
#include "scene/populate.h"
#include "scene/scene_config.h"
#include "test_util.h"

namespace gm {
namespace {

TEST(Shipped, TwoBodiesReachTheirGoalsOnShortPaths) {
  const std::string src = GAMMA_SOURCE_DIR;
  const std::string d = test::scratchDir("shipped");
  std::ofstream(d + "/p.yaml") << test::shippedModelsYaml() << "policy: " << src
                               << "/models/default/policy.pt\n"
                               << "search: {children: 16, weight_goal: 1.0, weight_facing: 0.5}\n"
                               << "scene: {mesh: " << src << "/configs/scenes/demo_rooms.obj}\n"
                               << "num_bodies: 2\nstarts: [[1.0, 7.0], [10.5, 5.0]]\n"
                                  "goals: [[2.5, 9.0], [13.0, 5.0]]\nmax_seconds: 15\n"
                                  "output_dir: out\n";
  PopulateResult r = runPopulate(loadPopulateConfig(d + "/p.yaml"), true);
  ASSERT_EQ(r.bodies.size(), 2u);
  for (const auto& b : r.bodies) {
    SCOPED_TRACE("body " + std::to_string(b.index));
    EXPECT_EQ(b.path_status, "ok");
    EXPECT_TRUE(b.reached);
    EXPECT_LE(b.final_dist, 0.9);
    EXPECT_LT(b.seconds, 15);
    EXPECT_GT(b.contact, 0.5);     // Eq. 11 median
    EXPECT_LT(b.feet_below, 0.5);  // not sunk into the floor
  }
}

// The shipped female regressor once turned every left shin half round about its axis (and
// the foot back at the ankle), which the markers hardly show and the mesh does: the knees
// and ankles of generated female bodies bend as much on the left as on the right, as in the
// data (mean angles 0.6 and 0.3 rad there).
TEST(Shipped, FemaleBodiesBendBothKneesAlike) {
  const std::string d = test::scratchDir("shipped_female");
  std::ofstream(d + "/g.yaml")
      << test::shippedModelsYaml()
      << "start: {source: pose_prior, gender: female}\n"
         "num_sequences: 4\nduration: 2\nbatch: 4\nseed: 0\n"
         "output_dir: out\nwrite: {npz: false, details: false, glb: false}\n";
  GenerateResult r = runGenerate(loadGenerateConfig(d + "/g.yaml"), true);
  ASSERT_EQ(r.run.sequences.size(), 4u);
  // Mean rotation angle of body joint j (SMPL-X body order: 3 left knee, 4 right knee,
  // 6 left ankle, 7 right ankle) over every frame of every sequence.
  auto angle = [&](int j) {
    double sum = 0;
    int64_t n = 0;
    for (const auto& q : r.run.sequences) {
      sum += q.params.narrow(1, 6 + 3 * j, 3).norm(2, 1).sum().item<double>();
      n += q.params.size(0);
    }
    return sum / n;
  };
  for (int j : {3, 4, 6, 7}) EXPECT_LT(angle(j), 1.2) << "joint " << j;
  EXPECT_NEAR(angle(3), angle(4), 0.5);
  EXPECT_NEAR(angle(6), angle(7), 0.5);
}

// Share of clones that reach the goal within the horizon (the training log's success
// ratio), sampling the policy with a fixed seed, on episodes the training never saw.
double nearGoalSuccess(InferenceModels& models, const TrainPolicyConfig& c, GammaPolicy policy) {
  PolicyEnvConfig env = c.env;
  env.clones = 8;
  const Episodes ep = makeEpisodes(models, env, /*seed=*/424242, 0, /*episodes=*/48);
  policy->eval();
  Synthesizer synth(models, c.synthesis, SearchConfig{}, false);
  synth.start(ep.bodies);
  PolicyLatent latent(policy, 7);
  const Rollout r = runEpisodes(synth, latent, ep,
                                rolloutOptions(env, RolloutOptions::Stop::CloneAtGoal, c.reward),
                                &models.posePrior());
  return (r.reached_step >= 0).to(at::kFloat).mean().item<double>();
}

// configs/policy/policy_near.yaml as shipped (near goals 1-2 m in any direction, a 3 s
// horizon, 48 episodes x 4 clones, discount 0.5, 12 epochs) on the default body. Measured,
// seed 3: real-mocap defaults untrained 0.190, trained 0.474; the earlier procedural
// models 0.026 -> 0.339 (0.281 with the earlier PPO rule). A margin of 0.10 leaves room.
TEST(Shipped, ShortPolicyTrainingRaisesNearGoalSuccess) {
  const std::string d = test::scratchDir("shipped_policy");
  TrainPolicyConfig c =
      loadTrainPolicyConfig(std::string(GAMMA_SOURCE_DIR) + "/configs/policy/policy_near.yaml");
  ASSERT_EQ(c.num_epochs, 12);
  c.body.model_dir = test::defaultBodyDir();
  c.markers = c.body.model_dir + "/markers_ssm2_67.json";  // the loader's default, for this body
  c.output_dir = d + "/pol";
  InferenceModels models = InferenceModels::load(c.models, c.body, c.markers, true);
  // The trainer's starting network: the same seed and construction.
  torch::manual_seed(c.seed);
  const double before =
      nearGoalSuccess(models, c, buildPolicy(c, models.numMarkers(), models.zDim()));
  TrainFlags f;
  f.quiet = true;
  const PolicyTrainResult res = trainPolicy(c, f);
  ASSERT_EQ(res.epochs_run, 12);
  const double after = nearGoalSuccess(
      models, c, loadGammaPolicy(res.checkpoint, models.numMarkers(), models.zDim()));
  std::printf("near-goal success ratio: untrained %.3f, after 12 epochs %.3f\n", before, after);
  EXPECT_GE(after, before + 0.1);
}

}  // namespace
}  // namespace gm
