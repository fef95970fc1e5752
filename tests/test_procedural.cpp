#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include "body/marker_set.h"
#include "data/procedural.h"
#include "test_util.h"

namespace gm {
namespace {

Locomotion make(uint64_t seed, Gender g, double seconds, double fps = 120) {
  BodyModel m = BodyModel::load(test::smallBodyDir() + "/" + bodyModelFileName(g));
  std::mt19937_64 rng(seed);
  LocomotionOptions o;
  o.duration = seconds;
  o.fps = fps;
  std::vector<float> betas(10, 0.f);
  betas[0] = -0.7f;
  betas[2] = 1.0f;
  return synthesizeLocomotion(m, g, betas, o, rng);
}

TEST(Procedural, FootContactStatisticsWithinBounds) {
  auto ms = loadMarkerSet(test::smallBodyDir() + "/markers_ssm2_67.json");
  std::vector<GaitStats> parts;
  for (uint64_t seed : {1, 2, 3}) {
    Gender g = seed % 2 ? Gender::Male : Gender::Female;
    Locomotion l = make(seed, g, 15.0);
    BodyModel m = BodyModel::load(test::smallBodyDir() + "/" + bodyModelFileName(g));
    parts.push_back(measureGait(m, l, ms));
  }
  GaitStats g = mergeGait(parts);
  EXPECT_GT(g.stance_samples, 10000);
  // Stance feet stay planted: marker speed below 1 cm/s (the IK is exact up to float).
  EXPECT_LT(g.stance_speed_p95, 0.01);
  EXPECT_LT(g.stance_speed_max, 0.05);
  // The lowest foot marker is always at the floor (within 2 cm; markers sit on the skin).
  EXPECT_GT(g.lowest_min, -0.005);
  EXPECT_LT(g.lowest_max, 0.02);
  // The legs reach their feet without over-stretching; the pelvis stays up.
  EXPECT_LE(g.max_leg_extension, 0.9951);
  EXPECT_GT(g.pelvis_min, 0.6);
  EXPECT_LT(g.pelvis_max, 1.1);
}

TEST(Procedural, MovesAtWalkingSpeedsAndVariesTheGait) {
  Locomotion l = make(7, Gender::Male, 30.0, 40);
  const auto& s = l.seq;
  double path = 0, max_speed = 0;
  for (int64_t t = 1; t < s.frames; ++t) {
    double dx = s.transl[t * 3] - s.transl[(t - 1) * 3];
    double dy = s.transl[t * 3 + 1] - s.transl[(t - 1) * 3 + 1];
    path += std::hypot(dx, dy);
  }
  // Speed over 0.5 s windows.
  for (int64_t t = 20; t < s.frames; t += 20) {
    double dx = s.transl[t * 3] - s.transl[(t - 20) * 3];
    double dy = s.transl[t * 3 + 1] - s.transl[(t - 20) * 3 + 1];
    max_speed = std::max(max_speed, std::hypot(dx, dy) / 0.5);
  }
  EXPECT_GT(path, 8.0);       // it goes somewhere in 30 s
  EXPECT_LT(max_speed, 2.2);  // but walks, never runs
  bool has_walk = false, has_other = false;
  for (const auto& seg : l.segments) {
    has_walk |= seg.rfind("walk", 0) == 0;
    has_other |= seg.rfind("walk", 0) != 0;
  }
  EXPECT_TRUE(has_walk);
  EXPECT_TRUE(has_other);
  // Both feet take turns: each foot is off the floor somewhere, never both at once.
  int64_t left_air = 0, right_air = 0, both = 0;
  for (int64_t t = 0; t < s.frames; ++t) {
    left_air += !l.stance_left[t];
    right_air += !l.stance_right[t];
    both += !l.stance_left[t] && !l.stance_right[t];
  }
  EXPECT_GT(left_air, 40);
  EXPECT_GT(right_air, 40);
  EXPECT_EQ(both, 0);
}

TEST(Procedural, SameSeedSameMotion) {
  auto a = make(11, Gender::Female, 5.0), b = make(11, Gender::Female, 5.0),
       c = make(12, Gender::Female, 5.0);
  EXPECT_EQ(a.seq.pose_body, b.seq.pose_body);
  EXPECT_EQ(a.seq.transl, b.seq.transl);
  EXPECT_NE(a.seq.transl, c.seq.transl);
}

TEST(Procedural, LeftFootIsTheLeftFoot) {
  // With the body facing along its yaw, the left ankle must be on the body's left.
  Locomotion l = make(5, Gender::Male, 4.0, 40);
  BodyModel m = BodyModel::load(test::smallBodyDir() + "/SMPLX_MALE.npz");
  const auto& s = l.seq;
  auto params = at::zeros({s.frames, 93});
  params.narrow(1, 0, 3).copy_(at::tensor(s.transl).reshape({-1, 3}));
  params.narrow(1, 3, 3).copy_(at::tensor(s.root_orient).reshape({-1, 3}));
  params.narrow(1, 6, 63).copy_(at::tensor(s.pose_body).reshape({-1, 63}));
  auto j =
      m.forward({at::tensor(s.betas).reshape({1, -1}), {}}, BodyPose::fromParams93(params)).joints;
  // Body-left direction from the hips; left ankle lies on that side of the right ankle.
  auto left_dir = j.select(1, 1) - j.select(1, 2);
  auto ankles = j.select(1, 7) - j.select(1, 8);
  EXPECT_GT((left_dir * ankles).sum(-1).min().item<double>(), 0.0);
  // Feet on the floor, head up.
  EXPECT_GT((j.select(1, 15).select(1, 2) - j.select(1, 7).select(1, 2)).min().item<double>(), 1.0);
}

}  // namespace
}  // namespace gm
