// BVH parsing and retargeting onto the SMPL-X tree: hand-made files with known
// kinematics, and the shared Bandai-Namco clips (read in ../shared/data, never copied).
#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "body/body_model.h"
#include "body/marker_set.h"
#include "core/error.h"
#include "core/fs.h"
#include "data/bvh.h"
#include "data/import_bvh.h"
#include "data/motion.h"
#include "data/prepare.h"
#include "data/retarget.h"
#include "test_util.h"

namespace fs = std::filesystem;

namespace gm {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

Mat3 rx(double d) {
  return Eigen::AngleAxisd(d * M_PI / 180, Vec3::UnitX()).toRotationMatrix();
}
Mat3 ry(double d) {
  return Eigen::AngleAxisd(d * M_PI / 180, Vec3::UnitY()).toRotationMatrix();
}
Mat3 rz(double d) {
  return Eigen::AngleAxisd(d * M_PI / 180, Vec3::UnitZ()).toRotationMatrix();
}

double angleDeg(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / M_PI;
}

TEST(Bvh, ChannelOrdersAndForwardKinematics) {
  // Root with ZXY rotations, a child with position channels that replace its OFFSET and
  // XYZ rotations, an end site.
  const std::string text =
      "HIERARCHY\nROOT A\n{\n  OFFSET 0 0 0\n"
      "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "  JOINT B\n  {\n    OFFSET 9 9 9\n"
      "    CHANNELS 6 Xposition Yposition Zposition Xrotation Yrotation Zrotation\n"
      "    End Site\n    {\n      OFFSET 0 0 5\n    }\n  }\n}\n"
      "MOTION\nFrames: 2\nFrame Time: 0.0083333\n"
      "1 2 3 30 40 50 0 10 0 10 20 30\n"
      "0 0 0 0 0 0 0 0 0 0 0 0\n";
  BvhClip c = parseBvh(text, "mem.bvh");
  ASSERT_EQ(c.joints.size(), 2u);
  EXPECT_EQ(c.num_channels, 12);
  EXPECT_EQ(c.frames, 2);
  EXPECT_NEAR(c.fps(), 120.0, 0.01);
  EXPECT_TRUE(c.joints[1].has_end);
  BvhPose p;
  bvhForward(c, 0, p);
  const Mat3 Ra = rz(30) * rx(40) * ry(50);
  const Mat3 Rb = Ra * rx(10) * ry(20) * rz(30);
  EXPECT_TRUE(p.rot[0].isApprox(Ra, 1e-12));
  EXPECT_TRUE(p.rot[1].isApprox(Rb, 1e-12));
  EXPECT_TRUE(p.pos[0].isApprox(Vec3(1, 2, 3), 1e-12));
  // B's position channels (0, 10, 0) replace its OFFSET (9, 9, 9).
  EXPECT_TRUE(p.pos[1].isApprox(Vec3(1, 2, 3) + Ra * Vec3(0, 10, 0), 1e-12));
  bvhRestPose(c, p);
  EXPECT_TRUE(p.pos[1].isApprox(Vec3(9, 9, 9), 1e-12));
  EXPECT_TRUE(p.rot[1].isApprox(Mat3::Identity(), 1e-12));
}

void expectIoError(const std::string& text, const std::vector<std::string>& parts) {
  try {
    parseBvh(text, "bad.bvh");
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const IoError& e) {
    for (const auto& s : parts)
      EXPECT_NE(std::string(e.what()).find(s), std::string::npos) << e.what() << " lacks " << s;
  }
}

TEST(Bvh, MalformedFilesNameTheLine) {
  const std::string head =
      "HIERARCHY\nROOT A\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n}\n";
  expectIoError("HIERARCHY\nROOT A\n{\n  OFFSET 0 x 0\n",
                {"bad.bvh:4:", "OFFSET coordinate", "'x'"});
  expectIoError("HIERARCHY\nROOT A\n{\n  OFFSET 0 0 0\n  CHANNELS 1 Wrotation\n}\n",
                {"bad.bvh:5:", "Wrotation"});
  expectIoError(head + "MOTION\nFrames: 2\nFrame Time: 0.03\n1 2 3\n4 5\n",
                {"bad.bvh:11:", "motion row 2", "expected 3 values"});
  expectIoError(head + "MOTION\nFrames: 3\nFrame Time: 0.03\n1 2 3\n4 5 6\n",
                {"expected 3 motion rows", "found 2"});
  expectIoError(head + "MOTION\nFrames: 1\nFrame Time: 0\n1 2 3\n", {"frame time"});
  // A frame count the file cannot hold is refused before the motion is allocated (found by
  // fuzzing: 'Frames: 99999999' asked for 9 GB).
  expectIoError(head + "MOTION\nFrames: 99999999\nFrame Time: 0.03\n1 2 3\n",
                {"Frames: 99999999", "cannot fit"});
  expectIoError("HIERARCHY\nROOT A\n{\n  OFFSET 0 0 0\n  CHANNELS 0\n  JOINT A\n",
                {"bad.bvh:6:", "appears twice"});
  EXPECT_THROW(readBvh("/nonexistent/x.bvh"), IoError);
}

// ---------------------------------------------------------------------------------------
// A CMU-like skeleton written by the test: Y-up, T-pose, facing +Z, body-left at +X.
struct SkelJoint {
  const char* name;
  const char* parent;
  Vec3 offset_cm;
};
const std::vector<SkelJoint>& cmuLike() {
  static const std::vector<SkelJoint> s = {
      {"Hips", "", {0, 0, 0}},
      {"LHipJoint", "Hips", {0, 0, 0}},
      {"LeftUpLeg", "LHipJoint", {9, -6, 0}},
      {"LeftLeg", "LeftUpLeg", {0, -41, 0}},
      {"LeftFoot", "LeftLeg", {0, -41, 0}},
      {"LeftToeBase", "LeftFoot", {0, -6, 13}},
      {"RHipJoint", "Hips", {0, 0, 0}},
      {"RightUpLeg", "RHipJoint", {-9, -6, 0}},
      {"RightLeg", "RightUpLeg", {0, -41, 0}},
      {"RightFoot", "RightLeg", {0, -41, 0}},
      {"RightToeBase", "RightFoot", {0, -6, 13}},
      {"LowerBack", "Hips", {0, 0, 0}},
      {"Spine", "LowerBack", {0, 12, 0}},
      {"Spine1", "Spine", {0, 22, 0}},
      {"Neck", "Spine1", {0, 0, 0}},
      {"Neck1", "Neck", {0, 10, 0}},
      {"Head", "Neck1", {0, 9, 0}},
      {"LeftShoulder", "Spine1", {0, 0, 0}},
      {"LeftArm", "LeftShoulder", {17, 2, 0}},
      {"LeftForeArm", "LeftArm", {28, 0, 0}},
      {"LeftHand", "LeftForeArm", {25, 0, 0}},
      {"RightShoulder", "Spine1", {0, 0, 0}},
      {"RightArm", "RightShoulder", {-17, 2, 0}},
      {"RightForeArm", "RightArm", {-28, 0, 0}},
      {"RightHand", "RightForeArm", {-25, 0, 0}},
  };
  return s;
}

// Local Euler angles (degrees, about X, Y, Z) of each joint at time t, and the root position
// in cm: a walk along +Z at 1.2 m/s with swinging legs and arms and a slow yaw sway.
struct Frame {
  Vec3 root;
  std::vector<Vec3> euler;
};
Frame analyticMotion(double t) {
  Frame f;
  const auto& s = cmuLike();
  f.euler.assign(s.size(), Vec3::Zero());
  const double w = 2 * M_PI;  // one stride per second
  f.root = Vec3(0, 92 + 2 * std::sin(2 * w * t), 120 * t);
  auto set = [&](const char* n, const Vec3& e) {
    for (size_t i = 0; i < s.size(); ++i)
      if (std::string(s[i].name) == n) f.euler[i] = e;
  };
  set("Hips", {0, 8 * std::sin(w * t), 0});
  set("LeftUpLeg", {-25 * std::sin(w * t), 0, 0});
  set("RightUpLeg", {25 * std::sin(w * t), 0, 0});
  set("LeftLeg", {20 * (1 - std::cos(w * t)), 0, 0});
  set("RightLeg", {20 * (1 + std::cos(w * t)), 0, 0});
  set("LeftFoot", {-10 * std::sin(w * t), 0, 0});
  set("Spine", {5, 4 * std::sin(w * t), 0});
  set("Neck1", {-5, 0, 0});
  set("LeftArm", {20 * std::sin(w * t), 0, -70});
  set("RightArm", {-20 * std::sin(w * t), 0, 70});
  set("LeftForeArm", {0, 25, 0});
  set("RightForeArm", {0, -25, 0});
  return f;
}

// Writes the skeleton and motion as BVH: rotations in `order` (e.g. "ZYX"), offsets in
// `unit_m` metres per unit, `tpose_first` adds a zero frame 0 (as CMU's files have).
std::string writeCmuLike(const std::string& path, double fps, double seconds,
                         const std::string& order, double unit_m, bool tpose_first) {
  const auto& s = cmuLike();
  const double k = 0.01 / unit_m;
  std::ostringstream os;
  os << "HIERARCHY\n";
  std::function<void(size_t, int)> joint = [&](size_t i, int depth) {
    const std::string ind(2 * depth, ' ');
    os << ind << (depth ? "JOINT " : "ROOT ") << s[i].name << "\n" << ind << "{\n";
    os << ind << "  OFFSET " << s[i].offset_cm.x() * k << " " << s[i].offset_cm.y() * k << " "
       << s[i].offset_cm.z() * k << "\n";
    os << ind << "  CHANNELS " << (depth ? "3" : "6 Xposition Yposition Zposition");
    for (char c : order) os << " " << c << "rotation";
    os << "\n";
    bool child = false;
    for (size_t j = 0; j < s.size(); ++j)
      if (std::string(s[j].parent) == s[i].name) {
        joint(j, depth + 1);
        child = true;
      }
    if (!child)
      os << ind << "  End Site\n"
         << ind << "  {\n"
         << ind << "    OFFSET 0 5 0\n"
         << ind << "  }\n";
    os << ind << "}\n";
  };
  joint(0, 0);
  const int64_t n = static_cast<int64_t>(std::llround(seconds * fps)) + 1;
  os << "MOTION\nFrames: " << n + (tpose_first ? 1 : 0) << "\nFrame Time: " << 1.0 / fps << "\n";
  os.precision(10);
  auto emit = [&](const Frame& f) {
    os << f.root.x() * k << " " << f.root.y() * k << " " << f.root.z() * k;
    for (size_t i = 0; i < s.size(); ++i) {
      // Angles such that the product in `order` equals Rx(ex) Ry(ey) Rz(ez)... for the
      // test only single-axis or X-then-Z motions matter, so convert via the matrix.
      const Vec3& e = f.euler[i];
      const Mat3 R = rx(e.x()) * ry(e.y()) * rz(e.z());
      Vec3 a;
      int ax[3];
      for (int c = 0; c < 3; ++c) ax[c] = order[c] - 'X';
      a = R.eulerAngles(ax[0], ax[1], ax[2]) * 180 / M_PI;
      for (int c = 0; c < 3; ++c) os << " " << a[c];
    }
    os << "\n";
  };
  if (tpose_first) {
    Frame z = analyticMotion(0);
    for (auto& e : z.euler) e.setZero();
    emit(z);
  }
  for (int64_t f = 0; f < n; ++f) emit(analyticMotion(f / fps));
  std::ofstream(path) << os.str();
  return path;
}

SkeletonMapConfig cmuLikeMapYaml(const std::string& dir) {
  // Same names as the built-in CMU map, centimetres, no T-pose frame, written as a file.
  std::ofstream(dir + "/map.yaml")
      << "name: cmu-like\nunit: 0.01\nup_axis: y\nskip_frames: 0\njoints:\n"
         "  pelvis: Hips\n  left_hip: LeftUpLeg\n  right_hip: RightUpLeg\n  spine1: LowerBack\n"
         "  left_knee: LeftLeg\n  right_knee: RightLeg\n  spine2: Spine\n  left_ankle: LeftFoot\n"
         "  right_ankle: RightFoot\n  spine3: Spine1\n  left_foot: LeftToeBase\n"
         "  right_foot: RightToeBase\n  neck: Neck\n  left_collar: LeftShoulder\n"
         "  right_collar: RightShoulder\n  head: Head\n  left_shoulder: LeftArm\n"
         "  right_shoulder: RightArm\n  left_elbow: LeftForeArm\n  right_elbow: RightForeArm\n"
         "  left_wrist: LeftHand\n  right_wrist: RightHand\n";
  return skeletonMap(dir + "/map.yaml");
}

const BodyModel& smallNeutral() {
  static BodyModel m = BodyModel::load(test::smallBodyDir() + "/SMPLX_NEUTRAL.npz");
  return m;
}

struct Posed {
  at::Tensor joints;    // [T,55,3]
  at::Tensor vertices;  // [T,V,3]
};
// Independent check path: the body model's own forward pass on the written sequence.
Posed pose(const BodyModel& m, const MotionSequence& s) {
  const int64_t T = s.frames;
  BodyPose p;
  p.transl = at::tensor(s.transl).view({T, 3});
  p.global_orient = at::tensor(s.root_orient).view({T, 3});
  p.body_pose = at::tensor(s.pose_body).view({T, 63});
  BodyOutput o = m.forward(BodyShape{at::tensor(s.betas).view({1, -1}), {}}, p);
  return {o.joints, o.vertices};
}
Vec3 joint(const Posed& p, int64_t t, int j) {
  auto a = p.joints[t][j];
  return Vec3(a[0].item<float>(), a[1].item<float>(), a[2].item<float>());
}

// Mean angle (deg) between the posed target bones and the source bones over all frames.
double meanBoneAngle(const BvhClip& clip, const SkeletonMapConfig& map, const Posed& p,
                     int64_t frames, double* worst) {
  const auto bones = mappedBones(clip, map);
  double sum = 0;
  int64_t n = 0;
  *worst = 0;
  for (int64_t t = 0; t < frames; ++t) {
    const auto src = sourceJointsWorld(clip, map, t + map.skip_frames);
    for (const auto& b : bones) {
      const double a = angleDeg(joint(p, t, b.child) - joint(p, t, b.joint),
                                src[b.src_child] - src[b.src_joint]);
      sum += a;
      ++n;
      *worst = std::max(*worst, a);
    }
  }
  return sum / n;
}

TEST(Retarget, CmuSkeletonWithTPoseFrame) {
  const std::string dir = test::scratchDir("bvh_cmu");
  // ASF units and ZYX, as the cgspeed files; frame 0 is the added T-pose.
  BvhClip clip = readBvh(writeCmuLike(dir + "/walk.bvh", 120, 2.0, "ZYX", 0.056444, true));
  const SkeletonMapConfig map = skeletonMap("cmu");
  Retargeted r = retargetBvh(clip, map, smallNeutral(), {});
  EXPECT_EQ(r.seq.frames, 241);  // the T-pose frame is dropped
  EXPECT_EQ(r.report.source_frames, 241);
  const Posed p = pose(smallNeutral(), r.seq);
  double worst = 0;
  const double mean = meanBoneAngle(clip, map, p, r.seq.frames, &worst);
  // Bones that are rigid in their joint's frame match exactly; the neck spans the keyed
  // Neck1 and the spine2 bone is shared, so a little error remains there.
  EXPECT_LT(mean, 1.0);
  EXPECT_LT(worst, 6.0);
  EXPECT_NEAR(mean, r.report.bone_angle_mean, 0.05);
  // R_x(+90 deg) takes the source's +Z (facing, Y-up) to -Y in the Z-up world; left stays +X.
  const Vec3 lr = joint(p, 0, 1) - joint(p, 0, 2);
  EXPECT_GT(lr.normalized().x(), 0.95);
  // Walking 1.2 m/s along the source's +Z is -Y here, scaled by the leg-length ratio.
  const Vec3 d = joint(p, 240, 0) - joint(p, 0, 0);
  EXPECT_NEAR(-d.y() / 2.0, 1.2 * r.report.root_scale, 0.01);
  EXPECT_NEAR(d.x(), 0, 0.01);
}

TEST(Retarget, FrameRateConversionTo40Fps) {
  const std::string dir = test::scratchDir("bvh_fps");
  const SkeletonMapConfig map = cmuLikeMapYaml(dir);
  const BodyModel& m = smallNeutral();
  auto run = [&](double fps, double out_fps) {
    BvhClip c = readBvh(
        writeCmuLike(dir + "/w" + std::to_string(int(fps)) + ".bvh", fps, 3.0, "ZXY", 0.01, false));
    RetargetOptions o;
    o.fps = out_fps;
    o.align_floor = false;  // compare raw heights
    return retargetBvh(c, map, m, o).seq;
  };
  const MotionSequence native40 = run(40, 0), from120 = run(120, 40), raw120 = run(120, 0),
                       from30 = run(30, 40);
  ASSERT_EQ(native40.frames, 121);
  ASSERT_EQ(from120.frames, 121);
  ASSERT_EQ(from30.frames, 121);
  EXPECT_EQ(from120.fps, 40);
  // 120 -> 40 is every third frame, unchanged.
  for (int64_t k = 0; k < 121; ++k)
    for (int c = 0; c < 63; ++c)
      ASSERT_EQ(from120.pose_body[k * 63 + c], raw120.pose_body[3 * k * 63 + c]);
  // 30 -> 40 interpolates in time: against the motion sampled at 40 fps directly.
  double max_tr = 0, max_rot = 0;
  for (int64_t k = 0; k < 121; ++k) {
    for (int c = 0; c < 3; ++c)
      max_tr =
          std::max<double>(max_tr, std::abs(from30.transl[k * 3 + c] - native40.transl[k * 3 + c]));
    for (int j = 0; j < 21; ++j) {
      auto q = [&](const MotionSequence& s) {
        Vec3 v(s.pose_body[k * 63 + 3 * j], s.pose_body[k * 63 + 3 * j + 1],
               s.pose_body[k * 63 + 3 * j + 2]);
        return v.norm() < 1e-12 ? Eigen::Quaterniond::Identity()
                                : Eigen::Quaterniond(Eigen::AngleAxisd(v.norm(), v.normalized()));
      };
      max_rot = std::max(max_rot, q(from30).angularDistance(q(native40)) * 180 / M_PI);
    }
  }
  // Linear interpolation of a 1 Hz sway of 2 cm at 30 fps: under 1 mm; rotations: slerp of
  // ~25 degree 1 Hz swings between 30 fps samples, well under a degree.
  EXPECT_LT(max_tr, 1e-3);
  EXPECT_LT(max_rot, 1.0);
}

TEST(Retarget, MapErrorsNameTheJoint) {
  const std::string dir = test::scratchDir("bvh_maperr");
  BvhClip clip = readBvh(writeCmuLike(dir + "/w.bvh", 30, 1.0, "ZYX", 0.01, false));
  SkeletonMapConfig map = skeletonMap("cmu");
  map.joints.emplace_back("left_tail", "Hips");
  try {
    retargetBvh(clip, map, smallNeutral(), {});
    ADD_FAILURE();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("left_tail"), std::string::npos) << e.what();
  }
  map = skeletonMap("bandai");
  try {
    retargetBvh(clip, map, smallNeutral(), {});
    ADD_FAILURE();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("'UpperLeg_L'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("w.bvh"), std::string::npos) << e.what();
  }
  std::ofstream(dir + "/bad.yaml") << "unit: 0.01\njoints: {pelvis: Hips}\nfoo: 1\n";
  EXPECT_THROW(skeletonMap(dir + "/bad.yaml"), ConfigError);
  EXPECT_THROW(skeletonMap("nosuchmap"), ConfigError);
}

// ---------------------------------------------------------------------------------------
// The shared Bandai-Namco clips.
const std::string kBandai = std::string(GAMMA_SOURCE_DIR) + "/../shared/data/mocap/bandai-namco-1";

#define REQUIRE_BANDAI()                                       \
  if (!fs::exists(kBandai + "/dataset-1_walk_normal_001.bvh")) \
  GTEST_SKIP() << "shared Bandai-Namco clips not found at " << kBandai

struct FootStats {
  double stance_speed_median = 0;   // [m/s] horizontal speed of the lower foot's markers
  double stance_height_median = 0;  // [m] height of the lowest foot marker
  double pelvis_speed = 0;          // [m/s] mean horizontal pelvis speed
};

// Per frame the lower foot (by its lowest marker) is the stance foot of a walk.
FootStats footStats(const Posed& p, double fps, const MarkerSet& ms) {
  std::vector<int64_t> idx;  // vertex ids, R: 0..2, L: 3..5
  for (int64_t i : ms.footIndices()) idx.push_back(ms.vertex_ids[i]);
  const int64_t T = p.vertices.size(0);
  at::Tensor feet = p.vertices.index_select(1, at::tensor(idx));
  auto a = feet.accessor<float, 3>();
  std::vector<double> speeds, heights;
  for (int64_t t = 0; t + 1 < T; ++t) {
    double lowR = 1e9, lowL = 1e9;
    for (int k = 0; k < 3; ++k) lowR = std::min<double>(lowR, a[t][k][2]);
    for (int k = 3; k < 6; ++k) lowL = std::min<double>(lowL, a[t][k][2]);
    const int k0 = lowR < lowL ? 0 : 3;
    double sp = 0;
    for (int k = k0; k < k0 + 3; ++k)
      sp += std::hypot(a[t + 1][k][0] - a[t][k][0], a[t + 1][k][1] - a[t][k][1]) * fps / 3;
    speeds.push_back(sp);
    heights.push_back(std::min(lowR, lowL));
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  FootStats s;
  s.stance_speed_median = median(speeds);
  s.stance_height_median = median(heights);
  const Vec3 d = joint(p, T - 1, 0) - joint(p, 0, 0);
  s.pelvis_speed = std::hypot(d.x(), d.y()) * fps / (T - 1);
  return s;
}

TEST(RetargetBandai, WalkClipsKeepBonesFeetSidesAndSpeed) {
  REQUIRE_BANDAI();
  const BodyModel& m = smallNeutral();
  const MarkerSet ms =
      loadMarkerSet(test::smallBodyDir() + "/markers_ssm2_67.json", m.numVertices());
  const SkeletonMapConfig map = skeletonMap("bandai");
  for (const char* name : {"dataset-1_walk_normal_001", "dataset-1_walk_old_002",
                           "dataset-1_walk-back_happy_001", "dataset-1_run_normal_001"}) {
    SCOPED_TRACE(name);
    BvhClip clip = readBvh(kBandai + "/" + name + ".bvh");
    Retargeted r = retargetBvh(clip, map, m, {});
    const Posed p = pose(m, r.seq);
    double worst = 0;
    const double mean = meanBoneAngle(clip, map, p, r.seq.frames, &worst);
    // Rigid bones match exactly; the spine2 split of Bandai's single Spine bone bends the
    // spine1 -> spine3 line by a fraction of the chest rotation.
    EXPECT_LT(mean, 1.0);
    EXPECT_LT(worst, 8.0);
    const std::string n = name;
    const bool back = n.find("walk-back") != std::string::npos;
    const bool run = n.find("run") != std::string::npos;
    // Source speed (hips, horizontal) against the retargeted pelvis, with the scale.
    const auto s0 = sourceJointsWorld(clip, map, 0),
               s1 = sourceJointsWorld(clip, map, clip.frames - 1);
    const int hips = clip.find("Hips");
    const double src_speed = std::hypot(s1[hips].x() - s0[hips].x(), s1[hips].y() - s0[hips].y()) *
                             clip.fps() / (clip.frames - 1);
    const FootStats fs_ = footStats(p, r.seq.fps, ms);
    EXPECT_NEAR(fs_.pelvis_speed, src_speed * r.report.root_scale, 0.01 * src_speed);
    if (!run) {
      // Stance feet stay planted (the body moves over 1 m/s) and touch the floor.
      EXPECT_GT(fs_.pelvis_speed, 0.6);
      EXPECT_LT(fs_.stance_speed_median, 0.15);
      EXPECT_NEAR(fs_.stance_height_median, 0.0, 0.03);
    }
    // No mirroring: the left hip is on the body's left of the travel direction (walking
    // back: on the right of it), in nearly every frame.
    const Vec3 dir = (joint(p, r.seq.frames - 1, 0) - joint(p, 0, 0)).normalized();
    const Vec3 left = Vec3::UnitZ().cross(dir);
    int ok = 0;
    for (int64_t t = 0; t < r.seq.frames; ++t)
      ok += ((joint(p, t, 1) - joint(p, t, 2)).dot(left) > 0) != back;
    EXPECT_GT(ok, 0.95 * r.seq.frames);
    // Twist is consistent down the leg: the knees flex about their lateral (model x) axis,
    // as a hinge, which fails if a thigh twist were off.
    int bent = 0, hinge = 0;
    for (int64_t t = 0; t < r.seq.frames; ++t)
      for (int j : {4, 5}) {
        const float* aa = &r.seq.pose_body[t * 63 + (j - 1) * 3];
        const Vec3 v(aa[0], aa[1], aa[2]);
        if (v.norm() < 20 * M_PI / 180) continue;
        ++bent;
        hinge += std::abs(v.normalized().x()) > 0.9;
      }
    EXPECT_GT(bent, 10);
    EXPECT_GT(hinge, 0.9 * bent);
    // And the source's own _L joints are on that side too (the map is not mirrored).
    const Vec3 sl = s0[clip.find("UpperLeg_L")] - s0[clip.find("UpperLeg_R")];
    EXPECT_EQ(sl.dot(left) > 0, !back);
  }
}

TEST(RetargetBandai, ImportThenPrepareAndFitBetas) {
  REQUIRE_BANDAI();
  const std::string dir = test::scratchDir("bvh_import");
  ImportBvhOptions o;
  o.skeleton = "bandai";
  o.body.model_dir = test::smallBodyDir();
  o.retarget.gender = Gender::Male;
  o.retarget.fit_betas = true;
  o.retarget.fps = 40;
  o.inputs = {kBandai + "/dataset-1_walk_normal_001.bvh", kBandai + "/dataset-1_walk_sad_002.bvh"};
  o.output_dir = dir + "/amass/Bandai";
  ImportBvhReport rep = runImportBvh(o);
  ASSERT_EQ(rep.clips.size(), 2u);
  // Fitted shape: bone lengths closer to the source's than the mean body's (4.2 cm rms
  // for the small synthetic body, 2.7 cm fitted), and the root scale stays close to 1.
  RetargetOptions plain;
  const RetargetReport mean_body =
      retargetBvh(readBvh(o.inputs[0]), skeletonMap("bandai"),
                  BodyModel::load(test::smallBodyDir() + "/SMPLX_MALE.npz"), plain)
          .report;
  const RetargetReport& fitted = rep.clips[0].report;
  EXPECT_LT(fitted.bone_length_rms, 0.8 * mean_body.bone_length_rms);
  EXPECT_NEAR(fitted.root_scale, 1.0, 0.05);
  EXPECT_TRUE(fs::exists(dir + "/amass/Bandai/skeleton_map.yaml"));
  // The npz reads back through the AMASS reader at 40 fps, and prepare cuts primitives.
  AmassRead a = readAmass(rep.clips[0].output);
  ASSERT_EQ(a.status, AmassStatus::Ok) << a.message;
  EXPECT_EQ(a.seq.fps, 40);
  EXPECT_EQ(a.seq.gender, Gender::Male);
  EXPECT_EQ(a.seq.frames, rep.clips[0].report.frames);
  // 195 frames at 30 fps = 6.47 s -> 259 frames at 40 fps.
  EXPECT_EQ(a.seq.frames, 259);
  DataPrepareConfig pc;
  pc.body.model_dir = test::smallBodyDir();
  pc.markers = test::smallBodyDir() + "/markers_ssm2_67.json";
  pc.input_dir = dir + "/amass";
  pc.output_dir = dir + "/prepared";
  pc.splits = {{"train", {"Bandai"}}};
  PrepareReport pr = runDataPrepare(pc);
  ASSERT_EQ(pr.splits.size(), 1u);
  EXPECT_EQ(pr.splits[0].sequences, 2);
  EXPECT_TRUE(pr.splits[0].skipped.empty());
  EXPECT_GT(pr.splits[0].primitives, 40);
}

// The floor search on the lower-leg and foot vertices finds the full mesh's lowest point
// in every frame of walking, running and walking back (so the floor shift is the same).
TEST(RetargetBandai, FloorSearchOnFootVerticesMatchesFullMesh) {
  REQUIRE_BANDAI();
  const BodyModel& m = smallNeutral();
  const std::vector<int64_t> ids = floorVertexIds(m);
  EXPECT_GT(ids.size(), 20u);
  EXPECT_LT(ids.size(), static_cast<size_t>(m.numVertices() / 3));
  for (const char* name : {"dataset-1_walk_normal_001", "dataset-1_run_normal_001",
                           "dataset-1_walk-back_happy_001", "dataset-1_dash_old_001"}) {
    SCOPED_TRACE(name);
    RetargetOptions o;
    o.align_floor = false;
    const Retargeted r =
        retargetBvh(readBvh(kBandai + "/" + name + ".bvh"), skeletonMap("bandai"), m, o);
    const auto full = lowestVertexHeights(m, r.seq), feet = lowestVertexHeights(m, r.seq, ids);
    ASSERT_EQ(full.size(), feet.size());
    for (size_t t = 0; t < full.size(); ++t) ASSERT_NEAR(feet[t], full[t], 1e-6) << "frame " << t;
  }
}

// --betas-std: every clip gets its own shape, the same on a rerun; different seeds differ.
TEST(RetargetBandai, VariedBetasPerClipAreReproducible) {
  REQUIRE_BANDAI();
  const std::string dir = test::scratchDir("bvh_betas");
  ImportBvhOptions o;
  o.body.model_dir = test::smallBodyDir();
  o.retarget.gender = Gender::Female;
  o.betas_std = 1.0;
  o.seed = 7;
  o.inputs = {kBandai + "/dataset-1_walk_normal_001.bvh", kBandai + "/dataset-1_walk_sad_002.bvh"};
  o.output_dir = dir + "/a";
  const ImportBvhReport a = runImportBvh(o);
  o.output_dir = dir + "/b";
  const ImportBvhReport b = runImportBvh(o);
  o.seed = 8;
  o.output_dir = dir + "/c";
  const ImportBvhReport c = runImportBvh(o);
  ASSERT_EQ(a.clips.size(), 2u);
  const auto& b0 = a.clips[0].report.betas;
  EXPECT_EQ(b0, b.clips[0].report.betas);
  EXPECT_NE(b0, a.clips[1].report.betas);
  EXPECT_NE(b0, c.clips[0].report.betas);
  double ss = 0;
  for (float v : b0) ss += v * v;
  EXPECT_GT(ss, 0.5);  // 10 draws of N(0, 1): a sum of squares below 0.5 has p < 1e-4
  // The written sequence carries those betas, and its feet still meet the floor.
  AmassRead r = readAmass(a.clips[0].output);
  ASSERT_EQ(r.status, AmassStatus::Ok) << r.message;
  EXPECT_EQ(r.seq.betas, b0);
  const BodyModel f = BodyModel::load(test::smallBodyDir() + "/SMPLX_FEMALE.npz");
  auto low = lowestVertexHeights(f, r.seq);
  std::nth_element(low.begin(), low.begin() + low.size() / 10, low.end());
  EXPECT_NEAR(low[low.size() / 10], 0.0, 1e-4);
  o.retarget.fit_betas = true;
  EXPECT_THROW(runImportBvh(o), CheckError);
}

}  // namespace
}  // namespace gm
