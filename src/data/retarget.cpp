// BVH -> SMPL-X retargeting (method in retarget.h).
#include "data/retarget.h"

#include <ATen/ATen.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "body/body_model.h"
#include "core/error.h"
#include "core/rotation_eigen.h"
#include "data/resample.h"

namespace gm {

namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

constexpr int kJ = 22;
// SMPL-X parents of the 22 body joints.
constexpr int kParent[kJ] = {-1, 0, 0, 0, 1,  2,  3,  4,  5,  6,  7,
                             8,  9, 9, 9, 12, 13, 14, 16, 17, 18, 19};
// The child whose bone a joint's rotation aims (pelvis: up the spine; spine3: the neck).
constexpr int kMainChild[kJ] = {3,  4,  5,  6,  7,  8,  9,  10, 11, 12, -1,
                                -1, 15, 16, 17, -1, 18, 19, 20, 21, -1, -1};
constexpr double kMinBone = 0.01;  // [m] shorter source bones give no direction

const char* kBandai = R"(name: bandai
unit: 0.01
up_axis: y
skip_frames: 0
joints:
  pelvis: Hips
  left_hip: UpperLeg_L
  right_hip: UpperLeg_R
  spine1: Spine
  left_knee: LowerLeg_L
  right_knee: LowerLeg_R
  left_ankle: Foot_L
  right_ankle: Foot_R
  spine3: Chest
  left_foot: Toes_L
  right_foot: Toes_R
  neck: Neck
  left_collar: Shoulder_L
  right_collar: Shoulder_R
  head: Head
  left_shoulder: UpperArm_L
  right_shoulder: UpperArm_R
  left_elbow: LowerArm_L
  right_elbow: LowerArm_R
  left_wrist: Hand_L
  right_wrist: Hand_R
)";

// CMU cgspeed: ASF units (2.54/45 m), frame 0 is an added T-pose. LHipJoint/RHipJoint
// and Neck1 are not mapped: global-rotation transfer composes them automatically.
const char* kCmu = R"(name: cmu
unit: 0.056444
up_axis: y
skip_frames: 1
joints:
  pelvis: Hips
  left_hip: LeftUpLeg
  right_hip: RightUpLeg
  spine1: LowerBack
  left_knee: LeftLeg
  right_knee: RightLeg
  spine2: Spine
  left_ankle: LeftFoot
  right_ankle: RightFoot
  spine3: Spine1
  left_foot: LeftToeBase
  right_foot: RightToeBase
  neck: Neck
  left_collar: LeftShoulder
  right_collar: RightShoulder
  head: Head
  left_shoulder: LeftArm
  right_shoulder: RightArm
  left_elbow: LeftForeArm
  right_elbow: RightForeArm
  left_wrist: LeftHand
  right_wrist: RightHand
)";

// Source joint index per target joint (-1: unmapped), validated against the clip.
std::vector<int> resolveMap(const BvhClip& clip, const SkeletonMapConfig& map) {
  const auto& names = smplxBodyJointNames();
  std::vector<int> src(kJ, -1);
  for (const auto& [tgt, s] : map.joints) {
    auto it = std::find(names.begin(), names.end(), tgt);
    if (it == names.end())
      throw IoError("skeleton map '" + map.name + "': joints." + tgt +
                    ": not an SMPL-X body joint (expected one of pelvis, left_hip, ... "
                    "right_wrist)");
    const int si = clip.find(s);
    if (si < 0)
      throw IoError(clip.source + ": skeleton map '" + map.name + "' maps " + tgt + " to '" + s +
                    "', which is not a joint of this BVH file");
    for (int k = 0; k < kJ; ++k)
      if (src[k] == si)
        throw IoError("skeleton map '" + map.name + "': BVH joint '" + s + "' drives both " +
                      names[k] + " and " + tgt);
    src[it - names.begin()] = si;
  }
  for (int k : {0, 1, 2, 4, 5, 7, 8})
    if (src[k] < 0)
      throw IoError("skeleton map '" + map.name + "': joints." + names[k] +
                    " is required (pelvis, hips, knees and ankles drive the walk)");
  return src;
}

Mat3 axesToZUp(const SkeletonMapConfig& map) {
  // Y-up sources: R_x(+90 deg), (x, y, z) -> (x, -z, y).
  if (map.up_axis == "y") return Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX()).toRotationMatrix();
  return Mat3::Identity();
}

// The first joint along j's main chain whose source joint sits at least kMinBone away
// from j's (in the source rest pose), or -1.
int drivingChild(int j, const std::vector<int>& src, const std::vector<Vec3>& rest) {
  if (src[j] < 0) return -1;
  for (int c = kMainChild[j]; c >= 0; c = kMainChild[c])
    if (src[c] >= 0 && (rest[src[c]] - rest[src[j]]).norm() >= kMinBone) return c;
  return -1;
}

// Left/right pair that fixes the pelvis or chest frame: the first one with distinct sources.
std::pair<int, int> sidePair(int j, const std::vector<int>& src, const std::vector<Vec3>& rest) {
  static const std::vector<std::pair<int, int>> pelvis = {{1, 2}, {4, 5}, {7, 8}};
  static const std::vector<std::pair<int, int>> chest = {{13, 14}, {16, 17}, {18, 19}};
  const auto& cand = j == 0 ? pelvis : j == 9 ? chest : std::vector<std::pair<int, int>>{};
  for (auto [l, r] : cand)
    if (src[l] >= 0 && src[r] >= 0 && (rest[src[l]] - rest[src[r]]).norm() >= kMinBone)
      return {l, r};
  return {-1, -1};
}

// Orthonormal frame: e1 along a, e2 from b orthogonalised, e3 = e1 x e2 (columns).
Mat3 frame(const Vec3& a, const Vec3& b) {
  Mat3 F;
  Vec3 e1 = a.normalized();
  Vec3 e2 = (b - b.dot(e1) * e1).normalized();
  F.col(0) = e1;
  F.col(1) = e2;
  F.col(2) = e1.cross(e2);
  return F;
}

// Weighted mean rotation (Markley et al.): principal eigenvector of sum w q q^T.
Quat meanRotation(const Eigen::Matrix4d& M) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(M);
  Eigen::Vector4d v = es.eigenvectors().col(3);
  return Quat(v[0], v[1], v[2], v[3]).normalized();
}

Eigen::Vector4d quatVec(const Quat& q) {
  return {q.w(), q.x(), q.y(), q.z()};
}

// Rest joints of the target body for given betas, and d(joints)/d(beta_i) (exact:
// joints are linear in betas).
struct RestJoints {
  std::vector<Vec3> J;              // [22]
  std::vector<Eigen::MatrixXd> dJ;  // [22] of 3 x num_betas
};
RestJoints restJoints(const BodyModel& model, const std::vector<float>& betas) {
  const int nb = model.options().num_betas;
  at::Tensor B = at::zeros({nb + 1, nb}, at::kDouble);
  for (int i = 0; i < nb; ++i) B[i + 1][i] = 1.0;
  B.select(0, 0).copy_(at::tensor(betas, at::kFloat).to(at::kDouble));
  for (int i = 0; i < nb; ++i) B[i + 1].add_(B[0]);
  at::Tensor J = model.restJoints(BodyShape{B.to(model.options().dtype), {}}).to(at::kDouble);
  auto a = J.accessor<double, 3>();
  RestJoints r;
  r.J.resize(kJ);
  r.dJ.assign(kJ, Eigen::MatrixXd(3, nb));
  for (int j = 0; j < kJ; ++j) {
    r.J[j] = Vec3(a[0][j][0], a[0][j][1], a[0][j][2]);
    for (int i = 0; i < nb; ++i)
      for (int k = 0; k < 3; ++k) r.dJ[j](k, i) = a[i + 1][j][k] - a[0][j][k];
  }
  return r;
}

struct LengthPair {
  int a, b;       // target joints
  double source;  // [m] source rest length
};

// Gauss-Newton on the bone lengths with a small ridge towards the mean shape.
std::vector<float> fitBetas(const BodyModel& model, const std::vector<LengthPair>& pairs) {
  const int nb = model.options().num_betas;
  std::vector<float> beta(nb, 0.f);
  const double ridge = 1e-4;  // [m^2 per beta^2]: a 1 cm error buys one unit of beta
  for (int it = 0; it < 15; ++it) {
    RestJoints r = restJoints(model, beta);
    Eigen::MatrixXd H = ridge * Eigen::MatrixXd::Identity(nb, nb);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(nb);
    for (int i = 0; i < nb; ++i) g[i] = ridge * beta[i];
    for (const auto& p : pairs) {
      Vec3 v = r.J[p.b] - r.J[p.a];
      const double len = v.norm();
      Eigen::RowVectorXd Jrow = (v / len).transpose() * (r.dJ[p.b] - r.dJ[p.a]);
      H += Jrow.transpose() * Jrow;
      g += Jrow.transpose() * (len - p.source);
    }
    Eigen::VectorXd step = H.ldlt().solve(-g);
    for (int i = 0; i < nb; ++i)
      beta[i] = static_cast<float>(std::clamp(beta[i] + step[i], -3.0, 3.0));
    if (step.norm() < 1e-5) break;
  }
  return beta;
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  const double f = pos - i;
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

}  // namespace

std::vector<int64_t> floorVertexIds(const BodyModel& model) {
  // SMPL-X joints: 4/5 knees, 7/8 ankles, 10/11 feet.
  const at::Tensor w = model.skinningWeights().to(at::kDouble);
  at::Tensor low = w.index_select(1, at::tensor(std::vector<int64_t>{4, 5, 7, 8, 10, 11})).sum(1);
  at::Tensor ids = (low >= 0.5).nonzero().squeeze(1).contiguous();
  return {ids.data_ptr<int64_t>(), ids.data_ptr<int64_t>() + ids.numel()};
}

std::vector<double> lowestVertexHeights(const BodyModel& model, const MotionSequence& s,
                                        const std::vector<int64_t>& ids) {
  const int64_t T = s.frames, chunk = 128;
  const auto dt = model.options().dtype;
  at::Tensor betas = at::tensor(s.betas, at::kFloat).to(dt).view({1, -1});
  at::Tensor tr = at::tensor(s.transl, at::kFloat).to(dt).view({T, 3});
  at::Tensor ro = at::tensor(s.root_orient, at::kFloat).to(dt).view({T, 3});
  at::Tensor pb = at::tensor(s.pose_body, at::kFloat).to(dt).view({T, 63});
  const BodyShape shape{betas, {}};
  ShapeCache cache;
  if (!ids.empty()) cache = model.prepare(shape, ids);
  std::vector<double> out;
  for (int64_t t0 = 0; t0 < T; t0 += chunk) {
    const int64_t n = std::min(chunk, T - t0);
    BodyPose p;
    p.transl = tr.narrow(0, t0, n);
    p.global_orient = ro.narrow(0, t0, n);
    p.body_pose = pb.narrow(0, t0, n);
    const BodyOutput o = ids.empty() ? model.forward(shape, p) : model.forwardSelected(cache, p);
    at::Tensor m = std::get<0>(o.vertices.select(2, 2).min(1)).to(at::kDouble).contiguous();
    out.insert(out.end(), m.data_ptr<double>(), m.data_ptr<double>() + n);
  }
  return out;
}

const std::vector<std::string>& smplxBodyJointNames() {
  static const std::vector<std::string> n = {
      "pelvis",     "left_hip",    "right_hip",    "spine1",     "left_knee",     "right_knee",
      "spine2",     "left_ankle",  "right_ankle",  "spine3",     "left_foot",     "right_foot",
      "neck",       "left_collar", "right_collar", "head",       "left_shoulder", "right_shoulder",
      "left_elbow", "right_elbow", "left_wrist",   "right_wrist"};
  return n;
}

SkeletonMapConfig skeletonMap(const std::string& name_or_file) {
  if (name_or_file == "bandai") return loadSkeletonMapConfigText(kBandai, "built-in map bandai");
  if (name_or_file == "cmu") return loadSkeletonMapConfigText(kCmu, "built-in map cmu");
  if (!std::filesystem::exists(name_or_file))
    throw ConfigError("--skeleton '" + name_or_file +
                      "': expected bandai, cmu or a skeleton map YAML file (not found)");
  SkeletonMapConfig m = loadSkeletonMapConfig(name_or_file);
  if (m.name.empty()) m.name = std::filesystem::path(name_or_file).stem().string();
  return m;
}

std::vector<Eigen::Vector3d> sourceJointsWorld(const BvhClip& clip, const SkeletonMapConfig& map,
                                               int64_t frame) {
  BvhPose pose;
  bvhForward(clip, frame, pose);
  const Mat3 W = axesToZUp(map);
  std::vector<Vec3> out(pose.pos.size());
  for (size_t i = 0; i < out.size(); ++i) out[i] = W * pose.pos[i] * map.unit;
  return out;
}

std::vector<MappedBone> mappedBones(const BvhClip& clip, const SkeletonMapConfig& map) {
  const std::vector<int> src = resolveMap(clip, map);
  BvhPose rest;
  bvhRestPose(clip, rest);
  for (auto& p : rest.pos) p *= map.unit;
  std::vector<MappedBone> bones;
  for (int j = 0; j < kJ; ++j) {
    const int c = drivingChild(j, src, rest.pos);
    if (c >= 0) bones.push_back({j, c, src[j], src[c]});
  }
  return bones;
}

namespace {

// Target global rotations per frame [T*kJ], joint by joint (parents first): a mapped
// joint's is its source's times one constant offset, the rotation mean over the clip of the
// swing that aims its rest bone at the source bone (pelvis and spine3: the frame of the bone
// and the hip or shoulder line); unmapped joints follow their parent, or between two
// mapped ones (Bandai spine2) take half the bend. Gs, Ps: source world rotations and
// positions [T*S].
std::vector<Mat3> targetRotations(const std::vector<int>& src, const std::vector<int>& child,
                                  const std::vector<Vec3>& rest_pos, const std::vector<Vec3>& Jt,
                                  const std::vector<Mat3>& Gs, const std::vector<Vec3>& Ps,
                                  int64_t T) {
  const int64_t S = static_cast<int64_t>(Gs.size()) / T;
  std::vector<Mat3> Gt(T * kJ, Mat3::Identity());
  std::vector<Mat3> C(kJ, Mat3::Identity());
  for (int j = 0; j < kJ; ++j) {
    const int p = kParent[j];
    if (src[j] < 0) {
      for (int64_t t = 0; t < T; ++t) Gt[t * kJ + j] = p >= 0 ? Gt[t * kJ + p] : Mat3::Identity();
      continue;
    }
    const int c = child[j];
    const auto [l, r] = sidePair(j, src, rest_pos);
    if (c < 0) {
      // An end joint (no bone to aim): its frame relates to its source like its parent's.
      int a = p;
      while (a >= 0 && src[a] < 0) a = kParent[a];
      C[j] = a >= 0 ? C[a] : Mat3::Identity();
    } else {
      Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
      const Vec3 a_rest = Jt[c] - Jt[j];
      const bool two = l >= 0 && (j == 0 || j == 9);
      const Mat3 Ft = two ? frame(a_rest, Jt[l] - Jt[r]) : Mat3::Identity();
      for (int64_t t = 0; t < T; ++t) {
        const Vec3 a_obs = Ps[t * S + src[c]] - Ps[t * S + src[j]];
        if (a_obs.norm() < 1e-9) continue;
        Mat3 Gik;
        double w = 1;
        if (two) {
          Gik = frame(a_obs, Ps[t * S + src[l]] - Ps[t * S + src[r]]) * Ft.transpose();
        } else {
          const Mat3 Gp = p >= 0 ? Gt[t * kJ + p] : Mat3::Identity();
          const Vec3 cur = Gp * a_rest;
          Gik = Quat::FromTwoVectors(cur, a_obs).toRotationMatrix() * Gp;
          // Swings near 180 degrees have no defined axis: weight them down.
          const double cosang = cur.normalized().dot(a_obs.normalized());
          w = 0.25 * (1 + cosang) * (1 + cosang);
        }
        const Quat q(Gs[t * S + src[j]].transpose() * Gik);
        const Eigen::Vector4d v = quatVec(q.normalized());
        M += w * v * v.transpose();
      }
      C[j] = meanRotation(M).toRotationMatrix();
    }
    for (int64_t t = 0; t < T; ++t) Gt[t * kJ + j] = Gs[t * S + src[j]] * C[j];
  }
  // Unmapped joints between mapped ones (Bandai spine2) take half the bend.
  for (int j = 0; j < kJ; ++j) {
    const int d = kMainChild[j];
    if (src[j] >= 0 || kParent[j] < 0 || d < 0 || src[d] < 0) continue;
    for (int64_t t = 0; t < T; ++t) {
      const Quat qp(Gt[t * kJ + kParent[j]]), qd(Gt[t * kJ + d]);
      Gt[t * kJ + j] = qp.slerp(0.5, qd).toRotationMatrix();
    }
  }
  return Gt;
}

}  // namespace

Retargeted retargetBvh(const BvhClip& clip, const SkeletonMapConfig& map, const BodyModel& model,
                       const RetargetOptions& opts) {
  const std::vector<int> src = resolveMap(clip, map);
  const int64_t T = clip.frames - map.skip_frames;
  if (T < 2)
    throw IoError(clip.source + ": " + std::to_string(clip.frames) + " frames, skip_frames " +
                  std::to_string(map.skip_frames) + ": expected at least 2 frames to retarget");
  const Mat3 W = axesToZUp(map);
  const int S = static_cast<int>(clip.joints.size());

  // Source rest geometry (metres) and per-frame world rotations / positions.
  BvhPose rest;
  bvhRestPose(clip, rest);
  for (auto& p : rest.pos) p *= map.unit;
  std::vector<Mat3> Gs(T * S);
  std::vector<Vec3> Ps(T * S);
  {
    BvhPose p;
    for (int64_t t = 0; t < T; ++t) {
      bvhForward(clip, t + map.skip_frames, p);
      for (int s = 0; s < S; ++s) {
        Gs[t * S + s] = W * p.rot[s];
        Ps[t * S + s] = W * p.pos[s] * map.unit;
      }
    }
  }
  std::vector<int> child(kJ);
  for (int j = 0; j < kJ; ++j) child[j] = drivingChild(j, src, rest.pos);

  Retargeted out;
  RetargetReport& rep = out.report;
  rep.source_frames = T;
  rep.source_fps = clip.fps();

  // Target shape: zero betas, the given ones, or fitted to the source bone lengths.
  std::vector<float> betas(model.options().num_betas, 0.f);
  if (!opts.betas.empty()) {
    if (static_cast<int>(opts.betas.size()) > model.options().num_betas)
      throw CheckError("retarget: " + std::to_string(opts.betas.size()) +
                       " betas given, the body model uses " +
                       std::to_string(model.options().num_betas));
    std::copy(opts.betas.begin(), opts.betas.end(), betas.begin());
  }
  std::vector<LengthPair> pairs;
  for (int j = 0; j < kJ; ++j)
    if (child[j] >= 0)
      pairs.push_back({j, child[j], (rest.pos[src[child[j]]] - rest.pos[src[j]]).norm()});
  for (auto [a, b] : std::vector<std::pair<int, int>>{{0, 1}, {0, 2}, {9, 13}, {9, 14}})
    if (src[a] >= 0 && src[b] >= 0) {
      const double d = (rest.pos[src[b]] - rest.pos[src[a]]).norm();
      if (d >= kMinBone) pairs.push_back({a, b, d});
    }
  if (opts.fit_betas) betas = fitBetas(model, pairs);
  const RestJoints rj = restJoints(model, betas);
  const std::vector<Vec3>& Jt = rj.J;

  auto leg = [&](const std::vector<Vec3>& P, int h, int k, int a) {
    return (P[k] - P[h]).norm() + (P[a] - P[k]).norm();
  };
  rep.target_leg = 0.5 * (leg(Jt, 1, 4, 7) + leg(Jt, 2, 5, 8));
  rep.source_leg =
      0.5 * (leg(rest.pos, src[1], src[4], src[7]) + leg(rest.pos, src[2], src[5], src[8]));
  if (rep.source_leg < 0.05)
    throw IoError(clip.source + ": source legs " + std::to_string(rep.source_leg) +
                  " m long after unit " + std::to_string(map.unit) +
                  ": expected a skeleton with legs (check the map's unit)");
  rep.root_scale = rep.target_leg / rep.source_leg;
  double sq = 0;
  for (const auto& p : pairs) {
    const double e = (Jt[p.b] - Jt[p.a]).norm() - rep.root_scale * p.source;
    sq += e * e;
  }
  rep.bone_length_rms = std::sqrt(sq / std::max<size_t>(1, pairs.size()));

  const std::vector<Mat3> Gt = targetRotations(src, child, rest.pos, Jt, Gs, Ps, T);

  // Sequence: root orientation, local body rotations, pelvis translation.
  MotionSequence& seq = out.seq;
  seq.source = clip.source;
  seq.gender = opts.gender;
  seq.betas = betas;
  seq.fps = clip.fps();
  seq.frames = T;
  seq.transl.resize(T * 3);
  seq.root_orient.resize(T * 3);
  seq.pose_body.resize(T * 63);
  std::vector<Vec3> Pt(kJ);
  double angle_sum = 0;
  int64_t angle_n = 0;
  for (int64_t t = 0; t < T; ++t) {
    const Mat3* G = &Gt[t * kJ];
    const Vec3 pelvis = rep.root_scale * Ps[t * S + src[0]];
    const Vec3 tr = pelvis - Jt[0];
    const Vec3 ro = rotationToAa(G[0]);
    for (int k = 0; k < 3; ++k) {
      seq.transl[t * 3 + k] = static_cast<float>(tr[k]);
      seq.root_orient[t * 3 + k] = static_cast<float>(ro[k]);
    }
    for (int j = 1; j < kJ; ++j) {
      const Vec3 aa = rotationToAa(G[kParent[j]].transpose() * G[j]);
      for (int k = 0; k < 3; ++k)
        seq.pose_body[t * 63 + (j - 1) * 3 + k] = static_cast<float>(aa[k]);
    }
    // Bone directions of the posed target against the source.
    Pt[0] = pelvis;
    for (int j = 1; j < kJ; ++j) Pt[j] = Pt[kParent[j]] + G[kParent[j]] * (Jt[j] - Jt[kParent[j]]);
    for (int j = 0; j < kJ; ++j) {
      if (child[j] < 0) continue;
      const Vec3 a = Pt[child[j]] - Pt[j];
      const Vec3 b = Ps[t * S + src[child[j]]] - Ps[t * S + src[j]];
      const double ang = std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI;
      angle_sum += ang;
      ++angle_n;
      rep.bone_angle_max = std::max(rep.bone_angle_max, ang);
    }
  }
  rep.bone_angle_mean = angle_n ? angle_sum / angle_n : 0;
  rep.betas = betas;

  if (opts.align_floor) {
    // The 10th percentile of the per-frame lowest vertex: stance frames dominate walking
    // and running, and a few frames of toe penetration or flight do not move the floor.
    // Only the lower-leg and foot vertices are searched: the full mesh gives the same
    // floor for locomotion (checked in test_bvh) at a fraction of the cost.
    rep.floor_shift = -percentile(lowestVertexHeights(model, seq, floorVertexIds(model)), 0.10);
    for (int64_t t = 0; t < T; ++t) seq.transl[t * 3 + 2] += static_cast<float>(rep.floor_shift);
  }
  if (opts.fps > 0 && std::abs(opts.fps - seq.fps) > 1e-9) seq = resampleMotion(seq, opts.fps);
  rep.frames = seq.frames;
  rep.fps = seq.fps;
  return out;
}

}  // namespace gm
