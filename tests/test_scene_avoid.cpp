// Scene-aware search: the scene map (solid columns, obstacle and walkable distances)
// against hand-built rooms, the candidate cost and the separation selection on
// hand-made candidates, the crowd that leads populations, and standing bodies in the
// synthesizer.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <utility>

#include "core/error.h"
#include "core/layout.h"
#include "core/npy.h"
#include "data/retarget.h"
#include "infer/infer_config.h"
#include "infer/latent.h"
#include "infer/start.h"
#include "infer/synthesizer.h"
#include "scene/crowd.h"
#include "scene/crowd_lead.h"
#include "scene/crowd_plan.h"
#include "scene/evaluate_scene.h"
#include "scene/navmesh.h"
#include "scene/path_follow.h"
#include "scene/populate.h"
#include "scene/populate_detail.h"
#include "scene/population_step.h"
#include "scene/scene_config.h"
#include "scene/scene_map.h"
#include "scene/scene_mesh.h"
#include "scene/scene_search.h"
#include "scene/scene_solids.h"
#include "test_models.h"
#include "test_util.h"

namespace gm {
namespace {

NavmeshConfig fineMapNavmesh() {
  NavmeshConfig c;
  c.cell_size = 0.05;
  c.agent_radius = 0.2;
  return c;
}

struct Baked {
  SceneMesh mesh;
  NavMesh nav;
  SceneMap map;
};

Baked bake(const std::string& obj) {
  SceneMesh mesh = loadSceneObj(obj);
  NavMesh nav = NavMesh::bake(mesh, fineMapNavmesh());
  SceneMap map = SceneMap::build(mesh, nav, fineMapNavmesh(), 0.05);
  return {std::move(mesh), std::move(nav), std::move(map)};
}

// A table: a top (slab at 0.70 - 0.75 m) over [x0, x1] x [y0, y1] on four 5 cm legs.
std::vector<std::array<float, 6>> table(float x0, float y0, float x1, float y1) {
  const float l = 0.05f;
  return {{x0, y0, 0.70f, x1, y1, 0.75f},
          {x0, y0, 0, x0 + l, y0 + l, 0.7f},
          {x1 - l, y0, 0, x1, y0 + l, 0.7f},
          {x0, y1 - l, 0, x0 + l, y1, 0.7f},
          {x1 - l, y1 - l, 0, x1, y1, 0.7f}};
}

TEST(SceneMap, DistanceTransformIsEuclidean) {
  std::vector<uint8_t> t(5 * 3, 0);
  t[1 * 5 + 0] = 1;  // (x 0, y 1)
  auto d = distanceTransform(t, 5, 3);
  EXPECT_FLOAT_EQ(d[1 * 5 + 0], 0);
  EXPECT_FLOAT_EQ(d[1 * 5 + 4], 4);
  EXPECT_NEAR(d[0 * 5 + 3], std::sqrt(10.f), 1e-5);
  EXPECT_NEAR(d[2 * 5 + 1], std::sqrt(2.f), 1e-5);
  std::vector<uint8_t> none(6, 0);
  EXPECT_GT(distanceTransform(none, 3, 2)[0], 1e6);
}

TEST(SceneMap, ObstaclesWalkableAreaAndSolidColumns) {
  // A 4 x 4 room (inner wall faces at 0.1 and 3.9), a 1 m cube at [1.5, 2.5]^2.
  Baked b = bake(test::roomObj("map_cube", 4, 4, {{1.5f, 1.5f, 0, 2.5f, 2.5f, 1.0f}}));
  const SceneMap& m = b.map;
  EXPECT_NEAR(m.obstacleDistance(2, 2), -0.5, 0.03);       // centre of the cube
  EXPECT_NEAR(m.obstacleDistance(3.0f, 2), 0.5, 0.03);     // 0.5 from the cube, 0.9 from the wall
  EXPECT_NEAR(m.obstacleDistance(0.05f, 2), -0.05, 0.03);  // inside the west wall
  EXPECT_TRUE(m.insideObstacle(2, 2, 0.5f, 0.02f));
  EXPECT_FALSE(m.insideObstacle(2, 2, 1.2f, 0.02f));  // above the cube
  EXPECT_FALSE(m.insideObstacle(3, 2, 0.5f, 0.02f));
  EXPECT_FALSE(m.insideObstacle(2.49f, 2, 0.5f, 0.02f));  // within the tolerance of its face
  // Walkable: the navmesh (0.2 m clear of the geometry) grown back by the agent radius.
  EXPECT_LT(m.walkableDistance(3.0f, 2), -0.3);
  // 5 cm from the wall face: on it or on its edge (Recast's voxels may add one cell).
  EXPECT_NEAR(m.walkableDistance(0.15f, 2), -0.025, 0.03);
  EXPECT_LT(m.walkableDistance(0.25f, 2), -0.05);
  EXPECT_GT(m.walkableDistance(2, 2), 0.4);            // on the cube
  EXPECT_GT(m.walkableDistance(-0.4f, 2), 0.4);        // outside the room
  EXPECT_NEAR(m.navmeshDistance(2, 0.2f), 0.1, 0.04);  // navmesh edge at y = 0.3
  EXPECT_NEAR(m.navmeshDistance(3.2f, 3.0f), 0.0, 1e-6);
}

TEST(SceneMap, TableTopsBlockButLeaveRoomBelow) {
  // A table top (slab at 0.70 - 0.75 m) on four legs, and a wall without thickness (one
  // vertical quad).
  const std::string obj = test::roomObj("map_table", 5, 4, table(1.5f, 1.5f, 2.5f, 2.5f));
  {
    std::ofstream os(obj, std::ios::app);
    const int base = 10 * 8;  // five room boxes and five table boxes of 8 vertices
    os << "v 3.8 0.1 0\nv 3.8 3.0 0\nv 3.8 3.0 2\nv 3.8 0.1 2\n";
    os << "f " << base + 1 << " " << base + 2 << " " << base + 3 << "\nf " << base + 1 << " "
       << base + 3 << " " << base + 4 << "\n";
  }
  Baked b = bake(obj);
  const SceneMap& m = b.map;
  EXPECT_LT(m.obstacleDistance(2, 2), -0.3);          // the table's footprint is an obstacle
  EXPECT_TRUE(m.insideObstacle(2, 2, 0.72f, 0.02f));  // in the top
  EXPECT_FALSE(m.insideObstacle(2, 2, 0.3f, 0.02f));  // under it
  // At a toe's height only what reaches that low counts: the legs, not the top.
  EXPECT_GT(m.obstacleDistance(2, 2, 0.05f), 0.3);          // under the middle of the top
  EXPECT_LT(m.obstacleDistance(1.52f, 1.52f, 0.05f), 0.f);  // in a leg
  EXPECT_LT(m.obstacleDistance(2, 2, 0.5f), -0.3);          // a knee's height: the top counts
  EXPECT_LE(m.obstacleDistance(3.8f, 1.5f, 0.05f), 0.03);   // the wall reaches the floor
  EXPECT_LE(m.obstacleDistance(3.8f, 1.5f), 0.03);          // the thin wall
  EXPECT_NEAR(m.obstacleDistance(4.2f, 1.5f), 0.4, 0.06);
  float z;
  EXPECT_FALSE(b.nav.heightAt(3.8f, 1.5f, &z));  // Recast agrees: not walkable there
}

TEST(SceneSearch, CandidateCostRejectsPenetrationAndFeetOffTheFloor) {
  Baked b = bake(test::roomObj("cost_cube", 4, 4, {{1.5f, 1.5f, 0, 2.5f, 2.5f, 1.0f}}));
  // 5 candidates, 3 frames, 2 markers (marker 1 is a foot), joints: pelvis + 2 hips.
  auto mk = at::zeros({5, 3, 2, 3});
  auto jt = at::zeros({5, 3, 3, 3});
  auto place = [&](int64_t n, float x, float y) {
    mk[n].select(-1, 0).fill_(x), mk[n].select(-1, 1).fill_(y);
    mk[n].select(-1, 2).fill_(0.5f);
    jt[n].select(-1, 0).fill_(x), jt[n].select(-1, 1).fill_(y);
  };
  for (int64_t n = 0; n < 5; ++n) place(n, 3.0f, 2.0f);
  mk[1][2][0] = at::tensor({2.f, 2.f, 0.5f});   // a marker in the cube in a new frame
  mk[2][2][1] = at::tensor({-0.5f, 2.f, 0.f});  // a foot outside the room
  place(3, 2.6f, 2.0f);                         // 0.1 m off the navmesh (its edge at 2.7)
  mk[4][0][0] = at::tensor({2.f, 2.f, 0.5f});   // penetrating only in a seed frame
  AvoidConfig c;
  c.weight_off_navmesh = 10;
  const std::vector<int64_t> feet = {1};
  auto cost = sceneCandidateCost({b.map, feet, c}, mk, jt, /*first=*/1);
  EXPECT_NEAR(cost[0].item<float>(), 0.f, 1e-6);
  EXPECT_TRUE(std::isinf(cost[1].item<float>()));
  EXPECT_TRUE(std::isinf(cost[2].item<float>()));
  // Recast's voxels put the navmesh edge 0.2 - 0.25 m from the cube (at 2.7 - 2.75).
  EXPECT_NEAR(b.map.navmeshDistance(2.6f, 2.0f), 0.125, 0.06);
  // ... plus the clearance term: markers 0.1 m from the cube, short of c.clearance.
  EXPECT_NEAR(cost[3].item<float>(),
              10 * b.map.navmeshDistance(2.6f, 2.0f) + c.weight_clearance * (c.clearance - 0.1),
              0.05);
  EXPECT_NEAR(cost[4].item<float>(), 0.f, 1e-6);
  // The feet's navmesh term: candidate 3's foot is that far off the navmesh in both new
  // frames (the mean of the frames' farthest foot); candidate 0's stands on it.
  c.weight_feet_off_navmesh = 5;
  auto with_feet = sceneCandidateCost({b.map, feet, c}, mk, jt, /*first=*/1);
  EXPECT_NEAR(with_feet[0].item<float>(), 0.f, 1e-6);
  EXPECT_NEAR(with_feet[3].item<float>() - cost[3].item<float>(),
              5 * b.map.navmeshDistance(2.6f, 2.0f), 1e-5);
  EXPECT_TRUE(std::isinf(with_feet[1].item<float>()));
  c.weight_feet_off_navmesh = 0;
  // The clearance fade: candidate 3 ends 0.1 m from its goal, so with a 0.5 m fade its
  // clearance term weighs a fifth; 1 m and more away (candidate 0 is 0.5 m off) it is whole.
  const float goal[3] = {2.6f, 2.1f, 0.f};
  c.clearance_fade = 0.5;
  auto faded = sceneCandidateCost({b.map, feet, c, nullptr, goal}, mk, jt, /*first=*/1);
  EXPECT_NEAR(
      faded[3].item<float>(),
      10 * b.map.navmeshDistance(2.6f, 2.0f) + 0.2 * c.weight_clearance * (c.clearance - 0.1),
      0.05);
  EXPECT_NEAR(cost[3].item<float>() - faded[3].item<float>(),
              0.8 * (cost[3].item<float>() - 10 * b.map.navmeshDistance(2.6f, 2.0f)), 1e-4);
  EXPECT_NEAR(faded[0].item<float>(), cost[0].item<float>(), 1e-6);
  // Without the goals the fade has nothing to read: the full term.
  EXPECT_NEAR(sceneCandidateCost({b.map, feet, c}, mk, jt, 1)[3].item<float>(),
              cost[3].item<float>(), 1e-6);
  c.clearance_fade = 0;

  // The pelvis rule (avoid.pelvis_slack): candidate 3's pelvis, 0.1 - 0.15 m off the
  // navmesh in every new frame, is rejected at a 0.05 m slack unless the body is already
  // that far off (it may stay, not go farther) or its slack is wider; without the bodies'
  // pelvis distances (no `pelvis_off`) it costs as above.
  const float off3 = b.map.navmeshDistance(2.6f, 2.0f);
  ASSERT_GT(off3, 0.06f);
  ScenePenetration now;
  now.depth.assign(5, 0.f);
  now.off_walkable.assign(5, 0.f);
  c.pelvis_slack = 0.05;
  auto no_pelvis = sceneCandidateCost({b.map, feet, c}, mk, jt, 1, &now);
  EXPECT_NEAR(no_pelvis[3].item<float>(), cost[3].item<float>(), 1e-5);
  now.pelvis_off.assign(5, 0.f);
  auto strict = sceneCandidateCost({b.map, feet, c}, mk, jt, 1, &now);
  EXPECT_TRUE(std::isinf(strict[3].item<float>()));
  EXPECT_NEAR(strict[0].item<float>(), 0.f, 1e-6);
  EXPECT_NEAR(strict[4].item<float>(), 0.f, 1e-6);
  now.pelvis_off[3] = off3 + 0.01f;  // already farther off: it may stay
  EXPECT_NEAR(sceneCandidateCost({b.map, feet, c}, mk, jt, 1, &now)[3].item<float>(),
              cost[3].item<float>(), 1e-5);
  now.pelvis_off[3] = 0;
  c.pelvis_slack = off3 + 0.01;  // a wider slack
  EXPECT_FALSE(std::isinf(sceneCandidateCost({b.map, feet, c}, mk, jt, 1, &now)[3].item<float>()));
  c.pelvis_slack = 0;  // off: a cost only
  EXPECT_FALSE(std::isinf(sceneCandidateCost({b.map, feet, c}, mk, jt, 1, &now)[3].item<float>()));
}

TEST(SceneSearch, StuckSlackLetsABodyStoodByTheSceneGoAFewMillimetresDeeper) {
  Baked b = bake(test::roomObj("stuck_cube", 4, 4, {{1.5f, 1.5f, 0, 2.5f, 2.5f, 1.0f}}));
  // One candidate of 2 frames, 1 marker (no foot), its new frame's marker ~3 cm inside the
  // cube's face at x = 1.5: rejected at the 2 cm slack.
  auto mk = at::zeros({1, 2, 1, 3});
  mk[0].select(-1, 0).fill_(1.2f), mk[0].select(-1, 1).fill_(2.f), mk[0].select(-1, 2).fill_(0.5f);
  mk[0][1][0][0] = 1.53f;
  auto jt = at::zeros({1, 2, 3, 3});
  jt.select(-1, 0).fill_(1.f), jt.select(-1, 1).fill_(2.f);
  const float depth = -b.map.obstacleDistance(1.53f, 2.f, 0.5f);
  ASSERT_GT(depth, 0.021f);
  ASSERT_LT(depth, 0.045f);
  AvoidConfig c;
  c.penetration_slack = 0.02, c.walkable_slack = 0.05;
  c.stuck_slack = 0.005, c.stuck_slack_max = 0.03;
  const std::vector<int64_t> feet;
  ScenePenetration now;
  now.depth = {0.f}, now.off_walkable = {0.f};
  growStuckSlack(now, {0}, c);  // moving: nothing grows
  EXPECT_EQ(now.depth[0], 0.f);
  EXPECT_TRUE(std::isinf(sceneCandidateCost({b.map, feet, c}, mk, jt, 1, &now)[0].item<float>()));
  growStuckSlack(now, {2}, c);  // stood twice: 1 cm more
  EXPECT_NEAR(now.depth[0], 0.03f, 1e-6);
  EXPECT_NEAR(now.off_walkable[0], 0.06f, 1e-6);
  growStuckSlack(now, {40}, c);  // long stuck: capped at 3 cm more
  EXPECT_NEAR(now.depth[0], 0.05f, 1e-6);
  EXPECT_NEAR(now.off_walkable[0], 0.08f, 1e-6);
  EXPECT_FALSE(std::isinf(sceneCandidateCost({b.map, feet, c}, mk, jt, 1, &now)[0].item<float>()));
  // Deeper already than the grown slack: kept (a body may stay as deep as it is).
  now.depth = {0.1f};
  growStuckSlack(now, {40}, c);
  EXPECT_NEAR(now.depth[0], 0.1f, 1e-6);
  c.stuck_slack = 0;  // off
  now.depth = {0.f}, now.off_walkable = {0.f};
  growStuckSlack(now, {40}, c);
  EXPECT_EQ(now.depth[0], 0.f);
}

TEST(PathFollow, ABodyThatStoodWithinItsGoalRadiusHeadsForTheGoalNotAnEscape) {
  // A 4 x 4 m room with a cabinet beside the goal; one body 0.15 m from the end of its
  // path that has just stood (every candidate rejected). Without a goal radius it takes
  // the escape step, 0.8 m away; within goal_radius 0.2 m it heads for the goal itself.
  Baked b = bake(test::roomObj("near_goal", 4, 4, {{2.6f, 1.6f, 0, 3.4f, 2.4f, 1.0f}}));
  NavPath path;
  path.status = PathStatus::Ok;
  path.points = {1.f, 2.f, 0.f, 2.3f, 2.f, 0.f};
  const std::vector<float> pelvis = {2.15f, 2.f, 0.9f};
  const float floor = 0;
  for (double radius : {0.0, 0.2}) {
    PathFollowOptions o;
    o.interact = false;
    o.goal_radius = radius;
    PathFollower f(o, b.nav, b.map, {path}, 7);
    f.stood(0, true);
    bool hold = false;
    float goal[3];
    f.level(pelvis, &floor, &hold, goal);
    const float to_goal = std::hypot(goal[0] - 2.3f, goal[1] - 2.f);
    if (radius > 0) {
      EXPECT_NEAR(to_goal, 0.f, 1e-6);
    } else {
      EXPECT_GT(to_goal, 0.3f);
      EXPECT_NEAR(std::hypot(goal[0] - pelvis[0], goal[1] - pelvis[1]), 0.8f, 1e-4);
    }
  }
}

// Joints [B*m,L,3,3] with every frame's pelvis on a line from `from` to `to`.
void line(at::Tensor& jt, int64_t n, float x0, float y0, float x1, float y1) {
  const int64_t L = jt.size(1);
  for (int64_t f = 0; f < L; ++f) {
    const float a = static_cast<float>(f) / (L - 1);
    jt[n][f][0][0] = x0 + a * (x1 - x0);
    jt[n][f][0][1] = y0 + a * (y1 - y0);
  }
}

TEST(SceneSearch, SeparationSelectKeepsBodiesApart) {
  // Body 0 at (0, 0), body 1 at (2, 0); 2 candidates each, frames 1..2 new.
  auto jt = at::zeros({4, 3, 3, 3});
  line(jt, 0, 0, 0, 1.6f, 0);  // body 0, cheapest: ends 0.4 m from body 1
  line(jt, 1, 0, 0, 0, 1);     // body 0: away, up
  line(jt, 2, 2, 0, 2, 0.5f);  // body 1, cheapest: fine
  line(jt, 3, 2, 0, 2, -0.5f);
  auto cur = at::tensor({0.f, 0.f, 2.f, 0.f}).reshape({2, 1, 2});
  auto cost = at::tensor({0.f, 1.f, 0.f, 1.f}).reshape({2, 2});
  auto none = at::zeros({2}, at::kBool);
  auto sel = separationSelect(cost, jt, cur, none, 1, 1, 0.6);
  EXPECT_EQ(sel[0].item<int64_t>(), 1);
  EXPECT_EQ(sel[1].item<int64_t>(), 2);
  // Body 1's candidates both run into body 0's chosen path: it stands (+inf).
  line(jt, 1, 0, 0, 1.2f, 0.3f);
  line(jt, 2, 2, 0, 1.7f, 0.3f);
  line(jt, 3, 2, 0, 1.6f, 0.0f);
  cost = at::tensor({5.f, 0.f, 0.f, 1.f}).reshape({2, 2});
  sel = separationSelect(cost, jt, cur, none, 1, 1, 0.6);
  EXPECT_EQ(sel[0].item<int64_t>(), 1);
  EXPECT_TRUE(std::isinf(cost[1][0].item<float>()));
  // Bodies already too close may part, but not come closer.
  cur = at::tensor({0.f, 0.f, 0.4f, 0.f}).reshape({2, 1, 2});
  line(jt, 0, 0, 0, -0.05f, 0);  // away: 0.45 m, allowed
  line(jt, 1, 0, 0, 0.1f, 0);    // closer: 0.3 m
  cost = at::tensor({1.f, 0.f, 0.f, 0.f}).reshape({2, 2});
  auto standing = at::tensor({0, 1}).to(at::kBool);  // body 1 stands where it is
  sel = separationSelect(cost, jt, cur, standing, 1, 1, 0.6);
  EXPECT_EQ(sel[0].item<int64_t>(), 0);
}

TEST(SceneSearch, SeparationSelectLetsABodyFollowOneLaterInTheOrderThatWalksOn) {
  // A queue: body 0 at (0, 0) behind body 1 at (0.8, 0), both walking +x 0.5 m; one
  // candidate each (frames 1..2 new). Judged against body 1's place now, body 0's step
  // comes to 0.3 m of it; against body 1's chosen step it stays 0.8 m behind.
  auto jt = at::zeros({2, 3, 3, 3});
  line(jt, 0, 0, 0, 0.5f, 0);
  line(jt, 1, 0.8f, 0, 1.3f, 0);
  auto cur = at::tensor({0.f, 0.f, 0.8f, 0.f}).reshape({2, 1, 2});
  auto cost = at::zeros({2, 1});
  auto none = at::zeros({2}, at::kBool);
  auto sel = separationSelect(cost, jt, cur, none, 1, 1, 0.6);
  EXPECT_EQ(sel[0].item<int64_t>(), 0);
  EXPECT_EQ(sel[1].item<int64_t>(), 1);
  EXPECT_FALSE(std::isinf(cost[0][0].item<float>()));
  // Body 1 turning back towards body 0 instead: body 0 (first) refuses its step against
  // body 1's place, body 1 then refuses its own against body 0's: both stand.
  line(jt, 1, 0.8f, 0, 0.5f, 0);
  cost = at::zeros({2, 1});
  sel = separationSelect(cost, jt, cur, none, 1, 1, 0.6);
  EXPECT_TRUE(std::isinf(cost[0][0].item<float>()));
  EXPECT_TRUE(std::isinf(cost[1][0].item<float>()));
}

TEST(SceneSearch, SeparationSelectPersonalSpaceJudgesTheEndAndLetsFramesSway) {
  // Body 0 at (0, 0) walks towards body 1, which stands at (1, 0); frames 1..2 new.
  auto jt = at::zeros({4, 3, 3, 3});
  line(jt, 0, 0, 0, 0.3f, 0);  // cheapest: ends 0.70 m from body 1
  line(jt, 1, 0, 0, 0.2f, 0);  // sways to 0.65 m in frame 1, ends 0.80 m away
  jt[1][1][0][0] = 0.35f;
  line(jt, 2, 1, 0, 1, 0);
  line(jt, 3, 1, 0, 1, 0);
  auto cur = at::tensor({0.f, 0.f, 1.f, 0.f}).reshape({2, 1, 2});
  auto standing = at::tensor({0, 1}).to(at::kBool);
  auto cost = at::tensor({0.f, 1.f, 0.f, 0.f}).reshape({2, 2});
  // Without personal space both are clear of the 0.6 m separation: the cheapest wins.
  EXPECT_EQ(separationSelect(cost, jt, cur, standing, 1, 1, 0.6)[0].item<int64_t>(), 0);
  // With 0.75 m the end inside it is refused; the sway to 0.65 m in between is not.
  cost = at::tensor({0.f, 1.f, 0.f, 0.f}).reshape({2, 2});
  EXPECT_EQ(separationSelect(cost, jt, cur, standing, 1, 1, 0.6, 0.75)[0].item<int64_t>(), 1);
  // A body already inside personal space (0.70 m) may not end nearer, but may part.
  cur = at::tensor({0.3f, 0.f, 1.f, 0.f}).reshape({2, 1, 2});
  line(jt, 0, 0.3f, 0, 0.32f, 0);  // 0.68 m: nearer, refused
  line(jt, 1, 0.3f, 0, 0.28f, 0);  // 0.72 m: still inside, but farther: allowed
  cost = at::tensor({0.f, 1.f, 0.f, 0.f}).reshape({2, 2});
  EXPECT_EQ(separationSelect(cost, jt, cur, standing, 1, 1, 0.6, 0.75)[0].item<int64_t>(), 1);
  // Both nearer: body 0 stands on its cheapest (+inf).
  line(jt, 1, 0.3f, 0, 0.31f, 0);
  cost = at::tensor({0.f, 1.f, 0.f, 0.f}).reshape({2, 2});
  separationSelect(cost, jt, cur, standing, 1, 1, 0.6, 0.75);
  EXPECT_TRUE(std::isinf(cost[0][0].item<float>()));
}

TEST(SceneSearch, TrackCostIsTheDistanceOfTheLastPelvisFromItsBodysTarget) {
  // Two bodies (ids 3 and 1 of a batch of 4), two candidates each; frames 0..2.
  auto jt = at::zeros({4, 3, 3, 3});
  line(jt, 0, 0, 0, 1, 0);                                                // body 3: ends at (1, 0)
  line(jt, 1, 0, 0, 0, 2);                                                // body 3: ends at (0, 2)
  line(jt, 2, 5, 5, 5, 6);                                                // body 1: ends at (5, 6)
  line(jt, 3, 5, 5, 2, 2);                                                // body 1: ends at (2, 2)
  const std::vector<float> track = {9, 9, 0, 5, 6, 0, 9, 9, 0, 1, 1, 7};  // body 1 (5, 6), 3 (1, 1)
  const auto c = trackCost(jt, track.data(), {3, 1}, 2.0);
  ASSERT_EQ(c.size(0), 4);
  EXPECT_NEAR(c[0].item<float>(), 2.0f * 1.0f, 1e-5);                    // (1,0)-(1,1)
  EXPECT_NEAR(c[1].item<float>(), 2.0f * std::sqrt(2.0f), 1e-5);         // (0,2)-(1,1)
  EXPECT_NEAR(c[2].item<float>(), 0.0f, 1e-5);                           // on target
  EXPECT_NEAR(c[3].item<float>(), 2.0f * std::hypot(3.0f, 4.0f), 1e-4);  // (2,2)-(5,6)
  EXPECT_THROW(trackCost(jt, track.data(), {3, 1, 0}, 1.0), std::exception);
}

TEST(MissedCause, NamesWhereABodySpentItsPrimitives) {
  PopulatedBody b;
  b.path_status = "ok";
  b.final_dist = 3.0;
  auto cause = [&](int64_t stood, int64_t scene, int64_t waited) {
    b.stood = stood, b.stood_scene = scene, b.waited = waited;
    return missedCause(b, 200, 1.0);
  };
  // A quarter of its 200 primitives or more: the largest of the three.
  EXPECT_EQ(cause(60, 50, 10), "scene");
  EXPECT_EQ(cause(70, 10, 20), "bodies");  // 60 stood by the other bodies
  EXPECT_EQ(cause(10, 0, 50), "waited");   // exactly a quarter counts
  EXPECT_EQ(cause(60, 20, 55), "waited");  // 55 waited against 40 and 20
  // Less than a quarter each: where it ended.
  EXPECT_EQ(cause(49, 0, 49), "far");
  b.final_dist = 0.8;
  EXPECT_EQ(cause(10, 5, 10), "near");
  b.final_dist = 1.0;
  EXPECT_EQ(cause(0, 0, 0), "near");
  b.reached = true;
  EXPECT_EQ(cause(60, 50, 10), "");
  b.reached = false;
  b.path_status = "partial";
  EXPECT_EQ(cause(60, 50, 10), "no path");
}

TEST(SceneRows, CountTheMissedBodiesByCause) {
  PopulateResult r;
  for (const char* m : {"", "scene", "far", "far", "bodies", "near", "waited", "", "no path"}) {
    PopulatedBody b;
    b.seconds = 10;
    b.reached = std::string(m).empty();
    b.path_status = std::string(m) == "no path" ? "partial" : "ok";
    b.missed = m;
    r.bodies.push_back(b);
  }
  r.reached = 2;
  r.unreachable = 1;
  const SceneRow row = summariseScene("v", "0", {&r});
  EXPECT_EQ(row.missed_scene, 1);
  EXPECT_EQ(row.missed_bodies, 1);
  EXPECT_EQ(row.missed_waited, 1);
  EXPECT_EQ(row.missed_near, 1);
  EXPECT_EQ(row.missed_far, 2);
  EXPECT_EQ(row.reached, 2);
  const SceneRow both = summariseScene("v", "all", {&r, &r});
  EXPECT_EQ(both.missed_far, 4);
  EXPECT_NE(
      populateSummaryText(r).find("missed their goals: 1 scene, 1 bodies, 1 waited, 1 near, 2 far"),
      std::string::npos)
      << populateSummaryText(r);
}

// The summary names the deepest vertex of all bodies: its body, part and time; a
// population with none inside says only the depth.
TEST(SceneRows, TheSummaryNamesTheDeepestVertexsBodyPartAndTime) {
  PopulateResult r;
  for (int k = 0; k < 3; ++k) {
    PopulatedBody b;
    b.index = k;
    b.seconds = 10;
    b.path_status = "ok";
    r.bodies.push_back(b);
  }
  EXPECT_NE(populateSummaryText(r).find("deepest 0.0 cm\n"), std::string::npos)
      << populateSummaryText(r);
  r.bodies[0].mesh_depth = 0.012, r.bodies[0].mesh_deepest_part = "right_foot";
  r.bodies[2].mesh_depth = 0.035, r.bodies[2].mesh_deepest_part = "left_hand";
  r.bodies[2].mesh_deepest_s = 1.25;
  EXPECT_NE(populateSummaryText(r).find("deepest 3.5 cm (body 2, left_hand, at 1.25 s)\n"),
            std::string::npos)
      << populateSummaryText(r);
  // The evaluation's row keeps the deepest body's part, over seeds too.
  PopulateResult other = r;
  other.bodies[1].mesh_depth = 0.05, other.bodies[1].mesh_deepest_part = "right_foot";
  EXPECT_EQ(summariseScene("v", "0", {&r}).mesh_deepest_part, "left_hand");
  const SceneRow both = summariseScene("v", "all", {&r, &other});
  EXPECT_NEAR(both.mesh_depth, 0.05, 1e-12);
  EXPECT_EQ(both.mesh_deepest_part, "right_foot");
}

TEST(Populate, FramesThroughAPrimitive) {
  EXPECT_EQ(framesThrough({1, 2, 2}, 0), 10);
  EXPECT_EQ(framesThrough({1, 2, 2}, 2), 26);
}

// Runs the crowd alone (no bodies: the agents move as the crowd plans) for `seconds`;
// each agent's distance to its goal at the end, and the closest two agents ever came.
struct CrowdRun {
  std::vector<float> left;
  float closest = 1e9f;
};
CrowdRun crowdAlone(const NavMesh& nav, const std::vector<std::array<float, 3>>& starts,
                    const std::vector<std::array<float, 3>>& goals, double seconds,
                    float radius = 0.32f, const CrowdConfig& c = {}) {
  Crowd crowd(nav, c, static_cast<int>(starts.size()), 0.6f);
  for (size_t k = 0; k < starts.size(); ++k)
    EXPECT_EQ(crowd.add(starts[k].data(), goals[k].data(), radius, 1.7f), static_cast<int>(k));
  std::vector<bool> done(starts.size(), false);
  CrowdRun run;
  for (double t = 0; t < seconds; t += 0.2) {
    crowd.advance(0.2);
    for (size_t k = 0; k < starts.size(); ++k) {
      const auto p = crowd.plan(static_cast<int>(k)).pos;
      for (size_t o = k + 1; o < starts.size(); ++o) {
        const auto q = crowd.plan(static_cast<int>(o)).pos;
        run.closest = std::min(run.closest, std::hypot(p[0] - q[0], p[1] - q[1]));
      }
      if (!done[k] && std::hypot(p[0] - goals[k][0], p[1] - goals[k][1]) < 0.3f) {
        done[k] = true;
        crowd.arrive(static_cast<int>(k));
      }
    }
  }
  for (size_t k = 0; k < starts.size(); ++k) {
    const auto p = crowd.plan(static_cast<int>(k)).pos;
    run.left.push_back(std::hypot(p[0] - goals[k][0], p[1] - goals[k][1]));
  }
  return run;
}

TEST(Crowd, TenAgentsSwapTheEndsOfANarrowCorridor) {
  // A 1.5 m corridor (y in [1.25, 2.75]) 6 m long between two rooms; five agents at each
  // end head for the other.
  const std::string obj =
      test::roomObj("crowd_corridor", 12, 4, {{3, 0, 0, 9, 1.25f, 2}, {3, 2.75f, 0, 9, 4, 2}});
  Baked b = bake(obj);
  std::vector<std::array<float, 3>> s, g;
  for (int i = 0; i < 5; ++i) {
    const float y = 0.8f + 0.6f * i;
    s.push_back({1.0f + 0.3f * (i % 2), y, 0});
    g.push_back({10.8f - 0.3f * (i % 2), y, 0});
    s.push_back({10.8f - 0.3f * (i % 2), y, 0});
    g.push_back({1.0f + 0.3f * (i % 2), y, 0});
  }
  const CrowdRun r = crowdAlone(b.nav, s, g, 40);
  for (float d : r.left) EXPECT_LT(d, 0.3f);
  EXPECT_GE(r.closest, 2 * 0.32f - 0.1f);
}

TEST(Crowd, TwoAgentsCrossANarrowDoorOneAfterTheOther) {
  // A 1.0 m door: after the bake's erosion one agent wide.
  const std::string obj = test::roomObj(
      "crowd_door", 8, 4, {{3.95f, 0, 0, 4.05f, 1.5f, 2}, {3.95f, 2.5f, 0, 4.05f, 4, 2}});
  Baked b = bake(obj);
  const CrowdRun r =
      crowdAlone(b.nav, {{{1.5f, 2, 0}}, {{6.5f, 2, 0}}}, {{{6.5f, 1, 0}}, {{1.5f, 3, 0}}}, 20);
  for (float d : r.left) EXPECT_LT(d, 0.3f);
  EXPECT_GE(r.closest, 2 * 0.32f - 0.1f);
}

TEST(Crowd, AnAgentStandingAtItsGoalInADoorGivesWayAndComesBack) {
  // A 1.0 m door (one agent wide after the erosion); agent 0's goal is in the door, agent
  // 1 comes through it the other way after agent 0 has arrived.
  const std::string obj = test::roomObj(
      "crowd_give_way", 8, 4, {{3.95f, 0, 0, 4.05f, 1.5f, 2}, {3.95f, 2.5f, 0, 4.05f, 4, 2}});
  Baked b = bake(obj);
  const std::vector<std::array<float, 3>> s = {{{3.0f, 2, 0}}, {{7.2f, 2, 0}}},
                                          g = {{{4.0f, 2, 0}}, {{1.0f, 2, 0}}};
  CrowdConfig off;
  off.give_way = false;
  const CrowdRun closed = crowdAlone(b.nav, s, g, 30, 0.32f, off);
  EXPECT_LT(closed.left[0], 0.3f);
  EXPECT_GT(closed.left[1], 2.0f);  // held behind the door for good
  CrowdConfig c;
  c.give_way = true;
  const CrowdRun open = crowdAlone(b.nav, s, g, 30, 0.32f, c);
  EXPECT_LT(open.left[0], 0.3f);  // back at its goal
  EXPECT_LT(open.left[1], 0.3f);  // through
  EXPECT_GE(open.closest, 2 * 0.32f - 0.1f);
}

TEST(SpaceTimePlanner, PlansKeepDiscsApartAtEveryStepAndAvoidParkedAgents) {
  Baked b = bake(
      test::roomObj("stp", 8, 4, {{3.95f, 0, 0, 4.05f, 1.5f, 2}, {3.95f, 2.5f, 0, 4.05f, 4, 2}}));
  SpaceTimePlanner::Options o;
  o.cell = 0.1;
  o.window = 10;
  SpaceTimePlanner p(b.nav, o);
  ASSERT_GT(p.walkableCells(), 1000);
  p.add(6.5f, 2.0f, 0.3f);  // through the door one way ...
  p.add(1.5f, 2.0f, 0.3f);  // ... and the other
  p.add(1.0f, 3.3f, 0.3f);  // already at its goal
  const std::vector<float> pos = {1.5f, 2.0f, 6.5f, 2.0f, 1.0f, 3.3f};
  p.plan(pos, {0, 0, 1});
  EXPECT_TRUE(p.reaches(0));
  EXPECT_TRUE(p.reaches(1));
  for (double t = 0; t <= o.window; t += p.stepSeconds()) {
    const auto a = p.at(0, t), c = p.at(1, t), s = p.at(2, t);
    EXPECT_GE(std::hypot(a[0] - c[0], a[1] - c[1]), 0.6f - 1e-3f) << "t " << t;
    EXPECT_GE(std::hypot(a[0] - s[0], a[1] - s[1]), 0.6f - 1e-3f) << "t " << t;
    EXPECT_GE(std::hypot(c[0] - s[0], c[1] - s[1]), 0.6f - 1e-3f) << "t " << t;
    EXPECT_NEAR(s[0], 1.0f, 0.06f);  // the parked one stays
  }
  // A straight step of one cell per time step: at most the planned speed (diagonals the
  // grid's sqrt(2) more).
  for (double t = 0; t + p.stepSeconds() <= o.window; t += p.stepSeconds()) {
    const auto a = p.at(0, t), n = p.at(0, t + p.stepSeconds());
    EXPECT_LE(std::hypot(n[0] - a[0], n[1] - a[1]), 1.415f * o.cell + 1e-4f);
  }
}

TEST(SpaceTimePlanner, OthersPlanRoundAStuckAgentWhereItStands) {
  // An open 8 x 4 m room: agent 0 stands at (4, 2) with its goal 1.5 m north, agent 1
  // walks from (2, 2) to (6, 2) through where agent 0 stands.
  Baked b = bake(test::roomObj("stp_stuck", 8, 4, {}));
  auto nearest = [&](const std::vector<uint8_t>& stuck, bool* reached) {
    SpaceTimePlanner::Options o;
    o.cell = 0.1;
    o.window = 8;
    SpaceTimePlanner p(b.nav, o);
    p.add(4.0f, 3.5f, 0.3f);
    p.add(6.0f, 2.0f, 0.3f);
    p.plan({4.0f, 2.0f, 2.0f, 2.0f}, {0, 0}, 0, stuck);
    reached[0] = p.reaches(0), reached[1] = p.reaches(1);
    float d = 1e9f;
    for (double t = 0; t <= o.window; t += p.stepSeconds()) {
      const auto q = p.at(1, t);
      d = std::min(d, std::hypot(q[0] - 4.0f, q[1] - 2.0f));
    }
    return d;
  };
  bool plain[2], stuck[2];
  // Planned first, agent 0's plan leaves the line before agent 1 comes: agent 1 goes
  // straight through where agent 0 is now.
  EXPECT_LT(nearest({0, 0}, plain), 0.3f);
  // Its body stands whatever its plan says: agent 1 goes round its disc, and agent 0 is
  // still planned to its goal (after agent 1). (Discs are kept apart between cell
  // centres: within a cell of the 0.6 m.)
  EXPECT_GE(nearest({1, 0}, stuck), 0.6f - 0.1f);
  EXPECT_TRUE(plain[0] && plain[1]);
  EXPECT_TRUE(stuck[0] && stuck[1]);
}

TEST(SpaceTimePlanner, AGrowingMarginLetsAgentsCloserThanTheirDiscsPart) {
  // Discs of 0.38 m (0.6 m separation + 0.08 m margin each): agent 0 stands at its goal,
  // agent 1 east of it with its goal 1.5 m north, their cells 0.5 m apart (bodies 0.6 m
  // apart can be, on the 0.1 m grid): deeper in agent 0's disc than two steps lead out.
  Baked b = bake(test::roomObj("stp_grow", 8, 4, {}));
  struct Out {
    bool reached;
    float north_2s, closest;
  };
  auto run = [&](double grow) {
    SpaceTimePlanner::Options o;
    o.cell = 0.1;
    o.window = 6;
    o.margin = 0.08;
    o.grow = grow;
    SpaceTimePlanner p(b.nav, o);
    p.add(4.0f, 2.0f, 0.38f);
    p.add(4.5f, 3.5f, 0.38f);
    p.plan({4.0f, 2.0f, 4.5f, 2.0f}, {1, 0});
    const auto a0 = p.at(0, 0), c0 = p.at(1, 0);                         // the cells' centres
    EXPECT_NEAR(std::hypot(a0[0] - c0[0], a0[1] - c0[1]), 0.5f, 1e-4f);  // two steps: <= 0.73
    Out r{p.reaches(1), p.at(1, 2.0)[1] - c0[1], 1e9f};
    for (double t = std::max(grow, p.stepSeconds()); t <= o.window; t += p.stepSeconds()) {
      const auto a = p.at(0, t), c = p.at(1, t);
      r.closest = std::min(r.closest, std::hypot(a[0] - c[0], a[1] - c[1]));
    }
    return r;
  };
  // Full discs from the first step: boxed in, the plan takes its one free step and ends
  // there.
  const Out boxed = run(0);
  EXPECT_FALSE(boxed.reached);
  EXPECT_LT(boxed.north_2s, 0.2f);
  // The margin growing over 1 s: the plan walks north out of the disc, to the goal, and
  // keeps the full discs apart from 1 s on (within a cell).
  const Out parts = run(1.0);
  EXPECT_TRUE(parts.reached);
  EXPECT_GT(parts.north_2s, 1.0f);
  EXPECT_GE(parts.closest, 0.76f - 0.1f);
}

TEST(SpaceTimePlanner, ATrailKeepsAFollowerBehindWhereItsLeaderWasAShareOfTheTimeIn) {
  // A corridor one agent wide (y in [1.5, 2.5], the navmesh's band 0.6 m): agent 0 leads
  // from x = 3 to 10, agent 1 follows 1 m behind it, both planned from where they stand.
  Baked b =
      bake(test::roomObj("stp_trail", 12, 4, {{0, 0, 0, 12, 1.5f, 2}, {0, 2.5f, 0, 12, 4, 2}}));
  struct Out {
    float follower_2s, closest_to_trail;
  };
  auto run = [&](double trail) {
    SpaceTimePlanner::Options o;
    o.cell = 0.1;
    o.window = 6;
    o.trail = trail;
    SpaceTimePlanner p(b.nav, o);
    p.add(10.0f, 2.0f, 0.38f);
    p.add(9.0f, 2.0f, 0.38f);
    p.plan({3.0f, 2.0f, 2.0f, 2.0f}, {0, 0});
    Out r{p.at(1, 2.0)[0] - p.at(1, 0)[0], 1e9f};
    for (double t = p.stepSeconds(); t <= 4.0; t += p.stepSeconds()) {
      const auto a = p.at(0, 0.5 * t), c = p.at(1, t);  // the leader half the time in
      r.closest_to_trail = std::min(r.closest_to_trail, std::hypot(a[0] - c[0], a[1] - c[1]));
    }
    return r;
  };
  // Without the trail the follower walks at full speed (2.4 m in 2 s), nearer than the
  // discs to where the leader's plan was half the time before.
  const Out plain = run(1.0);
  EXPECT_GT(plain.follower_2s, 2.2f);
  EXPECT_LT(plain.closest_to_trail, 0.76f - 0.1f);
  // With a trail of half the time, it keeps the discs behind that (within a cell): about
  // 1.4 m in 2 s.
  const Out held = run(0.5);
  EXPECT_LT(held.follower_2s, 1.6f);
  EXPECT_GT(held.follower_2s, 1.0f);
  EXPECT_GE(held.closest_to_trail, 0.76f - 0.1f);
}

TEST(SpaceTimePlanner, AnEdgeCostKeepsPlansOffTheWallsWhereTheWayIsWide) {
  // An open 8 x 4 m room (navmesh y in [0.3, 3.7] for the 0.2 m agent); start and goal
  // 0.2 m inside its south edge, 5 m apart.
  Baked b = bake(test::roomObj("stp_edge", 8, 4, {}));
  auto farthest = [&](double edge, bool* reached) {
    SpaceTimePlanner::Options o;
    o.cell = 0.1;
    o.window = 8;
    o.edge = edge;
    SpaceTimePlanner p(b.nav, o);
    p.add(6.5f, 0.5f, 0.3f);
    p.plan({1.5f, 0.5f}, {0});
    *reached = p.reaches(0);
    float y = 0;
    for (double t = 0; t <= o.window; t += p.stepSeconds()) y = std::max(y, p.at(0, t)[1]);
    return y;
  };
  bool r0 = false, r1 = false;
  const float plain = farthest(0, &r0), kept = farthest(0.4, &r1);
  EXPECT_TRUE(r0);
  EXPECT_TRUE(r1);
  EXPECT_LT(plain, 0.65f);  // the straight line along the edge
  EXPECT_GE(kept, 0.7f);    // out to where the cost ends (0.4 m from the edge: 0.7 m)
  EXPECT_LT(kept, 1.0f);
}

TEST(SceneSolids, DepthInsideBoxesAndTheFloorIsNoObstacle) {
  SceneMesh m = loadSceneObj(test::roomObj("solids", 6, 4, {{2, 1, 0, 3, 2, 0.75f}}));
  const SceneSolids s = SceneSolids::build(m, 0, 0.2);
  EXPECT_EQ(s.count(), 5);  // four walls and the table; the floor slab is floor
  const float in_table[3] = {2.1f, 1.5f, 0.5f}, above[3] = {2.5f, 1.5f, 0.8f},
              free_pt[3] = {1.5f, 1.5f, 0.5f}, floor_pt[3] = {1.5f, 1.5f, -0.05f},
              in_wall[3] = {3.0f, 0.03f, 1.0f};
  EXPECT_NEAR(s.depth(in_table), 0.1f, 1e-5);  // nearest face: x = 2
  EXPECT_EQ(s.depth(above), 0.f);
  EXPECT_EQ(s.depth(free_pt), 0.f);
  EXPECT_EQ(s.depth(floor_pt), 0.f);
  EXPECT_NEAR(s.depth(in_wall), 0.03f, 1e-5);  // the south wall is y in [0, 0.1]
  // Point-triangle distance against a dense sampling of the triangle.
  const float a[3] = {0, 0, 0}, b2[3] = {1, 0, 0}, c[3] = {0.2f, 0.8f, 0.3f};
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1, 2);
  for (int i = 0; i < 20; ++i) {
    const float p[3] = {u(rng), u(rng), u(rng)};
    float best = 1e9f;
    for (int x = 0; x <= 200; ++x)
      for (int y = 0; x + y <= 200; ++y) {
        const float s1 = x / 200.f, s2 = y / 200.f;
        const float q[3] = {a[0] + s1 * (b2[0] - a[0]) + s2 * (c[0] - a[0]),
                            a[1] + s1 * (b2[1] - a[1]) + s2 * (c[1] - a[1]),
                            a[2] + s1 * (b2[2] - a[2]) + s2 * (c[2] - a[2])};
        best = std::min(best, std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]));
      }
    EXPECT_NEAR(pointTriangleDistance(p, a, b2, c), best, 6e-3f);
    EXPECT_LE(pointTriangleDistance(p, a, b2, c), best + 1e-5f);
  }
}

TEST(Crowd, FollowsTheBodyAndPlansFromWhereItIs) {
  Baked b = bake(test::roomObj("crowd_sync", 6, 4));
  CrowdConfig c;
  Crowd crowd(b.nav, c, 2, 0.6f);
  const float s0[3] = {1, 1, 0}, g0[3] = {5, 1, 0}, s1[3] = {1, 3, 0}, g1[3] = {5, 3, 0};
  ASSERT_EQ(crowd.add(s0, g0, 0.35f, 1.7f), 0);
  ASSERT_EQ(crowd.add(s1, g1, 0.35f, 1.7f), 1);
  crowd.advance(0.2);
  const Crowd::Plan p = crowd.plan(0);
  EXPECT_GT(p.vel[0], 0.1f);  // heading for the goal (+x)
  EXPECT_GT(p.pos[0], 1.0f);
  EXPECT_LE(p.speed(), c.max_speed + 1e-4);
  // The body went elsewhere: the agent moves there, and the correction is reported.
  const float real[3] = {1.5f, 1.6f, 0}, vel[3] = {0.5f, 0, 0};
  const float e = crowd.sync(0, real, vel);
  EXPECT_NEAR(e, std::hypot(p.pos[0] - 1.5f, p.pos[1] - 1.6f), 1e-3);
  const Crowd::Plan q = crowd.plan(0);
  EXPECT_NEAR(q.pos[0], 1.5f, 1e-3);
  EXPECT_NEAR(q.pos[1], 1.6f, 1e-3);
  EXPECT_NEAR(q.vel[0], 0.5f, 1e-4);
  // The next plan starts from there.
  crowd.advance(0.2);
  EXPECT_LT(std::hypot(crowd.plan(0).pos[0] - 1.5f, crowd.plan(0).pos[1] - 1.6f), 0.3f);
  // No navmesh near: no agent.
  const float far[3] = {20, 20, 0};
  EXPECT_EQ(crowd.add(far, g0, 0.35f, 1.7f), -1);
}

// A body that stood with every candidate rejected steps out: 0.8 m from where it stands,
// away from the nearest obstacle and leaning towards its plan (+x here), whether it has
// walked (five primitives along x) or stands at its start; the first primitive needs no
// waits from before.
TEST(CrowdLead, AStoodBodyStepsOutLeaningTowardsItsPlan) {
  Baked b = bake(test::roomObj("crowd_step_out", 6, 4));
  const CrowdLeadOptions o;
  const std::vector<float> starts = {1, 2, 0}, start_pelvis = {1, 2, 0.9f};
  const std::vector<int> ids = {0};
  const bool arrived = false;
  float goal[3], track[3];
  for (int walked : {0, 5}) {
    CrowdLead lead(o, b.nav, b.map,
                   CrowdBodies{starts, start_pelvis, start_pelvis.data(), 1, {5, 2, 0}, ids});
    std::vector<uint8_t> stood = {0}, wait;
    float x = 1.0f;
    for (int i = 0; i < walked; ++i, x += 0.25f)
      lead.plan({x, 2, 0.9f}, 0.2, &arrived, stood, goal, wait, track);
    stood = {1};
    lead.plan({x, 2, 0.9f}, 0.2, &arrived, stood, goal, wait, track);
    ASSERT_EQ(wait.size(), 1u);
    EXPECT_NEAR(std::hypot(goal[0] - x, goal[1] - 2.f), 0.8f, 1e-3) << walked;
    EXPECT_GT(goal[0], x + 0.3f) << walked;  // leaning towards the plan (+x)
  }
}

TEST(Synthesizer, StandingBodiesRepeatTheirLastFrameAndRejectedOnesRedraw) {
  torch::NoGradGuard ng;
  InferenceModels m = test::loadTiny();
  StartBodies sb = makeStartBodies(m, StartConfig{}, 3, 0, 2);
  SearchConfig sc;
  sc.children = 4;
  Synthesizer s(m, SynthesisConfig{}, sc);
  s.start(sb);
  GaussianLatent z(5);
  s.step(z);
  const auto before = s.seedParams().clone();  // [2, t, 93]
  const int t = static_cast<int>(before.size(1));
  StepHooks h;
  h.hold = at::tensor({1, 0}).to(at::kBool);
  const PrimitiveLevel& lv = populationStep(s, z, {}, {}, h);
  EXPECT_TRUE(lv.held[0].item<bool>());
  EXPECT_FALSE(lv.held[1].item<bool>());
  for (int64_t f = t; f < kPrimitiveFrames; ++f)
    EXPECT_TRUE(at::allclose(lv.params[0][f], before[0][t - 1])) << "frame " << f;
  EXPECT_FALSE(at::allclose(lv.params[1][kPrimitiveFrames - 1], before[1][t - 1]));
  // Body 1's candidates are all rejected: it draws twice more, then stands.
  StepHooks r;
  r.cost = [](const at::Tensor& mk, const at::Tensor&, const std::vector<int64_t>& who) {
    auto c = at::zeros({mk.size(0)});
    const int64_t per = mk.size(0) / static_cast<int64_t>(who.size());
    for (size_t i = 0; i < who.size(); ++i)
      if (who[i] == 1) c.narrow(0, i * per, per).fill_(std::numeric_limits<float>::infinity());
    return c;
  };
  r.resample = 2;
  const auto seed1 = s.seedParams().clone();
  int64_t redraws = 0;
  const PrimitiveLevel& lv2 = populationStep(s, z, {}, {}, r, &redraws);
  EXPECT_EQ(redraws, 2);
  EXPECT_FALSE(lv2.held[0].item<bool>());
  EXPECT_TRUE(lv2.held[1].item<bool>());
  EXPECT_TRUE(at::allclose(lv2.params[1][kPrimitiveFrames - 1], seed1[1][t - 1]));
  EXPECT_EQ(lv2.cost[1].item<float>(), 0.f);
  // A body not to be drawn again (avoid.redraw_stuck off, after a stood level) stands at once.
  r.no_redraw = at::tensor({0, 1}).to(at::kBool);
  int64_t none = 0;
  const PrimitiveLevel& lv_once = populationStep(s, z, {}, {}, r, &none);
  EXPECT_EQ(none, 0);
  EXPECT_TRUE(lv_once.held[1].item<bool>());
  r.no_redraw = at::Tensor();
  // Why a body stands: body 1 by the scene (the cost hook), body 0 by the selection (it
  // refuses all of body 0's candidates, as the separation does).
  at::Tensor why;
  r.scene_rejected = &why;
  r.select = [](at::Tensor& cost, const at::Tensor&) {
    cost[0].fill_(std::numeric_limits<float>::infinity());
    const int64_t m = cost.size(1);
    return at::arange(cost.size(0), at::kLong) * m;  // keep 1: each body's first candidate
  };
  const PrimitiveLevel& lv3 = populationStep(s, z, {}, {}, r);
  EXPECT_TRUE(lv3.held[0].item<bool>());
  EXPECT_TRUE(lv3.held[1].item<bool>());
  ASSERT_TRUE(why.defined());
  EXPECT_FALSE(why[0].item<bool>());
  EXPECT_TRUE(why[1].item<bool>());
}

// z = 0 for every row, counting the rows asked for.
struct ZeroLatent : LatentSource {
  std::vector<int64_t> rows;
  at::Tensor sample(const LatentRequest& r) override {
    rows.push_back(r.seed.size(0));
    return at::zeros({r.seed.size(0), r.z_dim});
  }
};

TEST(Synthesizer, StandingBodiesDrawNothingAndTheOthersMoveAsWithoutThem) {
  torch::NoGradGuard ng;
  InferenceModels m = test::loadTiny();
  StartBodies sb = makeStartBodies(m, StartConfig{}, 3, 0, 3);
  SearchConfig sc;
  sc.children = 4;
  auto run = [&](const at::Tensor& hold, ZeroLatent& z) {
    Synthesizer s(m, SynthesisConfig{}, sc);
    s.start(sb);
    s.step(z);
    StepHooks h;
    h.hold = hold;
    h.cost = [](const at::Tensor& mk, const at::Tensor&, const std::vector<int64_t>&) {
      return at::zeros({mk.size(0)});
    };
    return populationStep(s, z, {}, {}, h).params.clone();
  };
  ZeroLatent all, two;
  const auto free = run(at::zeros({3}, at::kBool), all);
  const auto held = run(at::tensor({0, 1, 0}).to(at::kBool), two);
  EXPECT_EQ(all.rows, (std::vector<int64_t>{12, 12}));
  EXPECT_EQ(two.rows, (std::vector<int64_t>{12, 8}));  // body 1 stands: none of its 4 drawn
  for (int b : {0, 2})
    EXPECT_TRUE(at::allclose(held[b], free[b], 1e-4, 1e-4))  // batch-size rounding only
        << "body " << b << ": " << (held[b] - free[b]).abs().max().item<double>();
  EXPECT_FALSE(at::allclose(held[1], free[1], 1e-4, 1e-4));
}

// A population of the shipped models (policy, a beam of 2 x 8 children, foot cost) in `obj`.
PopulateResult populate(const std::string& name, const std::string& obj, const std::string& bodies,
                        double seconds) {
  const std::string d = test::scratchDir("avoid_" + name);
  std::ofstream(d + "/p.yaml") << test::shippedModelsYaml() << "policy: " << GAMMA_SOURCE_DIR
                               << "/models/default/policy.pt\n"
                               << "search: {children: 8, keep: 2, contact_markers: feet}\n"
                               << "scene: {mesh: " << obj << "}\n"
                               << bodies << "max_seconds: " << seconds << "\noutput_dir: out\n"
                               << (bodies.find("write:") == std::string::npos
                                       ? "write: {npz: false, details: false}\n"
                                       : "");
  return runPopulate(loadPopulateConfig(d + "/p.yaml"), true);
}

// The crowd leads (crowd.enabled) with the limb capsules and three re-draws, as the
// `crowd` variant of configs/evaluate/scene.yaml.
constexpr const char* kCrowd = "crowd: {enabled: true}\navoid: {limb_radius: 0.03, resample: 3}\n";

void expectNoPenetration(const PopulatedBody& b) {
  SCOPED_TRACE("body " + std::to_string(b.index));
  EXPECT_EQ(b.pelvis_inside, 0);
  EXPECT_LE(b.marker_inside, 0.01);
  EXPECT_LE(b.feet_off_walkable, 0.05);
}

// A barrier across a 6 x 4 m room with a 0.5 m gap on the straight line (y 1.75-2.25) and
// a 0.9 m opening at its north end: the scene's navmesh (0.2 m agent) leads through the gap;
// with plan_radius 0.35 the path goes round by the opening, while the pair and its
// reference length stay the scene navmesh's.
TEST(PopulatePlan, AWiderPlanRadiusTakesTheOpeningInsteadOfTheGap) {
  const std::string obj = test::roomObj(
      "plan_gap", 6, 4, {{2.9f, 0, 0, 3.1f, 1.75f, 2}, {2.9f, 2.25f, 0, 3.1f, 3.0f, 2}});
  const std::string d = test::scratchDir("plan_gap");
  std::ofstream(d + "/p.yaml") << test::tinyModelsYaml() << "scene: {mesh: " << obj
                               << ", bake: {cell_size: 0.05, agent_radius: 0.2}}\n"
                                  "num_bodies: 1\nstarts: [[1, 2]]\ngoals: [[5, 2]]\n"
                                  "avoid: {plan_radius: 0.35}\noutput_dir: out\n"
                                  "crowd: {enabled: false}\n";  // (the crowd plans on its own grid)
  PopulateConfig c = loadPopulateConfig(d + "/p.yaml");
  InferenceModels models = test::loadTiny();
  const SceneMesh mesh = loadSceneObj(obj);
  const NavMesh nav = NavMesh::bake(mesh, c.scene.bake);
  const SceneMap map = SceneMap::build(mesh, nav, c.scene.bake, 0.05);
  // Highest y of the path where it crosses the barrier.
  auto crossing = [](const NavPath& p) {
    float y = -1;
    for (size_t k = 0; k + 5 < p.points.size(); k += 3) {
      const float* a = &p.points[k];
      const float* b = a + 3;
      if ((a[0] - 3) * (b[0] - 3) > 0) continue;
      const float t = (3 - a[0]) / (b[0] - a[0]);
      y = std::max(y, a[1] + t * (b[1] - a[1]));
    }
    return y;
  };
  const std::unique_ptr<NavMesh> wide = populate_detail::planNavmesh(c, mesh);
  ASSERT_NE(wide, nullptr);
  const auto narrow = populate_detail::planBodies(c, models, nav, map);
  const auto widened = populate_detail::planBodies(c, models, nav, map, wide.get());
  ASSERT_EQ(narrow[0].path.status, PathStatus::Ok);
  ASSERT_EQ(widened[0].path.status, PathStatus::Ok);
  EXPECT_FALSE(narrow[0].wide);
  EXPECT_TRUE(widened[0].wide);
  EXPECT_LT(crossing(narrow[0].path), 2.25f);
  EXPECT_GT(crossing(widened[0].path), 3.0f);
  EXPECT_DOUBLE_EQ(widened[0].reference_length, narrow[0].reference_length);
  EXPECT_GT(widened[0].path.length(), narrow[0].reference_length);
  // The path starts and ends at the real start and goal.
  EXPECT_FLOAT_EQ(widened[0].path.points[0], 1.f);
  EXPECT_FLOAT_EQ(widened[0].path.points[widened[0].path.points.size() - 3], 5.f);
  // A plan radius no wider than the bake's, or the crowd leading: no second navmesh.
  c.avoid.plan_radius = 0.2;
  EXPECT_EQ(populate_detail::planNavmesh(c, mesh), nullptr);
  c.avoid.plan_radius = 0.35;
  c.crowd.enabled = true;
  EXPECT_EQ(populate_detail::planNavmesh(c, mesh), nullptr);
  // So wide an agent that no floor is left: none either (paths on the scene's navmesh).
  c.crowd.enabled = false;
  c.avoid.plan_radius = 1.9;
  EXPECT_EQ(populate_detail::planNavmesh(c, mesh), nullptr);
}

TEST(PopulateScene, GoesAroundAWallBesideTheStraightLine) {
  // A corridor 8 x 3 m; a wall from the south side to y = 1.8 at x = 4 stands across the
  // straight line from start to goal.
  const std::string obj = test::roomObj("corridor", 8, 3, {{3.9f, 0, 0, 4.1f, 1.8f, 2}});
  PopulateResult r =
      populate("corridor", obj, "num_bodies: 1\nstarts: [[1, 0.8]]\ngoals: [[7, 0.8]]\n", 25);
  ASSERT_EQ(r.bodies.size(), 1u);
  EXPECT_TRUE(r.bodies[0].reached);
  expectNoPenetration(r.bodies[0]);
  EXPECT_GT(r.bodies[0].walked, 5.6);  // the goal radius is 0.5 m
}

TEST(PopulateScene, TwoBodiesLedByTheCrowdCrossANarrowDoorWithoutOverlapping) {
  // Two rooms joined by a 1.0 m door (x = 4, y in [1.5, 2.5]); the bodies swap sides.
  const std::string obj =
      test::roomObj("door", 8, 4, {{3.95f, 0, 0, 4.05f, 1.5f, 2}, {3.95f, 2.5f, 0, 4.05f, 4, 2}});
  PopulateResult r = populate("door", obj,
                              "num_bodies: 2\nstarts: [[1.5, 2.0], [6.5, 2.0]]\n"
                              "goals: [[6.5, 1.0], [1.5, 3.0]]\n" +
                                  std::string(kCrowd),
                              30);
  ASSERT_EQ(r.bodies.size(), 2u);
  for (const auto& b : r.bodies) {
    expectNoPenetration(b);
    EXPECT_EQ(b.overlap_frames, 0) << "body " << b.index;
    EXPECT_GE(b.min_distance, 0.6 - 0.01) << "body " << b.index;
    EXPECT_TRUE(b.reached) << "body " << b.index;  // one waits while the other comes through
    // The crowd's agent follows the body: re-synced after every primitive, a few cm off.
    EXPECT_LT(b.correction_mean, 0.15) << "body " << b.index;
  }
}

TEST(PopulateScene, ABodyWhoseGoalIsTakenEndsBesideTheOneStandingThere) {
  const std::string obj = test::roomObj("taken", 7, 4);
  PopulateResult r = populate("taken", obj,
                              "num_bodies: 2\nstarts: [[1.5, 2], [1.5, 3.2]]\n"
                              "goals: [[4, 2], [4, 2]]\n" +
                                  std::string(kCrowd),
                              15);
  ASSERT_EQ(r.bodies.size(), 2u);
  const PopulatedBody& a = r.bodies[0];
  const PopulatedBody& b = r.bodies[1];
  EXPECT_TRUE(a.reached);
  EXPECT_GE(b.min_distance, 0.6 - 0.01);  // never on the other ...
  EXPECT_LT(b.final_dist, 1.0);           // ... but beside it
  EXPECT_EQ(a.overlap_frames, 0);
  expectNoPenetration(a);
  expectNoPenetration(b);
}

// The waypoint follower. Led by the crowd with its defaults (limb capsules, the arm push,
// three re-draws) this body stands for good from about 4 s on, its right toe's capsule
// against the room's south wall in the 0.9 m passage beside the table: a known failure
// (docs/inference.md, "The crowd that leads"); with one re-draw, without the arm push or
// with the waypoint follower it arrives.
TEST(PopulateScene, ReachesAGoalBehindATable) {
  const std::string obj = test::roomObj("table", 6, 4, table(2.5f, 1.0f, 3.5f, 3.0f));
  PopulateResult r =
      populate("table", obj,
               "num_bodies: 1\nstarts: [[1, 2]]\ngoals: [[4.4, 2]]\ncrowd: {enabled: false}\n", 20);
  ASSERT_EQ(r.bodies.size(), 1u);
  EXPECT_TRUE(r.bodies[0].reached);
  expectNoPenetration(r.bodies[0]);
}

TEST(PopulateScene, UnreachableGoalIsNotReachedAndSaysSo) {
  // A wall without a door splits the room: the path is partial.
  const std::string obj = test::roomObj("split", 8, 4, {{3.95f, 0, 0, 4.05f, 4, 2}});
  PopulateResult r =
      populate("split", obj, "num_bodies: 1\nstarts: [[1.5, 2]]\ngoals: [[6.5, 2]]\n", 8);
  ASSERT_EQ(r.bodies.size(), 1u);
  EXPECT_EQ(r.bodies[0].path_status, "partial");
  EXPECT_FALSE(r.bodies[0].reached);
  EXPECT_EQ(r.reached, 0);
  EXPECT_EQ(r.unreachable, 1);
  EXPECT_EQ(r.bodies[0].missed, "no path");
  const std::string text = populateSummaryText(r);
  EXPECT_NE(text.find("0 of 1 bodies reached their goals; 1 goals unreachable"), std::string::npos)
      << text;
  expectNoPenetration(r.bodies[0]);
}

TEST(PopulateScene, ABodyAtItsGoalStandsWhileOthersWalk) {
  const std::string obj = test::roomObj("stop", 7, 4);
  PopulateResult r = populate("stop", obj,
                              "num_bodies: 2\nstarts: [[1, 1], [1, 3]]\n"
                              "goals: [[2.6, 1], [6, 3]]\n",
                              15);
  ASSERT_EQ(r.bodies.size(), 2u);
  const PopulatedBody& a = r.bodies[0];
  const PopulatedBody& b = r.bodies[1];
  ASSERT_TRUE(a.reached);
  ASSERT_TRUE(b.reached);
  EXPECT_LT(a.time_to_goal + 1, b.time_to_goal);
  // The first stands at its goal until the last arrives, instead of walking on or being cut.
  EXPECT_NEAR(a.seconds, b.seconds, 1e-6);
  EXPECT_LT(a.final_dist, 0.5);
  EXPECT_EQ(a.stood, 0);  // standing at the goal is not counted as stuck
}

// A room for the start-fit tests: the shipped models with start_fit 10 and no limb
// capsules, the room's navmesh and 5 cm map, and an upright body in the zero pose at (0, 0).
struct StartFitRoom {
  PopulateConfig c;
  InferenceModels models;
  SceneMesh mesh;
  NavMesh nav;
  SceneMap map;
  populate_detail::Plan upright;
  static PopulateConfig config(const std::string& name, const std::string& obj) {
    const std::string d = test::scratchDir(name);
    std::ofstream(d + "/p.yaml") << test::shippedModelsYaml() << "scene: {mesh: " << obj
                                 << ", bake: {cell_size: 0.05, agent_radius: 0.2}}\n"
                                    "avoid: {start_fit: 10, limb_radius: 0}\noutput_dir: out\n";
    return loadPopulateConfig(d + "/p.yaml");
  }
  StartFitRoom(const std::string& name, const std::string& obj)
      : c(config(name, obj)),
        models(InferenceModels::load(c.models, c.body, c.markers, true)),
        mesh(loadSceneObj(obj)),
        nav(NavMesh::bake(mesh, c.scene.bake)),
        map(SceneMap::build(mesh, nav, c.scene.bake, 0.05)) {
    upright.betas.assign(models.body(upright.gender).options().num_betas, 0.f);
    upright.params.assign(kBodyParams, 0.f);
    upright.params[3] = static_cast<float>(M_PI / 2);  // upright, arms out
  }
};

// avoid.start_fit: a start pose with an arm in a cabinet (the T pose, 0.45 m from it, facing
// along it) is drawn again from the pose prior until it is clear; off, it stays; the same
// seed gives the same pose.
TEST(PopulateScene, AStartPoseInACabinetIsDrawnAgainFromThePrior) {
  StartFitRoom room_fit("start_fit", test::roomObj("start_fit", 6, 4, {{1, 0, 0, 3, 0.4f, 1.6f}}));
  const PopulateConfig& c = room_fit.c;
  InferenceModels& models = room_fit.models;
  const SceneMap& map = room_fit.map;
  populate_detail::Plan p = room_fit.upright;
  p.start[0] = 2;
  p.start[1] = 0.85f;
  p.facing = 0;  // along the cabinet (y < 0.4): the right hand points into it
  const populate_detail::StartPoseFit before = populate_detail::startPoseFit(c, models, map, p);
  EXPECT_GT(before.depth, 0.1);
  EXPECT_NEAR(before.clearance, -before.depth, 1e-5);  // no capsules: the deepest marker
  EXPECT_GT(before.score, 0);
  populate_detail::Plan q = p, r = p;
  const populate_detail::StartPoseFit after = populate_detail::fitStartPose(c, models, map, 5, q);
  EXPECT_LE(after.score, 0);
  EXPECT_LE(after.depth, c.avoid.penetration_slack);
  EXPECT_FLOAT_EQ(after.score, populate_detail::startPoseFit(c, models, map, q).score);
  EXPECT_NE(q.params, p.params);
  EXPECT_EQ(q.betas, p.betas);
  populate_detail::fitStartPose(c, models, map, 5, r);
  EXPECT_EQ(q.params, r.params);
  // With a start clearance every marker keeps that far from the cabinet.
  PopulateConfig room = c;
  room.avoid.start_clearance = 0.1;
  r = p;
  const populate_detail::StartPoseFit roomy =
      populate_detail::fitStartPose(room, models, map, 5, r);
  EXPECT_LE(roomy.score, 0);
  EXPECT_GE(roomy.clearance, 0.1);
  PopulateConfig off = c;
  off.avoid.start_fit = 0;
  r = p;
  EXPECT_FLOAT_EQ(populate_detail::fitStartPose(off, models, map, 5, r).depth, before.depth);
  EXPECT_EQ(r.params, p.params);
}

// Depth inside the room's cabinet box {1, 0, 0, 3, 0.4, 1.6} or its wall {0, 0, 0, 6, 0.1, 2}
// (the deepest of the two), by hand: the distance to the nearest face; 0 outside both.
static float cabinetDepth(const float* x) {
  float d = 0;
  for (const std::array<float, 6>& b :
       {std::array<float, 6>{1, 0, 0, 3, 0.4f, 1.6f}, std::array<float, 6>{0, 0, 0, 6, 0.1f, 2}}) {
    float in = 1e9f;
    for (int k = 0; k < 3; ++k) in = std::min({in, x[k] - b[k], b[k + 3] - x[k]});
    d = std::max(d, in);
  }
  return d;
}

// The full-mesh measure of the populations: every vertex of the posed body against the
// scene mesh's solids finds the deepest vertex of a T pose with its right hand in a
// cabinet, as deep as the box says by hand, where it is and which part of the body it is.
TEST(PopulateScene, TheFullMeshMeasureFindsTheDeepestVertexWhereAndWhichPart) {
  StartFitRoom room("mesh_pen", test::roomObj("mesh_pen", 6, 4, {{1, 0, 0, 3, 0.4f, 1.6f}}));
  InferenceModels& models = room.models;
  const populate_detail::Plan& p = room.upright;
  const BodyModel& bm = models.body(p.gender);
  torch::NoGradGuard ng;
  auto betas = at::tensor(p.betas).reshape({1, -1});
  SynthesizedSequence seq;
  seq.betas = betas[0];
  // Two frames: clear at y = 2 (the room's middle), then 0.85 m from the cabinet's wall.
  seq.params =
      at::cat({placeBodies(models, {p.gender}, betas, at::tensor(p.params).reshape({1, -1}),
                           at::tensor(std::vector<float>{2, 2}).reshape({1, 2}), at::zeros({1}),
                           at::zeros({1})),
               placeBodies(models, {p.gender}, betas, at::tensor(p.params).reshape({1, -1}),
                           at::tensor(std::vector<float>{2, 0.85f}).reshape({1, 2}), at::zeros({1}),
                           at::zeros({1}))});
  auto verts =
      bm.forward(BodyShape{betas, {}}, BodyPose::fromParams93(seq.params)).vertices.contiguous();
  const int64_t V = verts.size(1);
  const float* v = verts.data_ptr<float>();
  float want = 0;
  int64_t at_k = -1;
  for (int64_t k = 0; k < V; ++k) {
    EXPECT_EQ(cabinetDepth(v + 3 * k), 0.f) << "frame 0, vertex " << k;
    const float d = cabinetDepth(v + 3 * (V + k));
    if (d > want) want = d, at_k = k;
  }
  ASSERT_GT(want, 0.05f);  // the hand is well inside
  const SceneSolids solids = SceneSolids::build(room.mesh, room.nav.minHeight(), 0.2);
  PopulatedBody pb;
  populate_detail::measureMeshPenetration(bm, seq, solids, pb);
  EXPECT_NEAR(pb.mesh_depth, want, 1e-4);
  EXPECT_NEAR(pb.mesh_inside, 0.5, 1e-9);  // one frame of two
  EXPECT_NEAR(pb.mesh_deepest_s, 1.0 / Synthesizer::kFps, 1e-9);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(pb.mesh_deepest[k], v[3 * (V + at_k) + k], 1e-5);
  // The right arm's (the arm points along -y, facing +x), by its vertex's strongest joint.
  const int64_t j = bm.skinningWeights()[at_k].argmax().item<int64_t>();
  ASSERT_TRUE(j == 17 || j == 19 || j == 21 || j >= 40) << j;  // shoulder, elbow, wrist, hand
  EXPECT_EQ(pb.mesh_deepest_part, j >= 40 ? "right_hand" : smplxBodyJointNames()[j]);
  // A clear body has nothing to name.
  PopulatedBody clear;
  SynthesizedSequence first = seq;
  first.params = seq.params.narrow(0, 0, 1);
  populate_detail::measureMeshPenetration(bm, first, solids, clear);
  EXPECT_EQ(clear.mesh_depth, 0);
  EXPECT_EQ(clear.mesh_deepest_part, "");
}

// avoid.start_fit judges every vertex of the start pose, not only its markers and limb
// capsules: the T pose with only its fingertips in the cabinet (markers clear) is drawn again.
TEST(PopulateScene, AStartPoseWithOnlyItsFingersInTheCabinetIsDrawnAgain) {
  StartFitRoom room_fit("start_fingers",
                        test::roomObj("start_fingers", 6, 4, {{1, 0, 0, 3, 0.4f, 1.6f}}));
  const PopulateConfig& c = room_fit.c;
  InferenceModels& models = room_fit.models;
  populate_detail::Plan p = room_fit.upright;
  p.start[0] = 2;
  p.facing = 0;
  // How far the vertices and the markers reach towards the cabinet (-y) from the pelvis.
  p.start[1] = 2;
  const populate_detail::StartPoseFit free =
      populate_detail::startPoseFit(c, models, room_fit.map, p);
  EXPECT_EQ(free.vertex_depth, 0.f);
  const BodyModel& bm = models.body(p.gender);
  auto betas = at::tensor(p.betas).reshape({1, -1});
  auto placed = placeBodies(models, {p.gender}, betas, at::tensor(p.params).reshape({1, -1}),
                            at::tensor(std::vector<float>{2, 2}).reshape({1, 2}), at::zeros({1}),
                            at::zeros({1}));
  auto verts = bm.forward(BodyShape{betas, {}}, BodyPose::fromParams93(placed)).vertices[0];
  const float vertex_reach = 2 - verts.select(1, 1).min().item<float>();
  auto mk = verts.index_select(0, at::tensor(models.markers().vertex_ids, at::kLong));
  const float marker_reach = 2 - mk.select(1, 1).min().item<float>();
  ASSERT_GT(vertex_reach - marker_reach, 0.04f);  // fingertips beyond the hand's markers
  // The cabinet's face (y = 0.4) 3 cm short of the fingertips.
  p.start[1] = 0.4f + vertex_reach - 0.03f;
  const populate_detail::StartPoseFit before =
      populate_detail::startPoseFit(c, models, room_fit.map, p);
  EXPECT_LE(before.depth, c.avoid.penetration_slack);  // the markers see nothing
  EXPECT_NEAR(before.vertex_depth, 0.03, 0.02);        // on the 5 cm map
  EXPECT_GT(before.score, 0);
  populate_detail::Plan q = p;
  const populate_detail::StartPoseFit after =
      populate_detail::fitStartPose(c, models, room_fit.map, 5, q);
  EXPECT_LE(after.score, 0);
  EXPECT_LE(after.vertex_depth, c.avoid.penetration_slack);
  EXPECT_NE(q.params, p.params);
}

// avoid.start_fit also redraws a start pose with a foot off the walkable area: a leg raised
// forward, 0.3 m from a wall it faces, puts the foot through the wall (beyond its 0.1 m
// thickness, where no obstacle is seen); the pose drawn again stands with both feet inside.
TEST(PopulateScene, AStartPoseWithAFootThroughTheWallIsDrawnAgain) {
  StartFitRoom room("start_feet", test::roomObj("start_feet", 6, 4));
  const PopulateConfig& c = room.c;
  InferenceModels& models = room.models;
  const SceneMap& map = room.map;
  populate_detail::Plan p = room.upright;
  p.params[6] = -1.5f;  // left hip flexed: the leg forward
  p.start[0] = 5.7f;
  p.start[1] = 2;
  p.facing = 0;  // towards the wall at x = 6
  const populate_detail::StartPoseFit before = populate_detail::startPoseFit(c, models, map, p);
  EXPECT_GT(before.feet_off, 0.2);
  EXPECT_GT(before.score, 0);
  populate_detail::Plan q = p;
  const populate_detail::StartPoseFit after = populate_detail::fitStartPose(c, models, map, 5, q);
  EXPECT_LE(after.score, 0);
  EXPECT_LE(after.feet_off, c.avoid.walkable_slack);
  EXPECT_NE(q.params, p.params);
  // Standing (the prior's mean pose) the feet are on the walkable area: nothing to redraw.
  populate_detail::Plan stand = room.upright;
  std::copy(p.start, p.start + 3, stand.start);
  stand.facing = p.facing;
  const populate_detail::StartPoseFit upright =
      populate_detail::startPoseFit(c, models, map, stand);
  EXPECT_FLOAT_EQ(upright.feet_off, 0);  // on the walkable area
  EXPECT_LE(upright.score, 0);
}

// DIMOS's early stop: with stop_thresh the body that reached its goal (goal_thresh, judged
// as before: the same arrival time) walks on until it is that close, then stands.
TEST(PopulateScene, ABodyWalksOnFromItsGoalRadiusToItsStopRadius) {
  const std::string obj = test::roomObj("stop_radius", 6, 4);
  const std::string one = "num_bodies: 1\nstarts: [[1, 2]]\ngoals: [[3.5, 2]]\n";
  const PopulateResult a = populate("stop_a", obj, one, 12);
  const PopulateResult b = populate("stop_b", obj, one + "stop_thresh: 0.1\n", 12);
  ASSERT_TRUE(a.bodies[0].reached);
  ASSERT_TRUE(b.bodies[0].reached);
  EXPECT_DOUBLE_EQ(a.bodies[0].time_to_goal, b.bodies[0].time_to_goal);
  EXPECT_GT(a.bodies[0].final_dist, 0.1);  // stood as soon as within 0.5 m
  EXPECT_LT(a.bodies[0].final_dist, 0.5);
  EXPECT_LT(b.bodies[0].final_dist, 0.1);
  expectNoPenetration(b.bodies[0]);
}

// The written body's pelvis speed [m/s] over the `frames` frames before it stood still
// (its translation unchanged to the end), and that frame.
std::pair<double, int64_t> speedBeforeStanding(const std::string& npz, int64_t frames) {
  const NpzReader z(npz);
  const std::vector<double> tr = z.get("trans").toDoubles();
  const double fps = z.get("mocap_frame_rate").scalar();
  const int64_t T = static_cast<int64_t>(tr.size() / 3);
  auto at = [&](int64_t t) { return std::array<double, 2>{tr[3 * t], tr[3 * t + 1]}; };
  int64_t still = T - 1;
  while (still > 0 && at(still - 1) == at(T - 1)) --still;
  const int64_t from = std::max<int64_t>(0, still - frames);
  const double d = std::hypot(at(still)[0] - at(from)[0], at(still)[1] - at(from)[1]);
  return {still > from ? d * fps / double(still - from) : 0.0, still};
}

TEST(PopulateScene, StopSpeedLetsABodyComeToRestBeforeItStands) {
  const std::string obj = test::roomObj("stop_speed", 6, 4);
  const std::string one = "num_bodies: 1\nstarts: [[1, 2]]\ngoals: [[3.5, 2]]\n";
  const std::string npz = "write: {npz: true, details: false}\n";
  const PopulateResult a = populate("speed_a", obj, one + npz, 14);
  const PopulateResult b = populate("speed_b", obj, one + npz + "stop_speed: 0.3\n", 14);
  ASSERT_TRUE(a.bodies[0].reached);
  ASSERT_TRUE(b.bodies[0].reached);
  // Reached when first within goal_thresh either way.
  EXPECT_DOUBLE_EQ(a.bodies[0].time_to_goal, b.bodies[0].time_to_goal);
  const auto [va, sa] = speedBeforeStanding(
      (std::filesystem::path(a.summary_json).parent_path() / "body_000.npz").string(), 8);
  const auto [vb, sb] = speedBeforeStanding(
      (std::filesystem::path(b.summary_json).parent_path() / "body_000.npz").string(), 8);
  ASSERT_GT(va, 0.3) << "the body without stop_speed stood while still walking";
  EXPECT_LT(vb, 0.3);
  EXPECT_GT(sb, sa);
  EXPECT_LT(b.bodies[0].final_dist, 0.5);
}

}  // namespace
}  // namespace gm

namespace gm {
namespace {

// The keys every scene-evaluation config below needs, then `extra`.
std::string evalSceneBase(const std::string& extra) {
  return "body: {model_dir: " + test::smallBodyDir() +
         "}\nscene: {mesh: room.obj}\noutput_dir: out\n" + extra;
}

TEST(EvaluateSceneConfig, VariantsOverrideTheBaseAndBadOnesAreErrors) {
  const std::string d = test::scratchDir("evscene_cfg");
  const std::string base = evalSceneBase("avoid: {min_separation: 0.5}\nsearch: {children: 4}\n");
  std::ofstream(d + "/a.yaml") << base
                               << "variants:\n  - name: off\n    avoid: {enabled: false}\n"
                                  "    crowd: {lead: 2}\n  - name: on\n    search: {keep: 3}\n"
                                  "    stop_speed: 0.3\n"
                                  "seeds: [3, 4]\nstop_speed: 0.1\n";
  EvaluateSceneConfig c = loadEvaluateSceneConfig(d + "/a.yaml");
  ASSERT_EQ(c.variants.size(), 2u);
  EXPECT_FALSE(c.variants[0].avoid.enabled);
  EXPECT_DOUBLE_EQ(c.variants[0].avoid.min_separation, 0.5);  // from the base
  EXPECT_DOUBLE_EQ(c.variants[0].crowd.lead, 2);
  EXPECT_DOUBLE_EQ(c.variants[1].crowd.lead, 0.6);
  EXPECT_EQ(c.seeds, (std::vector<uint64_t>{3, 4}));
  EXPECT_TRUE(c.variants[1].avoid.enabled);
  EXPECT_EQ(c.variants[1].search.keep, 3);
  EXPECT_EQ(c.variants[1].search.children, 4);
  EXPECT_DOUBLE_EQ(c.variants[0].stop_speed, 0.1);  // from the base
  EXPECT_DOUBLE_EQ(c.variants[1].stop_speed, 0.3);
  EXPECT_DOUBLE_EQ(variantConfig(c.base, c.variants[1]).stop_speed, 0.3);
  const std::string y = toYaml(c);
  EXPECT_NE(y.find("variants:"), std::string::npos);
  EXPECT_NE(y.find("name: off"), std::string::npos);
  // No variants: one, the base.
  std::ofstream(d + "/b.yaml") << base;
  EXPECT_EQ(loadEvaluateSceneConfig(d + "/b.yaml").variants.at(0).name, "scene_aware");
  auto err = [&](const std::string& variants) {
    std::ofstream(d + "/c.yaml") << base << variants;
    try {
      loadEvaluateSceneConfig(d + "/c.yaml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(err("variants:\n  - name: a b\n").find("variants[0].name"), std::string::npos);
  EXPECT_NE(err("variants:\n  - name: a\n  - name: a\n").find("not used by another"),
            std::string::npos);
  EXPECT_NE(err("variants:\n  - name: a\n    avoid: {bogus: 1}\n").find("bogus"),
            std::string::npos);
  EXPECT_NE(err("variants:\n  - name: a\n    avoid: {clearance: 5}\n").find("clearance"),
            std::string::npos);
  EXPECT_NE(err("variants:\n  - name: a\n    stop_speed: -1\n").find("variants[0].stop_speed"),
            std::string::npos);
  // Bad crowd settings name their key.
  EXPECT_NE(err("crowd: {max_speed: 0}\n").find("crowd.max_speed"), std::string::npos);
  EXPECT_NE(err("crowd: {radius_margin: -0.1}\n").find("crowd.radius_margin"), std::string::npos);
  EXPECT_NE(err("crowd: {margin_grow: -1}\n").find("crowd.margin_grow"), std::string::npos);
  EXPECT_NE(err("crowd: {plan_trail: 1.5}\n").find("crowd.plan_trail"), std::string::npos);
  EXPECT_NE(err("crowd: {avoidance_quality: 4}\n").find("crowd.avoidance_quality"),
            std::string::npos);
  EXPECT_NE(err("seeds: [1, x]\n").find("seeds"), std::string::npos);
  EXPECT_NE(err("seeds: []\n").find("seeds"), std::string::npos);
  // A fast policy needs the policy it shares the children with; shares are fractions.
  EXPECT_NE(err("fast_policy: f.pt\n").find("fast_policy"), std::string::npos);
  EXPECT_NE(err("policy: p.pt\nfast_share: 1.5\n").find("fast_share"), std::string::npos);
}

// The policies reach every variant: the base's unless a variant names its own, also for
// the one default variant when none is listed.
TEST(EvaluateSceneConfig, VariantsInheritThePolicyAndTheFastPolicy) {
  const std::string d = test::scratchDir("evscene_fast");
  const std::string base = evalSceneBase("policy: p.pt\nfast_policy: f.pt\nfast_share: 0.25\n");
  std::ofstream(d + "/a.yaml") << base
                               << "variants:\n  - name: same\n  - name: none\n"
                                  "    fast_share: 0\n  - name: other\n    fast_policy: g.pt\n";
  const EvaluateSceneConfig c = loadEvaluateSceneConfig(d + "/a.yaml");
  ASSERT_EQ(c.variants.size(), 3u);
  EXPECT_EQ(c.variants[0].fast_policy, d + "/f.pt");
  EXPECT_DOUBLE_EQ(c.variants[0].fast_share, 0.25);
  EXPECT_DOUBLE_EQ(c.variants[1].fast_share, 0);
  EXPECT_EQ(c.variants[2].fast_policy, d + "/g.pt");
  EXPECT_EQ(c.variants[2].policy, d + "/p.pt");
  const PopulateConfig p = variantConfig(c.base, c.variants[2]);
  EXPECT_EQ(p.fast_policy, d + "/g.pt");
  EXPECT_DOUBLE_EQ(p.fast_share, 0.25);
  std::ofstream(d + "/b.yaml") << base;
  const EvaluateSceneConfig one = loadEvaluateSceneConfig(d + "/b.yaml");
  ASSERT_EQ(one.variants.size(), 1u);
  EXPECT_EQ(one.variants[0].policy, d + "/p.pt");
  EXPECT_EQ(one.variants[0].fast_policy, d + "/f.pt");
}

}  // namespace
}  // namespace gm
