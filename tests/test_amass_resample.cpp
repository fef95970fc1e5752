#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>

#include "core/npy.h"
#include "data/motion.h"
#include "data/resample.h"
#include "test_util.h"

namespace gm {
namespace {

// An AMASS-like file of either variant, with per-frame values that identify the frame.
std::map<std::string, NpyArray> amassArrays(int64_t T, int width, bool smplx) {
  std::vector<double> poses(T * width), trans(T * 3);
  for (int64_t t = 0; t < T; ++t) {
    for (int k = 0; k < width; ++k) poses[t * width + k] = 0.001 * k + 0.01 * t;
    for (int k = 0; k < 3; ++k) trans[t * 3 + k] = t + 0.1 * k;
  }
  std::map<std::string, NpyArray> a;
  a["poses"] = NpyArray::fromDoubles(poses, {T, width});
  a["trans"] = NpyArray::fromDoubles(trans, {T, 3});
  std::vector<double> betas(16);
  for (int i = 0; i < 16; ++i) betas[i] = 0.1 * i;
  a["betas"] = NpyArray::fromDoubles(betas, {16});
  if (smplx) {
    a["gender"] = NpyArray::unicodeScalar("female");
    a["mocap_frame_rate"] = NpyArray::scalarDouble(60.0);
    a["surface_model_type"] = NpyArray::unicodeScalar("smplx");
  } else {
    a["gender"] = NpyArray::bytesScalar("male");  // older files store bytes
    a["mocap_framerate"] = NpyArray::scalarDouble(120.0);
    a["dmpls"] = NpyArray::fromDoubles(std::vector<double>(T * 8), {T, 8});
  }
  return a;
}

TEST(Amass, ReadsSmplhGVariant) {
  const std::string path = test::scratchDir("amass_g") + "/walk_poses.npz";
  writeNpz(path, amassArrays(30, 156, false));
  AmassRead r = readAmass(path);
  ASSERT_EQ(r.status, AmassStatus::Ok) << r.message;
  EXPECT_EQ(r.seq.frames, 30);
  EXPECT_EQ(r.seq.gender, Gender::Male);
  EXPECT_DOUBLE_EQ(r.seq.fps, 120.0);
  ASSERT_EQ(r.seq.betas.size(), 10u);  // first 10 of 16
  EXPECT_FLOAT_EQ(r.seq.betas[9], 0.9f);
  // poses[:, 0:3] root, [3:66] body; hands ignored.
  EXPECT_FLOAT_EQ(r.seq.root_orient[5 * 3 + 1], 0.001f * 1 + 0.05f);
  EXPECT_FLOAT_EQ(r.seq.pose_body[5 * 63 + 62], 0.001f * 65 + 0.05f);
  EXPECT_FLOAT_EQ(r.seq.transl[29 * 3 + 2], 29.2f);
}

TEST(Amass, ReadsSmplxNVariantPreferringExplicitFields) {
  const std::string path = test::scratchDir("amass_n") + "/x_stageii.npz";
  auto a = amassArrays(20, 165, true);
  std::vector<double> root(20 * 3, 0.5), body(20 * 63, -0.25);
  a["root_orient"] = NpyArray::fromDoubles(root, {20, 3});
  a["pose_body"] = NpyArray::fromDoubles(body, {20, 63});
  writeNpz(path, a);
  AmassRead r = readAmass(path);
  ASSERT_EQ(r.status, AmassStatus::Ok) << r.message;
  EXPECT_EQ(r.seq.gender, Gender::Female);
  EXPECT_DOUBLE_EQ(r.seq.fps, 60.0);
  EXPECT_FLOAT_EQ(r.seq.root_orient[7], 0.5f);
  EXPECT_FLOAT_EQ(r.seq.pose_body[100], -0.25f);
}

TEST(Amass, WriterRoundTripsAndNumpyReadsIt) {
  MotionSequence s;
  s.gender = Gender::Female;
  s.betas = std::vector<float>(10, 0.3f);
  s.fps = 120;
  s.frames = 4;
  s.transl = std::vector<float>(12, 1.5f);
  s.root_orient = std::vector<float>(12, 0.1f);
  s.pose_body = std::vector<float>(4 * 63, -0.2f);
  const std::string path = test::scratchDir("amass_w") + "/seq.npz";
  writeAmassSmplx(path, s);
  AmassRead r = readAmass(path);
  ASSERT_EQ(r.status, AmassStatus::Ok) << r.message;
  EXPECT_EQ(r.seq.frames, 4);
  EXPECT_EQ(r.seq.pose_body, s.pose_body);
  EXPECT_EQ(r.seq.gender, Gender::Female);
  const std::string py = test::numpyPython();
  if (py.empty()) GTEST_SKIP() << "python3-numpy not installed";
  std::string out;
  EXPECT_EQ(test::runCommand(py + " -c \"import numpy as np; d=np.load('" + path +
                                 "'); assert d['poses'].shape==(4,165); "
                                 "assert str(d['gender'])=='female'; "
                                 "assert float(d['mocap_frame_rate'])==120.0; "
                                 "assert str(d['surface_model_type'])=='smplx'\"",
                             &out),
            0)
      << out;
}

TEST(Amass, BadFilesAreReportedNotThrown) {
  const std::string dir = test::scratchDir("amass_bad");
  auto good = amassArrays(30, 156, false);
  auto check = [&](const std::string& name, std::map<std::string, NpyArray> a,
                   const std::string& needle, AmassStatus want = AmassStatus::Invalid) {
    writeNpz(dir + "/" + name, a);
    AmassRead r = readAmass(dir + "/" + name);
    EXPECT_EQ(r.status, want) << name;
    EXPECT_NE(r.message.find(name), std::string::npos) << r.message;
    EXPECT_NE(r.message.find(needle), std::string::npos) << r.message;
  };
  auto a = good;
  a.erase("trans");
  check("no_trans.npz", a, "'trans'");
  a = good;
  a["poses"] = NpyArray::fromDoubles(std::vector<double>(30 * 100), {30, 100});
  check("wide.npz", a, "width 156");
  a = good;
  std::vector<double> p(30 * 156, 0.0);
  p[10] = std::nan("");  // a body-pose value (hand values are ignored)
  a["poses"] = NpyArray::fromDoubles(p, {30, 156});
  check("nan.npz", a, "NaN");
  a = good;
  a["gender"] = NpyArray::unicodeScalar("robot");
  check("robot.npz", a, "'gender'");
  std::map<std::string, NpyArray> shape;
  shape["betas"] = NpyArray::fromDoubles(std::vector<double>(16), {16});
  shape["gender"] = NpyArray::unicodeScalar("male");
  check("shape.npz", shape, "shape file", AmassStatus::NotAMotion);
  // A truncated archive.
  writeNpz(dir + "/trunc.npz", good);
  std::ifstream in(dir + "/trunc.npz", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(dir + "/trunc.npz", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  AmassRead r = readAmass(dir + "/trunc.npz");
  EXPECT_EQ(r.status, AmassStatus::Invalid);
  EXPECT_NE(r.message.find("trunc.npz"), std::string::npos) << r.message;
}

// Analytic motion: rotation angle w*t about a fixed axis, translation linear in t. Slerp
// and lerp reproduce both exactly at any intermediate time.
MotionSequence analytic(double fps, double seconds) {
  MotionSequence s;
  s.fps = fps;
  s.frames = static_cast<int64_t>(std::floor(seconds * fps)) + 1;
  s.betas.assign(10, 0.f);
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, -0.5).normalized();
  for (int64_t i = 0; i < s.frames; ++i) {
    const double t = i / fps;
    for (int k = 0; k < 3; ++k) s.transl.push_back(static_cast<float>(0.7 * t * (k + 1)));
    Eigen::Vector3d r = axis * (0.2 + 1.1 * t);
    for (int k = 0; k < 3; ++k) s.root_orient.push_back(static_cast<float>(r[k]));
    for (int j = 0; j < 21; ++j) {
      Eigen::Vector3d b = axis * (0.05 * j - 0.4 * t);
      for (int k = 0; k < 3; ++k) s.pose_body.push_back(static_cast<float>(b[k]));
    }
  }
  return s;
}

TEST(Resample, MatchesAnalyticMotionAtEveryRate) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, -0.5).normalized();
  for (double fps : {30.0, 59.94, 60.0, 100.0, 120.0, 250.0}) {
    SCOPED_TRACE(fps);
    MotionSequence in = analytic(fps, 3.0);
    MotionSequence out = resampleMotion(in, 40.0);
    EXPECT_DOUBLE_EQ(out.fps, 40.0);
    const double duration = (in.frames - 1) / fps;
    EXPECT_EQ(out.frames, static_cast<int64_t>(std::floor(duration * 40 + 1e-6)) + 1);
    EXPECT_LE((out.frames - 1) / 40.0, duration + 1e-9);
    for (int64_t k = 0; k < out.frames; ++k) {
      const double t = k / 40.0;
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(out.transl[k * 3 + c], 0.7 * t * (c + 1), 1e-5);
      // Compare rotations, not axis-angle vectors (angles above pi flip representation).
      auto angleBetween = [](const float* aa, const Eigen::Vector3d& want) {
        Eigen::Vector3d v(aa[0], aa[1], aa[2]);
        Eigen::AngleAxisd a(v.norm(), v.norm() > 0 ? v.normalized() : Eigen::Vector3d::UnitX());
        Eigen::AngleAxisd b(want.norm(), want.normalized());
        return Eigen::Quaterniond(a).angularDistance(Eigen::Quaterniond(b));
      };
      EXPECT_LT(angleBetween(&out.root_orient[k * 3], axis * (0.2 + 1.1 * t)), 1e-5) << k;
      EXPECT_LT(angleBetween(&out.pose_body[k * 63 + 30], axis * (0.05 * 10 - 0.4 * t)), 1e-5) << k;
    }
  }
}

TEST(Resample, From120IsExactlyEveryThirdFrame) {
  MotionSequence in = analytic(120.0, 2.0);
  MotionSequence out = resampleMotion(in, 40.0);
  EXPECT_EQ(out.frames, 81);
  for (int64_t k = 0; k < out.frames; ++k)
    for (int c = 0; c < 63; ++c) EXPECT_EQ(out.pose_body[k * 63 + c], in.pose_body[3 * k * 63 + c]);
  // 60 fps is not left at 60 (the official integer stride would): 2 s -> 81 frames.
  EXPECT_EQ(resampleMotion(analytic(60.0, 2.0), 40.0).frames, 81);
}

}  // namespace
}  // namespace gm
