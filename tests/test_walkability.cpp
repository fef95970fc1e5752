// DIMOS's local walkability map for a policy that sees the floor: the map in the body's
// frame against a hand-built room, the policy's state with the map, and its checkpoint.
#include <ATen/ATen.h>
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>

#include "core/error.h"
#include "infer/latent.h"
#include "models/checkpoint.h"
#include "models/load.h"
#include "rl/policy_latent.h"
#include "scene/navmesh.h"
#include "scene/scene_map.h"
#include "scene/scene_mesh.h"
#include "scene/walkability.h"
#include "test_util.h"

namespace gm {
namespace {

// A 6 x 4 m room with a 1 x 1 m box whose left face is 0.5 m right of (3, 2).
struct Room {
  SceneMesh mesh;
  NavMesh nav;
  SceneMap map;
};
Room room() {
  NavmeshConfig c;
  c.agent_radius = 0.2;
  SceneMesh mesh = loadSceneObj(test::roomObj("walk_room", 6, 4, {{3.5f, 1.5f, 0, 4.5f, 2.5f, 1}}));
  NavMesh nav = NavMesh::bake(mesh, c);
  SceneMap map = SceneMap::build(mesh, nav, c, 0.05);
  return {std::move(mesh), std::move(nav), std::move(map)};
}

// Frames at (3, 2) facing +y (canonical x = world +x: the box on the body's right) and
// facing -y (turned half round: the box on its left).
at::Tensor frames() {
  auto R = at::zeros({2, 3, 3});
  R[0] = at::eye(3);
  R[1][0][0] = -1, R[1][1][1] = -1, R[1][2][2] = 1;
  return R;
}

TEST(Walkability, MapSeesTheBoxOnTheSideItIsOn) {
  const Room r = room();
  const WalkabilityMap wm(r.map, 16, 1.6);
  auto t = at::tensor({3.f, 2.f, 0.9f, 3.f, 2.f, 0.9f}).reshape({2, 1, 3});
  const auto m = wm.sample(frames(), t);
  ASSERT_EQ(m.sizes(), (at::IntArrayRef{2, 256}));
  auto cell = [&](int n, int iy, int ix) { return m[n][iy * 16 + ix].item<float>(); };
  // Cell (iy, ix) is centred at local (-0.75 + 0.1 ix, -0.75 + 0.1 iy); the box spans local
  // x in [0.5, 1.5] (facing +y) or [-1.5, -0.5] (facing -y) and y in [-0.5, 0.5]: rows 4-11,
  // columns 13-15 / 0-2 are in it; the rest of the map is free floor.
  for (int iy : {4, 8, 11}) {
    EXPECT_EQ(cell(0, iy, 15), -1.f) << iy;
    EXPECT_EQ(cell(0, iy, 14), -1.f) << iy;
    EXPECT_EQ(cell(0, iy, 0), 1.f) << iy;
    EXPECT_EQ(cell(0, iy, 7), 1.f) << iy;
    EXPECT_EQ(cell(1, iy, 0), -1.f) << iy;
    EXPECT_EQ(cell(1, iy, 15), 1.f) << iy;
  }
  for (int ix : {0, 8, 15}) EXPECT_EQ(cell(0, 0, ix), 1.f) << ix;  // beside the box
  EXPECT_EQ(m[0].eq(-1).sum().item<int64_t>(), m[1].eq(-1).sum().item<int64_t>());
  // Mirror images of each other.
  EXPECT_TRUE(at::equal(m[0].reshape({16, 16}).flip({0, 1}), m[1].reshape({16, 16})));
}

TEST(Walkability, PolicyWithAMapAppendsItToEveryFrameAndNeedsTheFloor) {
  const Room r = room();
  const WalkabilityMap wm(r.map, 16, 1.6);
  GammaPolicyOptions o;
  o.h_dim(16).z_dim(4).n_blocks(1).map_cells(16);
  EXPECT_EQ(o.inputDim(), 402 + 256);
  GammaPolicy pi(o);
  EXPECT_THROW(PolicyLatent(pi, 1), CheckError);  // no floor
  PolicyLatent pl(pi, 1, false, true, &wm);
  LatentRequest q;
  q.t_his = 2;
  q.seed = at::randn({2, 2, 201});
  q.goal = at::randn({2, 3});
  q.z_dim = 4;
  EXPECT_THROW(pl.sample(q), CheckError);  // no frames
  q.frame_R = frames();
  q.frame_t = at::tensor({3.f, 2.f, 0.9f, 3.f, 2.f, 0.9f}).reshape({2, 1, 3});
  const auto z = pl.sample(q);
  EXPECT_EQ(z.sizes(), (at::IntArrayRef{2, 4}));
  ASSERT_EQ(pl.steps.size(), 1u);
  const auto& s = pl.steps[0].states;
  ASSERT_EQ(s.sizes(), (at::IntArrayRef{2, 2, 658}));
  const auto m = wm.sample(q.frame_R, q.frame_t);
  EXPECT_TRUE(at::equal(s.select(1, 0).narrow(1, 402, 256), m));
  EXPECT_TRUE(at::equal(s.select(1, 1).narrow(1, 402, 256), m));
  // A map of other cells than the policy's is refused.
  const WalkabilityMap coarse(r.map, 8, 1.6);
  EXPECT_THROW(PolicyLatent(pi, 1, false, false, &coarse), CheckError);
}

TEST(Walkability, MapOptionsTravelInTheCheckpointAndOldFilesReadAsBlind) {
  const std::string d = test::scratchDir("walk_ckpt");
  GammaPolicyOptions o;
  o.h_dim(16).z_dim(4).n_blocks(1).map_cells(16).map_extent(1.6);
  GammaPolicy pi(o);
  saveCheckpoint(d + "/p.pt", "policy", *pi, nullptr, 0, 0, "", optionsYaml(o));
  const GammaPolicy back = loadGammaPolicy(d + "/p.pt", 67, 4);
  EXPECT_EQ(back->options.map_cells(), 16);
  EXPECT_DOUBLE_EQ(back->options.map_extent(), 1.6);
  // Options written before the map existed: a blind policy.
  GammaPolicyOptions b;
  b.h_dim(16).z_dim(4).n_blocks(1);
  GammaPolicy blind(b);
  std::string yaml = optionsYaml(b);
  yaml = yaml.substr(0, yaml.find("map_cells"));
  saveCheckpoint(d + "/old.pt", "policy", *blind, nullptr, 0, 0, "", yaml);
  EXPECT_EQ(loadGammaPolicy(d + "/old.pt", 67, 4)->options.map_cells(), 0);
}

}  // namespace
}  // namespace gm
