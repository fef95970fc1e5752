// The arm push (scene/arm_push.h): arms near a wall swing away from it about the
// shoulder, clear arms and the rest of the body stay, the push is bounded.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <array>
#include <cmath>

#include "body/marker_set.h"
#include "scene/arm_push.h"
#include "scene/navmesh.h"
#include "scene/scene_map.h"
#include "scene/scene_mesh.h"
#include "test_util.h"

namespace gm {
namespace {

struct ArmScene {
  SceneMesh mesh;
  NavMesh nav;
  SceneMap map;
  MarkerSet set;
  ArmScene()
      : mesh(loadSceneObj(test::roomObj("arm_push", 4, 4, {{3.0f, 0.1f, 0, 3.9f, 3.9f, 2.0f}}))),
        nav(NavMesh::bake(mesh, bakeOptions())),
        map(SceneMap::build(mesh, nav, bakeOptions(), 0.05)) {
    set.names = {"LSHO", "LELB", "LOWR", "LFIN", "RSHO", "RELB", "ROWR", "RFIN", "PELV"};
    set.vertex_ids = {0, 1, 2, 3, 4, 5, 6, 7, 8};
  }
  static NavmeshConfig bakeOptions() {
    NavmeshConfig c;
    c.cell_size = 0.05;
    c.agent_radius = 0.2;
    return c;
  }
};

// One frame: a body at x = 2.45 facing -y (its right side towards the block at x >= 3),
// the right arm hanging towards the block, the left arm away from it.
at::Tensor frame() {
  const float q[9][3] = {{2.25f, 2.0f, 1.40f}, {2.15f, 2.0f, 1.15f}, {2.10f, 2.0f, 0.95f},
                         {2.05f, 2.0f, 0.88f}, {2.65f, 2.0f, 1.40f}, {2.78f, 2.0f, 1.15f},
                         {2.86f, 2.0f, 0.95f}, {2.91f, 2.0f, 0.88f}, {2.45f, 2.0f, 1.00f}};
  return at::from_blob(const_cast<float*>(&q[0][0]), {1, 1, 9, 3}, at::kFloat).clone();
}

// The nearest obstacle distance of an arm's points: its markers and the finger tips
// 1.35 and 1.7 of the way from the wrist (the rule of the limb capsules), computed here.
float nearest(const SceneMap& map, const at::Tensor& mk, int elb, int wr, int fin) {
  auto a = mk.accessor<float, 4>();
  float d = 1e9f;
  for (int i : {elb, wr, fin}) d = std::min(d, map.obstacleDistance(a[0][0][i][0], a[0][0][i][1]));
  for (float t : {1.35f, 1.7f})
    d = std::min(d, map.obstacleDistance(a[0][0][wr][0] + t * (a[0][0][fin][0] - a[0][0][wr][0]),
                                         a[0][0][wr][1] + t * (a[0][0][fin][1] - a[0][0][wr][1])));
  return d;
}

TEST(ArmPush, AnArmNearAWallSwingsAwayAboutTheShoulderAndTheRestStays) {
  ArmScene s;
  const ArmChains arms = armChains(s.set);
  ASSERT_EQ(arms.arms.size(), 2u);
  auto mk = frame();
  const auto before = mk.clone();
  // The right hand's tip is about 0.055 m from the block before.
  EXPECT_LT(nearest(s.map, mk, 5, 6, 7), 0.07f);
  ArmPushOptions o;
  o.clearance = 0.12f;
  EXPECT_EQ(pushArms(s.map, arms, o, mk), 1);  // only the right arm moves
  EXPECT_GE(nearest(s.map, mk, 5, 6, 7), o.clearance - 0.01f);
  auto d = (mk - before).squeeze();  // [9,3]
  for (int i : {0, 1, 2, 3, 4, 8}) EXPECT_LT(d[i].abs().max().item<float>(), 1e-6) << i;
  // Away from the block (-x), heights kept, the elbow less than the wrist and finger.
  EXPECT_LT(d[7][0].item<float>(), -0.05f);
  EXPECT_LT(d[5][0].item<float>(), 0.f);
  EXPECT_LT(-d[5][0].item<float>(), -d[6][0].item<float>());
  EXPECT_NEAR(d.select(1, 2).abs().max().item<float>(), 0.f, 1e-6);
  // Off: nothing moves.
  auto off = frame();
  o.clearance = 0;
  EXPECT_EQ(pushArms(s.map, arms, o, off), 0);
  EXPECT_TRUE(off.equal(frame()));
}

TEST(ArmPush, ThePushIsBoundedPerArmAndFrame) {
  ArmScene s;
  const ArmChains arms = armChains(s.set);
  auto mk = frame();
  const auto before = mk.clone();
  ArmPushOptions o;
  o.clearance = 0.6f;  // more than the arm can give
  o.max_push = 0.1f;
  pushArms(s.map, arms, o, mk);
  auto d = (mk - before).squeeze();
  for (int i = 0; i < 9; ++i)
    EXPECT_LE(std::hypot(d[i][0].item<float>(), d[i][1].item<float>()), 0.1f + 1e-5f) << i;
  EXPECT_NEAR(d[7][0].item<float>(), -0.1f, 0.02f);
}

}  // namespace
}  // namespace gm
