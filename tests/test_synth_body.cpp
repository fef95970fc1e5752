#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "body/body_model.h"
#include "body/marker_set.h"
#include "body/synth_body.h"
#include "core/npy.h"
#include "test_util.h"

namespace gm {
namespace {

const std::string& dir() {
  return test::smallBodyDir();
}

TEST(SynthBody, WritesTheOfficialSchema) {
  for (Gender g : {Gender::Male, Gender::Female, Gender::Neutral}) {
    NpzReader r(dir() + "/" + bodyModelFileName(g));
    for (const char* k :
         {"v_template", "f", "shapedirs", "posedirs", "J_regressor", "weights", "kintree_table",
          "hands_componentsl", "hands_componentsr", "hands_meanl", "hands_meanr"})
      EXPECT_TRUE(r.has(k)) << k;
    const int64_t V = r.get("v_template").shape[0];
    EXPECT_EQ(r.get("shapedirs").shape, (std::vector<int64_t>{V, 3, 20}));  // v1.0 layout
    EXPECT_EQ(r.get("posedirs").shape, (std::vector<int64_t>{V, 3, 486}));
    EXPECT_EQ(r.get("J_regressor").shape, (std::vector<int64_t>{55, V}));
  }
}

// The landmark arrays that `smplx.create` (the reference Python package) requires, with
// the official shapes, face indices in range and barycentric coordinates summing to one.
TEST(SynthBody, WritesTheLandmarkArraysTheSmplxPackageNeeds) {
  for (Gender g : {Gender::Male, Gender::Female, Gender::Neutral}) {
    NpzReader r(dir() + "/" + bodyModelFileName(g));
    const int64_t F = r.get("f").shape[0];
    const std::vector<float> v = r.get("v_template").toFloats();
    const std::vector<int64_t> faces = r.get("f").toInt64s();
    float lo = 1e9f, hi = -1e9f;
    for (size_t i = 1; i < v.size(); i += 3) lo = std::min(lo, v[i]), hi = std::max(hi, v[i]);
    struct Want {
      const char* faces;
      const char* bary;
      std::vector<int64_t> shape;
    };
    for (const Want& w : {Want{"lmk_faces_idx", "lmk_bary_coords", {51}},
                          Want{"dynamic_lmk_faces_idx", "dynamic_lmk_bary_coords", {79, 17}}}) {
      ASSERT_TRUE(r.has(w.faces)) << w.faces;
      ASSERT_TRUE(r.has(w.bary)) << w.bary;
      EXPECT_EQ(r.get(w.faces).shape, w.shape);
      std::vector<int64_t> bshape = w.shape;
      bshape.push_back(3);
      EXPECT_EQ(r.get(w.bary).shape, bshape);
      const std::vector<int64_t> idx = r.get(w.faces).toInt64s();
      EXPECT_GE(*std::min_element(idx.begin(), idx.end()), 0);
      EXPECT_LT(*std::max_element(idx.begin(), idx.end()), F);
      EXPECT_GT(std::set<int64_t>(idx.begin(), idx.end()).size(), 10u);  // spread over the head
      for (int64_t fi : idx)  // on the head: the top fifth of the body (model space, Y up)
        for (int k = 0; k < 3; ++k)
          EXPECT_GT(v[3 * faces[3 * fi + k] + 1], lo + 0.8f * (hi - lo)) << w.faces << " " << fi;
      const std::vector<float> b = r.get(w.bary).toFloats();
      for (size_t i = 0; i + 2 < b.size(); i += 3) {
        EXPECT_NEAR(b[i] + b[i + 1] + b[i + 2], 1.f, 1e-6);
        EXPECT_GE(std::min({b[i], b[i + 1], b[i + 2]}), 0.f);
      }
    }
  }
}

TEST(SynthBody, VertexCountFollowsTheTarget) {
  SynthBodyOptions o;
  o.target_vertices = 10000;
  auto b = makeSynthBody(Gender::Male, o);
  EXPECT_NEAR(static_cast<double>(b.num_vertices), 10000.0, 300.0);
  o.target_vertices = 3000;
  EXPECT_NEAR(static_cast<double>(makeSynthBody(Gender::Male, o).num_vertices), 3000.0, 150.0);
}

TEST(SynthBody, MeshIsClosedAndOutwardOriented) {
  auto m = BodyModel::load(dir() + "/SMPLX_MALE.npz");
  auto f = m.faces();
  auto v = m.vTemplate().to(at::kDouble);
  std::map<std::pair<int64_t, int64_t>, int> directed;
  double volume = 0;
  for (int64_t i = 0; i < f.size(0); ++i) {
    int64_t a = f[i][0].item<int64_t>(), b = f[i][1].item<int64_t>(), c = f[i][2].item<int64_t>();
    for (auto e : {std::make_pair(a, b), std::make_pair(b, c), std::make_pair(c, a)}) directed[e]++;
    auto pa = v[a], pb = v[b], pc = v[c];
    volume += at::dot(pa, at::cross(pb, pc, 0)).item<double>() / 6.0;
  }
  // Closed and consistently oriented: every directed edge once, its reverse once.
  for (const auto& [e, n] : directed) {
    EXPECT_EQ(n, 1);
    EXPECT_EQ(directed.count({e.second, e.first}), 1u);
  }
  // Outward normals give a positive volume of a plausible size (tens of litres).
  EXPECT_GT(volume, 0.03);
  EXPECT_LT(volume, 0.2);
}

TEST(SynthBody, WeightsAndRegressorAreNormalised) {
  NpzReader r(dir() + "/SMPLX_FEMALE.npz");
  auto w = r.get("weights").toDoubles();
  auto jr = r.get("J_regressor").toDoubles();
  const int64_t V = r.get("v_template").shape[0];
  for (int64_t i = 0; i < V; ++i) {
    double s = 0;
    for (int j = 0; j < 55; ++j) {
      EXPECT_GE(w[i * 55 + j], 0.0);
      s += w[i * 55 + j];
    }
    EXPECT_NEAR(s, 1.0, 1e-5);
  }
  for (int j = 0; j < 55; ++j) {
    double s = 0;
    for (int64_t i = 0; i < V; ++i) s += jr[j * V + i];
    EXPECT_NEAR(s, 1.0, 1e-5) << "joint " << j;
  }
}

TEST(SynthBody, HumanProportionsInSmplxModelSpace) {
  auto male = BodyModel::load(dir() + "/SMPLX_MALE.npz");
  auto female = BodyModel::load(dir() + "/SMPLX_FEMALE.npz");
  BodyShape s{at::zeros({1, 10}), {}};
  auto jm = male.restJoints(s)[0];
  auto v = male.vTemplate();
  const double height = (v.select(1, 1).max() - v.select(1, 1).min()).item<double>();
  EXPECT_GT(height, 1.65);
  EXPECT_LT(height, 1.90);
  // Left is +x, the head is up (+y), the toes point forward (+z).
  EXPECT_GT(jm[1][0].item<double>(), 0.03);                       // left hip
  EXPECT_LT(jm[2][0].item<double>(), -0.03);                      // right hip
  EXPECT_GT(jm[15][1].item<double>(), jm[12][1].item<double>());  // head above neck
  EXPECT_GT(jm[10][2].item<double>(), jm[7][2].item<double>());   // toes ahead of ankle
  EXPECT_GT(jm[20][0].item<double>(), 0.5);                       // left wrist out at +x (T-pose)
  // Mirror symmetry of joints.
  EXPECT_NEAR(jm[16][0].item<double>(), -jm[17][0].item<double>(), 1e-5);
  // Female: shorter, hips wider relative to shoulders.
  auto jf = female.restJoints(s)[0];
  auto vf = female.vTemplate();
  EXPECT_LT((vf.select(1, 1).max() - vf.select(1, 1).min()).item<double>(), height - 0.05);
  auto ratio = [](const at::Tensor& j) {
    return (j[1][0] - j[2][0]).item<double>() / (j[16][0] - j[17][0]).item<double>();
  };
  EXPECT_GT(ratio(jf), ratio(jm) * 1.1);
}

double extent(const BodyModel& m, const at::Tensor& betas, int axis) {
  BodyPose p;
  p.body_pose = at::zeros({1, 63});
  auto v = m.forward({betas, {}}, p).vertices[0];
  return (v.select(1, axis).max() - v.select(1, axis).min()).item<double>();
}

TEST(SynthBody, ShapeComponentsChangeHeightAndWidthMonotonically) {
  auto m = BodyModel::load(dir() + "/SMPLX_NEUTRAL.npz", {});
  auto joints = [&](int k, double b) {
    auto betas = at::zeros({1, 10});
    betas[0][k] = b;
    return m.restJoints({betas, {}})[0];
  };
  double prev_h = 0, prev_hip = 0, prev_sh = 0, prev_leg = 0;
  for (double b : {-2.0, -1.0, 0.0, 1.0, 2.0}) {
    auto betas = at::zeros({1, 10});
    betas[0][0] = b;
    double h = extent(m, betas, 1);
    auto jh = joints(4, b), js = joints(3, b), jl = joints(2, b);
    double hip = (jh[1][0] - jh[2][0]).item<double>();
    double sh = (js[16][0] - js[17][0]).item<double>();
    double leg = (jl[1][1] - jl[7][1]).item<double>();
    if (b > -2.0) {
      EXPECT_GT(h, prev_h + 0.03) << "stature, beta " << b;
      EXPECT_GT(hip, prev_hip + 0.01) << "hip width, beta " << b;
      EXPECT_GT(sh, prev_sh + 0.01) << "shoulder width, beta " << b;
      EXPECT_GT(leg, prev_leg + 0.02) << "leg length, beta " << b;
    }
    prev_h = h, prev_hip = hip, prev_sh = sh, prev_leg = leg;
  }
  // Girth widens the body without making it taller.
  auto g = at::zeros({1, 10});
  g[0][1] = 2.0;
  EXPECT_GT(extent(m, g, 2), extent(m, at::zeros({1, 10}), 2) + 0.02);
  EXPECT_NEAR(extent(m, g, 1), extent(m, at::zeros({1, 10}), 1), 0.02);
}

TEST(SynthBody, MarkersSitAtTheirAnatomicalPlaces) {
  auto ms = loadMarkerSet(dir() + "/markers_ssm2_67.json");
  ASSERT_EQ(ms.size(), 67);
  auto official =
      loadMarkerSet(std::string(GAMMA_SOURCE_DIR) + "/configs/markers/ssm2_67_smplx.json", 10475);
  EXPECT_EQ(ms.names, official.names);  // same names, same order
  EXPECT_EQ(std::set<int64_t>(ms.vertex_ids.begin(), ms.vertex_ids.end()).size(), 67u);
  auto m = BodyModel::load(dir() + "/SMPLX_MALE.npz");
  auto v = m.vTemplate();
  auto pos = [&](const std::string& n) { return v[ms.vertex_ids[ms.indexOf(n)]]; };
  const double floor = v.select(1, 1).min().item<double>();
  for (int64_t i : ms.footIndices()) EXPECT_LT(pos(ms.names[i])[1].item<double>(), floor + 0.06);
  EXPECT_GT(pos("LHEE")[0].item<double>(), 0.0);  // left is +x
  EXPECT_LT(pos("RHEE")[0].item<double>(), 0.0);
  EXPECT_GT(pos("LTOE")[2].item<double>(), pos("LHEE")[2].item<double>() + 0.15);
  EXPECT_GT(pos("LFHD")[1].item<double>(), pos("C7")[1].item<double>());
  EXPECT_GT(pos("STRN")[2].item<double>(), pos("T8")[2].item<double>());  // front vs back
  EXPECT_GT(pos("LIWR")[0].item<double>(), pos("LELB")[0].item<double>());
}

TEST(SynthBody, SeedJittersProportionsDeterministically) {
  SynthBodyOptions a, b, c;
  a.target_vertices = b.target_vertices = c.target_vertices = 800;
  b.seed = c.seed = 42;
  auto va = makeSynthBody(Gender::Male, a).arrays.at("v_template").data;
  auto vb = makeSynthBody(Gender::Male, b).arrays.at("v_template").data;
  auto vc = makeSynthBody(Gender::Male, c).arrays.at("v_template").data;
  EXPECT_EQ(vb, vc);
  EXPECT_NE(va, vb);
}

}  // namespace
}  // namespace gm
