#include <ATen/ATen.h>
#include <gtest/gtest.h>
#include <torch/csrc/autograd/autograd.h>

#include <Eigen/Dense>
#include <random>

#include "body/body_model.h"
#include "body/marker_set.h"
#include "core/error.h"
#include "core/npy.h"
#include "core/rotation.h"
#include "test_util.h"

namespace gm {
namespace {

std::string modelPath(Gender g = Gender::Male) {
  return test::smallBodyDir() + "/" + bodyModelFileName(g);
}

// A copy of the small body with random pose correctives (the synthetic body has none),
// so that the pose-blend term is exercised.
const std::string& posedirsModelPath() {
  static const std::string p = [] {
    auto c = readNpz(modelPath());
    auto& pd = c.arrays.at("posedirs");
    std::mt19937 rng(3);
    std::normal_distribution<float> n(0.f, 0.002f);
    std::vector<float> v(pd.numel());
    for (auto& x : v) x = n(rng);
    pd = NpyArray::fromFloats(v, pd.shape);
    std::string path = test::scratchDir("posedirs_model") + "/SMPLX_MALE.npz";
    writeNpz(path, c.arrays);
    return path;
  }();
  return p;
}

BodyModelOptions doubleOpts(bool flat = false) {
  BodyModelOptions o;
  o.dtype = at::kDouble;
  o.flat_hand_mean = flat;
  return o;
}

BodyPose randomPose(int64_t n, int seed, double scale = 0.4) {
  at::manual_seed(seed);
  BodyPose p;
  p.transl = at::randn({n, 3}, at::kDouble);
  p.global_orient = at::randn({n, 3}, at::kDouble) * scale;
  p.body_pose = at::randn({n, 63}, at::kDouble) * scale;
  p.left_hand = at::randn({n, 12}, at::kDouble) * scale;
  p.right_hand = at::randn({n, 12}, at::kDouble) * scale;
  p.jaw = at::randn({n, 3}, at::kDouble) * 0.1;
  return p;
}

TEST(BodyModel, ZeroPoseIsTheTemplate) {
  auto m = BodyModel::load(modelPath(), doubleOpts(/*flat=*/true));
  BodyShape s{at::zeros({1, 10}, at::kDouble), {}};
  BodyPose p;
  p.body_pose = at::zeros({1, 63}, at::kDouble);
  auto out = m.forward(s, p);
  // 1e-6: the file stores weights in float32, whose sums are 1 only to ~1e-7.
  EXPECT_TRUE(at::allclose(out.vertices[0], m.vTemplate(), 0, 1e-6));
  EXPECT_TRUE(at::allclose(out.joints, m.restJoints(s), 1e-9, 1e-9));
}

TEST(BodyModel, RotatingAJointMovesOnlyItsSubtree) {
  auto m = BodyModel::load(modelPath(), doubleOpts(true));
  BodyShape s{at::zeros({1, 10}, at::kDouble), {}};
  BodyPose rest, bent;
  rest.body_pose = at::zeros({1, 63}, at::kDouble);
  bent.body_pose = at::zeros({1, 63}, at::kDouble);
  const int elbow = 18;                          // left elbow
  bent.body_pose[0][3 * (elbow - 1) + 2] = 1.2;  // bend about z
  auto a = m.forward(s, rest), b = m.forward(s, bent);
  std::vector<bool> sub(55, false);
  sub[elbow] = true;
  for (int j = 1; j < 55; ++j)
    if (sub[m.parents()[j]]) sub[j] = true;
  auto moved = (b.joints - a.joints).norm(2, -1)[0];
  for (int j = 0; j < 55; ++j) {
    if (sub[j] && j != elbow)
      EXPECT_GT(moved[j].item<double>(), 1e-3) << j;
    else
      EXPECT_LT(moved[j].item<double>(), 1e-12) << j;
  }
  // Subtree moves rigidly about the elbow: distances to it are preserved.
  auto da = (a.joints[0] - a.joints[0][elbow]).norm(2, -1);
  auto db = (b.joints[0] - b.joints[0][elbow]).norm(2, -1);
  EXPECT_TRUE(at::allclose(da, db, 1e-9, 1e-9));
  // Vertices with no weight on the subtree do not move.
  std::vector<int64_t> subj;
  for (int j = 0; j < 55; ++j)
    if (sub[j]) subj.push_back(j);
  auto npz = NpzReader(modelPath()).get("weights").toDoubles();
  auto vmove = (b.vertices - a.vertices).norm(2, -1)[0];
  int checked = 0;
  for (int64_t v = 0; v < m.numVertices(); ++v) {
    double w = 0;
    for (int64_t j : subj) w += npz[v * 55 + j];
    if (w == 0) {
      EXPECT_LT(vmove[v].item<double>(), 1e-12);
      ++checked;
    }
  }
  EXPECT_GT(checked, m.numVertices() / 2);
}

TEST(BodyModel, JointChainMatchesIndependentForwardKinematics) {
  auto m = BodyModel::load(modelPath(), doubleOpts());
  at::manual_seed(11);
  BodyShape s{at::randn({1, 10}, at::kDouble), {}};
  auto p = randomPose(1, 12, 0.6);
  auto out = m.forward(s, p);
  auto J = m.restJoints(s)[0];
  auto R = rot::aaToMatrix(m.fullPose(p, 1))[0];
  // Plain per-joint 4x4 chain with Eigen.
  std::vector<Eigen::Matrix4d> G(55);
  for (int j = 0; j < 55; ++j) {
    Eigen::Matrix4d L = Eigen::Matrix4d::Identity();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) L(r, c) = R[j][r][c].item<double>();
    int par = m.parents()[j];
    for (int r = 0; r < 3; ++r)
      L(r, 3) = J[j][r].item<double>() - (par >= 0 ? J[par][r].item<double>() : 0.0);
    G[j] = par >= 0 ? G[par] * L : L;
  }
  for (int j = 0; j < 55; ++j)
    for (int r = 0; r < 3; ++r)
      EXPECT_NEAR(out.joints[0][j][r].item<double>(), G[j](r, 3) + p.transl[0][r].item<double>(),
                  1e-10);
}

TEST(BodyModel, MarkerOnlyPathEqualsFullMesh) {
  auto markers = loadMarkerSet(test::smallBodyDir() + "/markers_ssm2_67.json");
  for (auto dtype : {at::kFloat, at::kDouble}) {
    BodyModelOptions o;
    o.dtype = dtype;
    auto m = BodyModel::load(posedirsModelPath(), o);
    at::manual_seed(5);
    BodyShape s{at::randn({2, 10}).to(dtype), {}};
    auto p = randomPose(10, 6);  // 2 bodies x 5 frames, body-major
    for (at::Tensor* t :
         {&p.transl, &p.global_orient, &p.body_pose, &p.left_hand, &p.right_hand, &p.jaw})
      *t = t->to(dtype);
    BodyShape s_full{s.betas.repeat_interleave(5, 0), {}};
    auto full = m.forward(s_full, p);
    auto cache = m.prepare(s, markers.vertex_ids);
    auto fast = m.forwardSelected(cache, p);
    auto idx = at::tensor(markers.vertex_ids, at::kLong);
    EXPECT_TRUE(at::allclose(fast.vertices, full.vertices.index_select(1, idx), 0, 1e-5));
    EXPECT_TRUE(at::allclose(fast.joints, full.joints, 0, 1e-5));
    // Without gradients float bodies take the loop path (body_model_loops.cpp): the same.
    {
      at::NoGradGuard ng;
      auto loops = m.forwardSelected(cache, p);
      EXPECT_TRUE(at::allclose(loops.vertices, fast.vertices, 0, 1e-5)) << dtype;
      EXPECT_TRUE(at::allclose(loops.joints, fast.joints, 0, 1e-5)) << dtype;
      BodyPose no_transl = p;
      no_transl.transl = at::Tensor();
      auto moved = m.forwardSelected(cache, no_transl).joints + p.transl.unsqueeze(1);
      EXPECT_TRUE(at::allclose(moved, fast.joints, 0, 1e-5));
    }
    // The pose correctives actually contribute here.
    BodyModel plain = BodyModel::load(modelPath(), o);
    auto nopd = plain.forward(s_full, p).vertices.index_select(1, idx);
    EXPECT_GT((nopd - fast.vertices).abs().max().item<double>(), 1e-4);
    at::NoGradGuard ng;  // the loop path without pose correctives
    auto plain_loops = plain.forwardSelected(plain.prepare(s, markers.vertex_ids), p);
    EXPECT_TRUE(at::allclose(plain_loops.vertices, nopd, 0, 1e-5));
  }
}

TEST(BodyModel, PrepareFromABasisEqualsPrepare) {
  // The trainer's per-step prepare (joints linear in betas, regressor applied once)
  // against the direct one: the same cache up to float rounding, expression included.
  auto markers = loadMarkerSet(test::smallBodyDir() + "/markers_ssm2_67.json");
  auto m = BodyModel::load(posedirsModelPath());
  at::manual_seed(8);
  BodyShape s{at::randn({3, 10}), {}};
  if (m.numExpression() > 0) s.expression = at::randn({3, m.numExpression()});
  const MarkerBasis basis = m.markerBasis(markers.vertex_ids);
  for (const BodyShape& shape : {BodyShape{s.betas, {}}, s}) {
    const ShapeCache a = m.prepare(shape, markers.vertex_ids), b = m.prepare(shape, basis);
    EXPECT_TRUE(at::allclose(b.joints_rest, a.joints_rest, 0, 1e-5));
    EXPECT_TRUE(at::allclose(b.verts_rest, a.verts_rest, 0, 1e-5));
    EXPECT_TRUE(at::equal(b.posedirs, a.posedirs));
    EXPECT_TRUE(at::equal(b.weights, a.weights));
    // Shapes really move the joints (the basis is not just the template's).
    EXPECT_GT((b.joints_rest - basis.joints.unsqueeze(0)).abs().max().item<double>(), 1e-3);
  }
  EXPECT_THROW(m.markerBasis({-1}), CheckError);
  EXPECT_THROW(m.prepare(BodyShape{at::zeros({1, 4}), {}}, basis), CheckError);
}

TEST(BodyModel, FusedGradientPathMatchesTheTensorPath) {
  // Float bodies whose cache needs no gradient take one autograd node of loops
  // (body_model_grad.cpp); its values and pose gradients against the tensor path's in
  // double, with and without pose correctives, with and without a translation, and with
  // zero rotations (the eyes: the series branch of Rodrigues).
  auto markers = loadMarkerSet(test::smallBodyDir() + "/markers_ssm2_67.json");
  for (const std::string& path : {posedirsModelPath(), modelPath()}) {
    auto mf = BodyModel::load(path);
    auto md = BodyModel::load(path, doubleOpts());
    at::manual_seed(12);
    at::Tensor betas = at::randn({2, 10}, at::kDouble);
    const BodyPose p0 = randomPose(6, 13, 0.8);  // 2 bodies x 3 frames
    auto wv = at::randn({6, 67, 3}, at::kDouble), wj = at::randn({6, 55, 3}, at::kDouble);
    for (bool transl : {true, false}) {
      // (loss, gradients of transl, orient, body, hands, jaw) of one path.
      auto run = [&](const BodyModel& m, at::ScalarType dt, bool* fused) {
        std::vector<at::Tensor> leaves;
        BodyPose p;
        for (auto [dst, src] : {std::pair{&p.transl, &p0.transl},
                                {&p.global_orient, &p0.global_orient},
                                {&p.body_pose, &p0.body_pose},
                                {&p.left_hand, &p0.left_hand},
                                {&p.right_hand, &p0.right_hand},
                                {&p.jaw, &p0.jaw}}) {
          *dst = src->to(dt).detach().requires_grad_();
          leaves.push_back(*dst);
        }
        if (!transl) p.transl = at::Tensor(), leaves[0] = at::Tensor();
        ShapeCache c = m.prepare({betas.to(dt), {}}, markers.vertex_ids);
        *fused = m.fusedGradAppliesForTest(c);
        auto out = m.forwardSelected(c, p);
        auto loss =
            (out.vertices.to(at::kDouble) * wv).sum() + (out.joints.to(at::kDouble) * wj).sum();
        std::vector<at::Tensor> in;
        for (auto& l : leaves)
          if (l.defined()) in.push_back(l);
        auto g = torch::autograd::grad({loss}, in);
        g.insert(g.begin(), loss.detach());
        return g;
      };
      bool fused_f = false, fused_d = true;
      auto gf = run(mf, at::kFloat, &fused_f), gd = run(md, at::kDouble, &fused_d);
      ASSERT_TRUE(fused_f);
      ASSERT_FALSE(fused_d);
      ASSERT_EQ(gf.size(), gd.size());
      for (size_t k = 0; k < gf.size(); ++k) {
        const double scale = gd[k].abs().max().item<double>();
        // Every gradient is exercised; the jaw moves markers only through the correctives.
        const bool jaw = k + 1 == gf.size();
        if (!jaw || path == posedirsModelPath()) {
          EXPECT_GT(scale, 1e-3) << path << " transl " << transl << " output " << k;
        }
        EXPECT_LT((gf[k].to(at::kDouble) - gd[k]).abs().max().item<double>(), 2e-5 * scale + 1e-6)
            << path << " transl " << transl << " output " << k;
      }
    }
  }
}

TEST(BodyModel, GradientsMatchFiniteDifferencesInDouble) {
  auto m = BodyModel::load(posedirsModelPath(), doubleOpts());
  std::vector<int64_t> ids = {3, 100, 250, 500, 700};
  at::manual_seed(9);
  auto betas0 = at::randn({1, 10}, at::kDouble);
  auto pose0 = randomPose(1, 10);
  auto w = at::randn({1, 5, 3}, at::kDouble);
  auto f = [&](const at::Tensor& betas, const at::Tensor& body, const at::Tensor& orient) {
    BodyPose p = pose0;
    p.body_pose = body;
    p.global_orient = orient;
    auto c = m.prepare({betas, {}}, ids);
    return (m.forwardSelected(c, p).vertices * w).sum();
  };
  auto b = betas0.clone().set_requires_grad(true);
  auto bp = pose0.body_pose.clone().set_requires_grad(true);
  auto go = pose0.global_orient.clone().set_requires_grad(true);
  auto g = torch::autograd::grad({f(b, bp, go)}, {b, bp, go});
  const double h = 1e-6;
  auto check = [&](int which, const at::Tensor& x0, const at::Tensor& grad, int every) {
    for (int64_t i = 0; i < x0.numel(); i += every) {
      auto xp = x0.clone(), xm = x0.clone();
      xp.view({-1})[i] += h;
      xm.view({-1})[i] -= h;
      auto eval = [&](const at::Tensor& x) {
        return f(which == 0 ? x : betas0, which == 1 ? x : pose0.body_pose,
                 which == 2 ? x : pose0.global_orient)
            .item<double>();
      };
      EXPECT_NEAR(grad.view({-1})[i].item<double>(), (eval(xp) - eval(xm)) / (2 * h), 1e-6)
          << "input " << which << " element " << i;
    }
  };
  check(0, betas0, g[0], 1);
  check(1, pose0.body_pose, g[1], 4);
  check(2, pose0.global_orient, g[2], 1);
}

TEST(BodyModel, BadFilesNameTheKey) {
  EXPECT_THROW(BodyModel::load("/nonexistent/SMPLX_MALE.npz"), IoError);
  auto c = readNpz(modelPath());
  const std::string dir = test::scratchDir("bad_model");
  auto expectError = [&](std::map<std::string, NpyArray> arrays, const std::string& needle) {
    writeNpz(dir + "/m.npz", arrays, false);
    try {
      BodyModel::load(dir + "/m.npz");
      FAIL() << "expected an error mentioning " << needle;
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("m.npz"), std::string::npos) << e.what();
    }
  };
  auto missing = c.arrays;
  missing.erase("J_regressor");
  expectError(missing, "key 'J_regressor' is missing");
  auto wrong = c.arrays;
  wrong["weights"] = NpyArray::fromFloats(std::vector<float>(10 * 55), {10, 55});
  expectError(wrong, "key 'weights'");
  auto badtree = c.arrays;
  auto kt = badtree["kintree_table"].toInt64s();
  kt[5] = 9;  // parent after child
  badtree["kintree_table"] = NpyArray::fromInt64s(kt, {2, 55});
  expectError(badtree, "key 'kintree_table'");
  BodyModelOptions many;
  many.num_betas = 11;  // v1.0 layout holds 10
  EXPECT_THROW(BodyModel::load(modelPath(), many), IoError);
}

TEST(BodyModel, Params93LayoutAndHandPca) {
  auto m = BodyModel::load(modelPath(), doubleOpts(true));
  auto p = at::zeros({1, 93}, at::kDouble);
  p[0][0] = 1.0;   // transl x
  p[0][69] = 0.5;  // first left-hand PCA coefficient
  auto pose = BodyPose::fromParams93(p);
  auto full = m.fullPose(pose, 1);  // [1,55,3]
  auto comps = NpzReader(modelPath()).get("hands_componentsl").toDoubles();
  for (int k = 0; k < 45; ++k)
    EXPECT_NEAR(full[0][25 + k / 3][k % 3].item<double>(), 0.5 * comps[k], 1e-7);
  BodyShape s{at::zeros({1, 10}, at::kDouble), {}};
  auto out = m.forward(s, pose);
  EXPECT_NEAR((out.joints[0][0][0] - m.restJoints(s)[0][0][0]).item<double>(), 1.0, 1e-9);
}

}  // namespace
}  // namespace gm
