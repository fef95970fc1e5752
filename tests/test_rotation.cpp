#include <ATen/ATen.h>
#include <gtest/gtest.h>
#include <torch/csrc/autograd/autograd.h>

#include <cmath>

#include "core/rotation.h"

namespace gm {
namespace {

at::Tensor randomAa(int64_t n, double max_angle, int seed) {
  at::manual_seed(seed);
  auto axis = at::randn({n, 3}, at::kDouble);
  axis = axis / axis.norm(2, -1, true);
  auto ang = at::rand({n, 1}, at::kDouble) * max_angle;
  return axis * ang;
}

TEST(Rotation, RodriguesMatchesHandComputedQuarterTurn) {
  auto R = rot::aaToMatrix(at::tensor({0.0, 0.0, M_PI / 2}, at::kDouble));
  auto expect =
      at::tensor({0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0}, at::kDouble).reshape({3, 3});
  EXPECT_TRUE(at::allclose(R, expect, 1e-12, 1e-12));
  // x axis maps to y.
  auto y = at::matmul(R, at::tensor({1.0, 0.0, 0.0}, at::kDouble));
  EXPECT_NEAR(y[1].item<double>(), 1.0, 1e-12);
}

TEST(Rotation, MatricesAreOrthonormal) {
  auto R = rot::aaToMatrix(randomAa(200, M_PI, 1));
  auto I = at::matmul(R, R.transpose(1, 2));
  EXPECT_TRUE(at::allclose(I, at::eye(3, at::kDouble).expand_as(I), 1e-10, 1e-10));
  EXPECT_TRUE(at::allclose(at::det(R), at::ones({200}, at::kDouble), 1e-10, 1e-10));
}

TEST(Rotation, AxisAngleRoundTrips) {
  for (double max_angle : {1e-9, 1e-4, 1.0, 3.1}) {
    auto aa = randomAa(300, max_angle, 2);
    EXPECT_TRUE(at::allclose(rot::matrixToAa(rot::aaToMatrix(aa)), aa, 1e-7, 1e-9)) << max_angle;
    EXPECT_TRUE(at::allclose(rot::quatToAa(rot::aaToQuat(aa)), aa, 1e-7, 1e-9)) << max_angle;
  }
  // Near pi (where Shepperd's method switches pivots) the rotation must survive.
  auto aa = at::tensor({0.0, 0.0, M_PI - 1e-7}, at::kDouble).reshape({1, 3});
  auto R = rot::aaToMatrix(aa);
  EXPECT_TRUE(at::allclose(rot::aaToMatrix(rot::matrixToAa(R)), R, 1e-6, 1e-6));
}

TEST(Rotation, QuaternionsAndSixDRoundTrip) {
  auto R = rot::aaToMatrix(randomAa(100, M_PI, 3));
  EXPECT_TRUE(at::allclose(rot::quatToMatrix(rot::matrixToQuat(R)), R, 1e-9, 1e-9));
  EXPECT_TRUE(at::allclose(rot::cont6dToMatrix(rot::matrixToCont6d(R)), R, 1e-9, 1e-9));
  // 6D layout: row-major 3x2 of the first two columns (GAMMA's reshape(-1,3,2)).
  auto six = rot::matrixToCont6d(R);
  EXPECT_DOUBLE_EQ(six[0][1].item<double>(), R[0][0][1].item<double>());
  EXPECT_DOUBLE_EQ(six[0][2].item<double>(), R[0][1][0].item<double>());
  // Gram-Schmidt makes any non-degenerate 6D vector a rotation.
  auto M = rot::cont6dToMatrix(at::randn({50, 6}, at::kDouble));
  EXPECT_TRUE(at::allclose(at::matmul(M, M.transpose(1, 2)),
                           at::eye(3, at::kDouble).expand({50, 3, 3}), 1e-9, 1e-9));
  // Quaternion product composes rotations like matrices do.
  auto a = randomAa(20, 2.0, 4), b = randomAa(20, 2.0, 5);
  auto qab = rot::quatMul(rot::aaToQuat(a), rot::aaToQuat(b));
  EXPECT_TRUE(at::allclose(rot::quatToMatrix(qab),
                           at::matmul(rot::aaToMatrix(a), rot::aaToMatrix(b)), 1e-9, 1e-9));
}

TEST(Rotation, SlerpEndpointsAndConstantSpeed) {
  auto q0 = rot::aaToQuat(at::tensor({0.0, 0.0, 0.0}, at::kDouble));
  auto q1 = rot::aaToQuat(at::tensor({0.0, 0.0, 2.0}, at::kDouble));
  auto t = at::tensor({0.0, 0.25, 1.0}, at::kDouble).reshape({3, 1});
  auto q = rot::slerp(q0.expand({3, 4}), q1.expand({3, 4}), t);
  auto aa = rot::quatToAa(q);
  EXPECT_NEAR(aa[0][2].item<double>(), 0.0, 1e-12);
  EXPECT_NEAR(aa[1][2].item<double>(), 0.5, 1e-12);
  EXPECT_NEAR(aa[2][2].item<double>(), 2.0, 1e-12);
  // Shorter arc: -q1 is the same rotation and must give the same path.
  auto qn = rot::slerp(q0.expand({3, 4}), (-q1).expand({3, 4}), t);
  EXPECT_TRUE(at::allclose(rot::quatToMatrix(qn), rot::quatToMatrix(q), 1e-12, 1e-12));
}

// Central finite differences vs autograd for f(x) = sum(w * g(x)).
void gradCheck(const std::function<at::Tensor(const at::Tensor&)>& g, at::Tensor x) {
  x = x.clone().set_requires_grad(true);
  auto y = g(x);
  auto w = at::randn(y.sizes(), at::kDouble);
  auto grad = torch::autograd::grad({(y * w).sum()}, {x})[0];
  auto xf = x.detach().reshape({-1});
  const double h = 1e-6;
  for (int64_t i = 0; i < xf.numel(); ++i) {
    auto xp = xf.clone(), xm = xf.clone();
    xp[i] += h;
    xm[i] -= h;
    double fp = (g(xp.reshape(x.sizes())) * w).sum().item<double>();
    double fm = (g(xm.reshape(x.sizes())) * w).sum().item<double>();
    EXPECT_NEAR(grad.reshape({-1})[i].item<double>(), (fp - fm) / (2 * h), 1e-6) << "elem " << i;
  }
}

TEST(Rotation, GradientsMatchFiniteDifferences) {
  at::manual_seed(7);
  gradCheck(rot::aaToMatrix, randomAa(4, 2.5, 8));
  gradCheck(rot::aaToMatrix, at::zeros({1, 3}, at::kDouble));  // smooth at the identity
  gradCheck([](const at::Tensor& a) { return rot::matrixToAa(rot::aaToMatrix(a)); },
            randomAa(4, 2.5, 9));
  gradCheck(rot::cont6dToMatrix, at::randn({3, 6}, at::kDouble));
}

}  // namespace
}  // namespace gm

namespace gm {
namespace {

// Half turns (w = 0) must not poison gradients through the unused small-angle branch.
TEST(Rotation, GradientsStayFiniteAtHalfTurns) {
  auto aa = at::tensor({M_PI, 0.0, 0.0, 0.0, M_PI, 0.0}, at::kDouble).reshape({2, 3});
  auto x = rot::aaToMatrix(aa).clone().set_requires_grad(true);
  auto y = rot::matrixToAa(x);
  auto g = torch::autograd::grad({y.sum()}, {x})[0];
  EXPECT_TRUE(at::isfinite(g).all().item<bool>()) << g;
}

}  // namespace
}  // namespace gm
