#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include "body/body_model.h"
#include "core/canonical.h"
#include "core/rotation.h"
#include "test_util.h"

namespace gm {
namespace {

TEST(Canonical, FrameAxesFollowGammaDefinition) {
  at::manual_seed(1);
  auto joints = at::randn({8, 22, 3}, at::kDouble);
  auto f = canonicalFrame(joints);
  auto I = at::matmul(f.R.transpose(1, 2), f.R);
  EXPECT_TRUE(at::allclose(I, at::eye(3, at::kDouble).expand_as(I), 1e-12, 1e-12));
  EXPECT_TRUE(at::allclose(at::det(f.R), at::ones({8}, at::kDouble), 1e-12, 1e-12));
  // z axis is world up; x axis is horizontal.
  auto z = f.R.select(2, 2);
  EXPECT_TRUE(at::allclose(z, at::tensor({0.0, 0.0, 1.0}, at::kDouble).expand_as(z)));
  EXPECT_LT(f.R.select(2, 0).select(1, 2).abs().max().item<double>(), 1e-12);
  // In the local frame: pelvis at the origin, right hip straight along +x from the left.
  auto local = f.toLocal(joints);
  EXPECT_LT(local.select(1, 0).abs().max().item<double>(), 1e-12);
  auto hips = local.select(1, 2) - local.select(1, 1);
  EXPECT_LT(hips.select(1, 1).abs().max().item<double>(), 1e-12);
  EXPECT_GT(hips.select(1, 0).min().item<double>(), 0.0);
  // Round trips.
  EXPECT_TRUE(at::allclose(f.toWorld(local), joints, 1e-12, 1e-12));
  auto g = f.compose(f.inverse());
  EXPECT_TRUE(at::allclose(g.R, at::eye(3, at::kDouble).expand_as(g.R), 1e-12, 1e-12));
  EXPECT_LT(g.t.abs().max().item<double>(), 1e-12);
}

TEST(Canonical, HandComputedFrame) {
  // Left hip at +y, right hip at -y: the body faces -x... x axis = (0,-1,0), y = z cross x.
  auto j = at::zeros({1, 3, 3}, at::kDouble);
  j[0][0] = at::tensor({1.0, 2.0, 0.9}, at::kDouble);
  j[0][1] = at::tensor({1.0, 2.1, 0.8}, at::kDouble);
  j[0][2] = at::tensor({1.0, 1.9, 0.85}, at::kDouble);
  auto f = canonicalFrame(j);
  auto expect =
      at::tensor({0.0, 1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 1.0}, at::kDouble).reshape({1, 3, 3});
  EXPECT_TRUE(at::allclose(f.R, expect, 1e-12, 1e-12)) << f.R;
}

TEST(Canonical, ReexpressedParamsGiveTheBodyInTheNewFrame) {
  BodyModelOptions o;
  o.dtype = at::kDouble;
  auto m = BodyModel::load(test::smallBodyDir() + "/SMPLX_FEMALE.npz", o);
  at::manual_seed(3);
  const int64_t B = 4;
  BodyShape s{at::randn({B, 10}, at::kDouble), {}};
  auto params = at::randn({B, 93}, at::kDouble) * 0.3;
  params.narrow(1, 0, 3).mul_(3.0);  // metres away from the origin
  auto world = m.forward(s, BodyPose::fromParams93(params));
  auto frame = canonicalFrame(world.joints);
  auto local_params = reexpressParams(params, frame, m.pelvisOffset(s));
  auto local = m.forward(s, BodyPose::fromParams93(local_params));
  EXPECT_TRUE(at::allclose(local.joints, frame.toLocal(world.joints), 1e-9, 1e-9));
  EXPECT_TRUE(at::allclose(local.vertices, frame.toLocal(world.vertices), 0, 1e-6));
  // Without the pelvis-offset correction the result is wrong (the offset matters).
  auto naive = reexpressParams(params, frame, at::zeros({B, 3}, at::kDouble));
  auto bad = m.forward(s, BodyPose::fromParams93(naive));
  EXPECT_GT((bad.joints - local.joints).abs().max().item<double>(), 1e-3);
  // Sequences [B,F,93] work the same as single frames.
  auto seq = reexpressParams(params.unsqueeze(1).repeat({1, 3, 1}), frame, m.pelvisOffset(s));
  EXPECT_TRUE(at::allclose(seq.select(1, 2), local_params, 1e-12, 1e-12));
}

}  // namespace
}  // namespace gm
