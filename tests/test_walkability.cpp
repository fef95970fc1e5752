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

// With a margin the cells near the box are blocked too: the box's face is 0.5 m right of the
// pelvis; cell column 11 is centred 0.15 m from it, column 10 0.25 m.
TEST(Walkability, MarginBlocksTheCellsNearTheBox) {
  const Room r = room();
  const WalkabilityMap plain(r.map, 16, 1.6), margin(r.map, 16, 1.6, 0.2);
  auto t = at::tensor({3.f, 2.f, 0.9f, 3.f, 2.f, 0.9f}).reshape({2, 1, 3});
  const auto m0 = plain.sample(frames(), t), m2 = margin.sample(frames(), t);
  for (int iy : {6, 8, 10}) {
    EXPECT_EQ(m0[0][iy * 16 + 11].item<float>(), 1.f) << iy;
    EXPECT_EQ(m2[0][iy * 16 + 11].item<float>(), -1.f) << iy;
    EXPECT_EQ(m2[0][iy * 16 + 10].item<float>(), 1.f) << iy;
  }
  // The margin only adds blocked cells.
  EXPECT_TRUE((m2 <= m0).all().item<bool>());
  EXPECT_GT(m2.eq(-1).sum().item<int64_t>(), m0.eq(-1).sum().item<int64_t>());
  EXPECT_THROW(WalkabilityMap(r.map, 16, 1.6, -0.1), CheckError);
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
  // Open ground (Table 1): every cell walkable.
  const OpenFloorMap open(16, 1.6), open_coarse(8, 1.6);
  PolicyLatent po(pi, 1, false, true, &open);
  po.sample(q);
  EXPECT_TRUE(at::equal(po.steps[0].states.select(1, 0).narrow(1, 402, 256), at::ones({2, 256})));
  EXPECT_THROW(PolicyLatent(pi, 1, false, false, &open_coarse), CheckError);
}

TEST(Walkability, MapOptionsTravelInTheCheckpointAndOldFilesReadAsBlind) {
  const std::string d = test::scratchDir("walk_ckpt");
  GammaPolicyOptions o;
  o.h_dim(16).z_dim(4).n_blocks(1).map_cells(16).map_extent(1.6).map_margin(0.2);
  GammaPolicy pi(o);
  saveCheckpoint(d + "/p.pt", "policy", *pi, nullptr, 0, 0, "", optionsYaml(o));
  const GammaPolicy back = loadGammaPolicy(d + "/p.pt", 67, 4);
  EXPECT_EQ(back->options.map_cells(), 16);
  EXPECT_DOUBLE_EQ(back->options.map_extent(), 1.6);
  EXPECT_DOUBLE_EQ(back->options.map_margin(), 0.2);
  // Options written before the map existed: a blind policy.
  GammaPolicyOptions b;
  b.h_dim(16).z_dim(4).n_blocks(1);
  GammaPolicy blind(b);
  std::string yaml = optionsYaml(b);
  yaml = yaml.substr(0, yaml.find("map_cells"));
  saveCheckpoint(d + "/old.pt", "policy", *blind, nullptr, 0, 0, "", yaml);
  EXPECT_EQ(loadGammaPolicy(d + "/old.pt", 67, 4)->options.map_cells(), 0);
  EXPECT_DOUBLE_EQ(loadGammaPolicy(d + "/old.pt", 67, 4)->options.map_margin(), 0);
}

}  // namespace
}  // namespace gm

#include <fstream>

#include "infer/models.h"
#include "models/gamma_policy.h"
#include "rl/rl_config.h"
#include "rl/train_policy.h"
#include "scene/evaluate_single.h"
#include "scene/room_world.h"
#include "scene/rooms.h"
#include "scene/scene_config.h"
#include "test_models.h"

namespace gm {
namespace {

std::vector<std::string> twoRooms(const std::string& dir) {
  RoomsOptions o;
  o.count = 2;
  o.side_min = 3.5;
  o.side_max = 4.5;
  o.furniture_max = 4;
  return writeRandomRooms(o, dir).objs;
}

// Episodes in rooms: starts and goals on the floor with a path; each body heads for the next
// corner of its path and moves on within waypoint_thresh; the collision term is 1 on free
// floor and below 1 with the feet over furniture.
TEST(RoomWorld, PlacesEpisodesLeadsAlongWaypointsAndPaysCollisions) {
  const std::string d = test::scratchDir("room_world");
  PolicyRoomsConfig rc;
  rc.min_path = 1.5;
  RoomWorld w(twoRooms(d), rc, 16, 1.6);
  ASSERT_EQ(w.rooms(), 2);
  ASSERT_NE(w.floor(), nullptr);
  const EpisodePlacement p = w.place(5, 0, 3, 2);
  ASSERT_EQ(p.start.size(), 6u);
  ASSERT_EQ(p.goal.size(), 9u);
  for (int e = 0; e < 3; ++e)
    EXPECT_GE(std::hypot(p.goal[3 * e] - p.start[2 * e], p.goal[3 * e + 1] - p.start[2 * e + 1]),
              1.5);
  EXPECT_EQ(w.place(5, 0, 3, 2).goal, p.goal);  // the same draw again
  // Six bodies at the starts: each heads for a corner within reach of its path.
  std::vector<float> pel;
  for (int b = 0; b < 6; ++b)
    pel.insert(pel.end(), {p.start[2 * (b / 2)], p.start[2 * (b / 2) + 1], 0.9f});
  auto h0 = w.heading(at::tensor(pel).reshape({6, 3}));
  ASSERT_EQ(h0.sizes(), (at::IntArrayRef{6, 3}));
  EXPECT_TRUE(at::equal(h0[0], h0[1]));  // clones share the path
  // Standing on the corner moves the body on (or keeps the goal when it is the last).
  auto at_corner = h0.clone();
  auto h1 = w.heading(at_corner);
  for (int b = 0; b < 6; ++b) {
    const bool is_goal = std::abs(h0[b][0].item<float>() - p.goal[3 * (b / 2)]) < 1e-5 &&
                         std::abs(h0[b][1].item<float>() - p.goal[3 * (b / 2) + 1]) < 1e-5;
    EXPECT_EQ(at::equal(h1[b], h0[b]), is_goal) << b;
  }
  // Feet on free floor at a start vs. over the first piece of furniture of the room.
  auto feet_free = at::zeros({1, 2, 2, 3});
  for (int l = 0; l < 2; ++l) {
    feet_free[0][l][0][0] = p.start[0] - 0.05f, feet_free[0][l][0][1] = p.start[1];
    feet_free[0][l][1][0] = p.start[0] + 0.05f, feet_free[0][l][1][1] = p.start[1];
  }
  EXPECT_NEAR(w.collision(feet_free)[0].item<float>(), 1.f, 1e-6);
  auto feet_in = at::full({1, 2, 2, 3}, 0.f);
  const auto box = loadSceneObj(d + "/room_00" + std::to_string(w.current()) + ".obj");
  // The room's box furniture: rooms.json lists it; take the middle of the scene's last box.
  const float* v = &box.vertices[box.vertices.size() - 24];
  const float cx = 0.5f * (v[0] + v[18]), cy = 0.5f * (v[1] + v[19]);
  for (int l = 0; l < 2; ++l) {
    feet_in[0][l][0][0] = cx - 0.15f, feet_in[0][l][0][1] = cy - 0.1f;
    feet_in[0][l][1][0] = cx + 0.15f, feet_in[0][l][1][1] = cy + 0.1f;
  }
  EXPECT_LT(w.collision(feet_in)[0].item<float>(), std::exp(-2.0f) + 1e-6f);
}

// The collision term with a margin counts the cells near furniture as blocked: feet 0.1-0.2 m
// left of the box of the hand-built room.
TEST(RoomWorld, MarginCountsFeetNearFurniture) {
  const std::string obj = test::roomObj("walk_room_world", 6, 4, {{3.5f, 1.5f, 0, 4.5f, 2.5f, 1}});
  PolicyRoomsConfig rc;
  const RoomWorld plain({obj}, rc, 16, 1.6), margin({obj}, rc, 16, 1.6, 0.2);
  auto feet = at::zeros({1, 1, 2, 3});
  feet[0][0][0][0] = 3.3f, feet[0][0][0][1] = 1.95f;
  feet[0][0][1][0] = 3.4f, feet[0][0][1][1] = 2.05f;
  EXPECT_NEAR(plain.collision(feet)[0].item<float>(), 1.f, 1e-6);
  EXPECT_LT(margin.collision(feet)[0].item<float>(), std::exp(-2.0f) + 1e-6f);
}

// A policy that sees the floor trains in rooms (a smoke run: two epochs) and keeps its map
// options in the checkpoint; without the rooms' world the config is refused.
TEST(RoomWorld, MapPolicyTrainsInRooms) {
  const std::string d = test::scratchDir("room_train");
  twoRooms(d + "/rooms");
  std::ofstream(d + "/p.yaml") << test::tinyModelsYaml()
                               << "env: {episodes: 2, clones: 2, max_depth: 3}\n"
                                  "rooms: {scenes: [rooms], min_path: 1}\n"
                                  "reward: {weight_collision: 1}\n"
                                  "model: {h_dim: 16, n_blocks: 1, map_cells: 4, map_extent: 1.6, "
                                  "map_margin: 0.2}\n"
                                  "ppo: {num_epochs: 2, save_every: 1, minibatch: 8}\n"
                                  "output_dir: pol\n";
  const TrainPolicyConfig c = loadTrainPolicyConfig(d + "/p.yaml");
  TrainFlags f;
  f.quiet = true;
  EXPECT_THROW(trainPolicy(c, f), ConfigError);
  RoomWorld w(expandScenes(c.rooms.scenes), c.rooms, c.map_cells, c.map_extent, c.map_margin);
  const PolicyTrainResult r = trainPolicy(c, f, &w);
  EXPECT_EQ(r.epochs_run, 2);
  for (const auto& l : r.log) {
    EXPECT_TRUE(std::isfinite(l.policy_loss));
    EXPECT_TRUE(std::isfinite(l.mean_reward));
  }
  const GammaPolicy back = loadGammaPolicy(r.checkpoint, 67, test::loadTiny().zDim());
  EXPECT_EQ(back->options.map_cells(), 4);
  EXPECT_DOUBLE_EQ(back->options.map_margin(), 0.2);
  // A map without rooms is a config error.
  std::ofstream(d + "/bad.yaml") << test::tinyModelsYaml()
                                 << "model: {map_cells: 4}\noutput_dir: x\n";
  EXPECT_THROW(loadTrainPolicyConfig(d + "/bad.yaml"), ConfigError);
}

}  // namespace
}  // namespace gm
