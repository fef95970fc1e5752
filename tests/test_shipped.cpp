// The shipped default models (models/default) on the default synthetic body: a
// two-body population on short paths through the demo scene reaches its goals.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/config.h"
#include "scene/populate.h"
#include "test_util.h"

namespace gm {
namespace {

TEST(Shipped, TwoBodiesReachTheirGoalsOnShortPaths) {
  const std::string src = GAMMA_SOURCE_DIR;
  const std::string d = test::scratchDir("shipped");
  std::string out;
  ASSERT_EQ(
      test::runCommand(std::string(GAMMA_CLI_PATH) + " body synth --out " + d + "/body", &out), 0)
      << out;
  const std::string m = src + "/models/default/";
  std::ofstream(d + "/p.yaml") << "body: {model_dir: " << d << "/body}\n"
                               << "models: {predictor_1f: " << m
                               << "predictor_1f.pt, predictor_2f: " << m
                               << "predictor_2f.pt, regressor_male: " << m
                               << "regressor_male.pt, regressor_female: " << m
                               << "regressor_female.pt, pose_prior: " << m << "pose_prior.pt}\n"
                               << "policy: " << m << "policy.pt\n"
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

}  // namespace
}  // namespace gm
