#include "data/procedural.h"

#include <ATen/ATen.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.h"
#include "core/layout.h"
#include "core/rotation_eigen.h"

namespace gm {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

Matrix3d rotX(double a) {
  return Eigen::AngleAxisd(a, Vector3d::UnitX()).toRotationMatrix();
}
Matrix3d rotY(double a) {
  return Eigen::AngleAxisd(a, Vector3d::UnitY()).toRotationMatrix();
}
Matrix3d rotZ(double a) {
  return Eigen::AngleAxisd(a, Vector3d::UnitZ()).toRotationMatrix();
}

// Rotation taking the orthonormal frame (a_r, b_r) to (a_w, b_w).
Matrix3d frameRotation(const Vector3d& ar, const Vector3d& br_in, const Vector3d& aw,
                       const Vector3d& bw_in) {
  auto frame = [](const Vector3d& a, const Vector3d& b_in) {
    Vector3d an = a.normalized();
    Vector3d b = (b_in - b_in.dot(an) * an).normalized();
    Matrix3d F;
    F.col(0) = an;
    F.col(1) = b;
    F.col(2) = an.cross(b);
    return F;
  };
  return frame(aw, bw_in) * frame(ar, br_in).transpose();
}

double smoothstep(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3 - 2 * s);
}

// Exponential smoothing forwards then backwards (zero phase), time constant tau [s].
void smooth(std::vector<double>& v, double tau, double dt) {
  const double a = 1 - std::exp(-dt / tau);
  for (size_t i = 1; i < v.size(); ++i) v[i] = v[i - 1] + a * (v[i] - v[i - 1]);
  for (size_t i = v.size() - 1; i-- > 0;) v[i] = v[i + 1] + a * (v[i] - v[i + 1]);
}

// SMPL-X joint indices.
constexpr int kPelvis = 0, kHip[2] = {1, 2}, kKnee[2] = {4, 5}, kAnkle[2] = {7, 8},
              kSpine[3] = {3, 6, 9}, kNeck = 12, kHead = 15, kShoulder[2] = {16, 17},
              kElbow[2] = {18, 19};

struct Foot {
  Vector2d pos;    // planted ankle position on the floor (xy)
  double yaw = 0;  // facing of the foot
};

struct Swing {
  int foot;
  double t0, t1;  // lift-off and landing
  Foot from, to;
  double lift;
};

// The shaped body's measurements the gait needs (model space: Y up, +Z forward, +X left).
struct Measures {
  std::array<Vector3d, 55> J;   // rest joints, copied out once: the per-frame IK reads them often
  double ankle_h = 0;           // ankle above the sole
  double L1[2], L2[2], leg[2];  // thigh, shank, leg lengths (left, right)
  double stand_h = 0;           // pelvis height, straight legs
  double half_width = 0;        // half the distance between the ankles
  double meanLeg() const { return 0.5 * (leg[0] + leg[1]); }
};

Measures measure(const BodyModel& model, const at::Tensor& betas) {
  Measures m;
  auto Jt = model.restJoints({betas, {}})[0].to(at::kDouble).contiguous();
  const double* jp = Jt.data_ptr<double>();
  for (int j = 0; j < 55; ++j) m.J[j] = Vector3d(jp[3 * j], jp[3 * j + 1], jp[3 * j + 2]);
  BodyPose zero;
  zero.body_pose = at::zeros({1, 63});
  const double sole_y =
      model.forward({betas, {}}, zero).vertices[0].select(1, 1).min().item<double>();
  m.ankle_h = 0.5 * (m.J[kAnkle[0]].y() + m.J[kAnkle[1]].y()) - sole_y;
  for (int s = 0; s < 2; ++s) {
    m.L1[s] = (m.J[kKnee[s]] - m.J[kHip[s]]).norm();
    m.L2[s] = (m.J[kAnkle[s]] - m.J[kKnee[s]]).norm();
    m.leg[s] = m.L1[s] + m.L2[s];
  }
  m.stand_h = m.J[kPelvis].y() - sole_y;
  m.half_width = 0.5 * (m.J[kAnkle[0]].x() - m.J[kAnkle[1]].x());
  return m;
}

// Body-frame velocity targets per frame (forward, left [m/s], yaw rate [rad/s]) from random
// segments (stand, walk, turn, backward, sideways), smoothed; their descriptions in
// `segments`.
struct Velocities {
  std::vector<double> vf, vl, w;
};

Velocities planVelocities(const LocomotionOptions& o, double dt, int64_t T, double mean_leg,
                          std::mt19937_64& rng, std::vector<std::string>& segments) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto uni = [&](double a, double b) { return a + (b - a) * U(rng); };
  Velocities v;
  std::vector<double>&vf = v.vf, &vl = v.vl, &w = v.w;
  vf.assign(T, 0);
  vl.assign(T, 0);
  w.assign(T, 0);
  double t = 0;
  bool first = true;
  while (t < o.duration) {
    double len, f = 0, l = 0, om = 0;
    std::string name;
    const double r = first ? 0.0 : U(rng);
    if (r < 0.12) {
      name = "stand";
      len = uni(1.0, 2.5);
    } else if (r < 0.6) {
      // Shorter legs walk slower at the same effort (dynamic similarity): scale by leg length.
      const double leg_scale = std::clamp(mean_leg / 0.8, 0.75, 1.1);
      f = std::clamp(uni(o.speed_min, o.speed_max) * leg_scale, o.speed_min, o.speed_max);
      om = U(rng) < 0.4 ? 0.0 : uni(-0.6, 0.6);
      name = "walk";
      len = uni(2.0, 4.5);
    } else if (r < 0.74) {
      om = (U(rng) < 0.5 ? -1 : 1) * uni(0.9, 1.6);
      name = "turn";
      len = uni(1.0, 2.2);
    } else if (r < 0.87) {
      f = -uni(0.3, 0.7);
      om = uni(-0.2, 0.2);
      name = "backward";
      len = uni(1.5, 3.0);
    } else {
      l = (U(rng) < 0.5 ? -1 : 1) * uni(0.2, 0.5);
      name = "sideways";
      len = uni(1.5, 3.0);
    }
    first = false;
    char buf[128];
    std::snprintf(buf, sizeof(buf), "%s %.2f m/s fwd, %.2f m/s left, %.2f rad/s, %.1f s",
                  name.c_str(), f, l, om, len);
    segments.push_back(buf);
    for (int64_t i = static_cast<int64_t>(t / dt); i < T && i * dt < t + len; ++i) {
      vf[i] = f;
      vl[i] = l;
      w[i] = om;
    }
    t += len;
  }
  smooth(vf, 0.35, dt);
  smooth(vl, 0.35, dt);
  smooth(w, 0.3, dt);
  return v;
}

// The root's path on the floor and its yaw per frame, and the foot targets beside it.
struct RootPath {
  std::vector<Vector2d> path;
  std::vector<double> yaw;
  double dt = 0, half_width = 0;
  int64_t at(double tt) const {
    return std::clamp<int64_t>(std::lround(tt / dt), 0, static_cast<int64_t>(path.size()) - 1);
  }
  Foot target(int foot, double tt) const {
    const int64_t i = at(tt);
    Vector2d left(-std::sin(yaw[i]), std::cos(yaw[i]));
    return Foot{path[i] + (foot == 0 ? 1.0 : -1.0) * half_width * left, yaw[i]};
  }
};

RootPath integratePath(const Velocities& v, double yaw0, double dt, double half_width) {
  const int64_t T = static_cast<int64_t>(v.vf.size());
  RootPath r;
  r.dt = dt;
  r.half_width = half_width;
  std::vector<Vector2d>& path = r.path;
  std::vector<double>& yaw = r.yaw;
  const std::vector<double>&vf = v.vf, &vl = v.vl, &w = v.w;
  path.resize(T);
  yaw.resize(T);
  yaw[0] = yaw0;
  path[0] = Vector2d::Zero();
  for (int64_t i = 1; i < T; ++i) {
    yaw[i] = yaw[i - 1] + w[i - 1] * dt;
    Vector2d fwd(std::cos(yaw[i - 1]), std::sin(yaw[i - 1])), left(-fwd.y(), fwd.x());
    path[i] = path[i - 1] + (vf[i - 1] * fwd + vl[i - 1] * left) * dt;
  }
  return r;
}

// Footsteps along the path: cadence from speed, alternating feet while moving, a step of
// the farther foot when standing needs one; steps within reach of the stance foot.
std::vector<Swing> planFootsteps(const RootPath& root, const Velocities& v, const Measures& m,
                                 double cadence_scale, double lift_scale, double duration) {
  const double dt = root.dt;
  const std::vector<double>&vf = v.vf, &vl = v.vl, &w = v.w;
  const double* leg = m.leg;
  auto at_time = [&](double tt) { return root.at(tt); };
  auto target = [&](int foot, double tt) { return root.target(foot, tt); };
  Foot feet[2] = {target(0, 0), target(1, 0)};
  std::vector<Swing> swings;
  int last = -1;
  for (double ts = 0.3; ts < duration;) {
    const int64_t i = at_time(ts);
    const double speed = std::hypot(vf[i], vl[i]);
    // Cadence rises with speed; steps stay under ~0.75 leg lengths, since flat feet (no
    // heel strike or toe-off) make longer steps drop the pelvis too far.
    const double leg_len = 0.5 * (leg[0] + leg[1]);
    const double Ts = 1.0 / std::max((1.5 + 0.4 * speed) * cadence_scale, speed / (0.75 * leg_len));
    const double Tsw = 0.8 * Ts, t_ref = ts + Tsw + 0.4 * Ts;
    auto need = [&](int s) {
      Foot tg = target(s, t_ref);
      double d = (tg.pos - feet[s].pos).norm();
      double dy = std::abs(std::remainder(tg.yaw - feet[s].yaw, 2 * M_PI));
      return d + 0.1 * dy;
    };
    const bool moving = speed > 0.05 || std::abs(w[i]) > 0.15;
    int s = -1;
    if (moving && last >= 0)
      s = 1 - last;
    else if (std::max(need(0), need(1)) > 0.03)
      s = need(0) >= need(1) ? 0 : 1;
    if (s < 0) {
      ts += dt;
      last = -1;
      continue;
    }
    Foot to = target(s, t_ref);
    // Keep the step within reach of the stance foot (no splits at high curvature).
    Vector2d d = to.pos - feet[1 - s].pos;
    const double max_span = 1.0 * leg[s];
    if (d.norm() > max_span) to.pos = feet[1 - s].pos + d * (max_span / d.norm());
    swings.push_back({s, ts, ts + Tsw, feet[s], to, lift_scale * (0.05 + 0.025 * speed)});
    feet[s] = to;
    last = s;
    ts += Ts;
  }
  return swings;
}

// Per-frame ankle positions and foot yaws (planted, or swinging on a smooth arc), the
// stance flags of `out`, and the sideways weight shift over the stance foot.
struct FeetTrack {
  std::vector<Vector3d> ankle[2];
  std::vector<double> foot_yaw[2];
  std::vector<double> shift;
};

FeetTrack trackFeet(const RootPath& root, const std::vector<Swing>& swings, double ankle_h,
                    Locomotion& out) {
  const int64_t T = static_cast<int64_t>(root.path.size());
  const double dt = root.dt;
  auto target = [&](int foot, double tt) { return root.target(foot, tt); };
  FeetTrack f;
  std::vector<Vector3d>* ankle = f.ankle;
  std::vector<double>* foot_yaw = f.foot_yaw;
  std::vector<double>& shift = f.shift;
  out.stance_left.assign(T, 1);
  out.stance_right.assign(T, 1);
  shift.assign(T, 0.0);
  for (int s = 0; s < 2; ++s) {
    ankle[s].resize(T);
    foot_yaw[s].resize(T);
    Foot cur = target(s, 0);
    size_t k = 0;
    std::vector<const Swing*> mine;
    for (const auto& sw : swings)
      if (sw.foot == s) mine.push_back(&sw);
    for (int64_t i = 0; i < T; ++i) {
      const double ti = i * dt;
      while (k < mine.size() && ti >= mine[k]->t1) cur = mine[k++]->to;
      Vector3d a(cur.pos.x(), cur.pos.y(), ankle_h);
      double y = cur.yaw;
      if (k < mine.size() && ti > mine[k]->t0) {  // swinging
        const Swing& sw = *mine[k];
        const double u = (ti - sw.t0) / (sw.t1 - sw.t0), e = smoothstep(u);
        Vector2d p = sw.from.pos + e * (sw.to.pos - sw.from.pos);
        a = Vector3d(p.x(), p.y(), ankle_h + sw.lift * 16 * u * u * (1 - u) * (1 - u));
        y = sw.from.yaw + e * std::remainder(sw.to.yaw - sw.from.yaw, 2 * M_PI);
        (s == 0 ? out.stance_left : out.stance_right)[i] = 0;
        shift[i] += (s == 0 ? -1.0 : 1.0) * 0.025;  // weight over the other (stance) foot
      }
      ankle[s][i] = a;
      foot_yaw[s][i] = y;
    }
  }
  for (int64_t i = 0; i < T; ++i)  // slow weight shifts while standing
    if (out.stance_left[i] && out.stance_right[i]) shift[i] += 0.02 * std::sin(i * dt * 1.6);
  smooth(shift, 0.12, dt);
  return f;
}

// The pelvis per frame: between its path and the feet, shifted over the stance foot, turned
// with the path (and a little with the stride), as high as both legs reach (smoothed, never
// above the reach).
struct PelvisTrack {
  std::vector<Matrix3d> Rp;
  std::vector<Vector3d> P;  // z: the height
};

PelvisTrack trackPelvis(const RootPath& root, const FeetTrack& feet, const Measures& m) {
  const int64_t T = static_cast<int64_t>(root.path.size());
  const double dt = root.dt;
  const std::vector<Vector2d>& path = root.path;
  const std::vector<double>& yaw = root.yaw;
  const std::vector<Vector3d>* ankle = feet.ankle;
  const std::vector<double>& shift = feet.shift;
  const double* leg = m.leg;
  const double stand_h = m.stand_h;
  auto J = [&](int j) -> const Vector3d& { return m.J[j]; };
  PelvisTrack pt;
  std::vector<Matrix3d>& Rp = pt.Rp;
  std::vector<Vector3d>& P = pt.P;
  Matrix3d base;  // model (left, up, forward) -> world (y, z, x) at yaw 0
  base.col(0) = Vector3d::UnitY();
  base.col(1) = Vector3d::UnitZ();
  base.col(2) = Vector3d::UnitX();
  Rp.resize(T);
  P.resize(T);
  std::vector<double> hz(T);
  for (int64_t i = 0; i < T; ++i) {
    Vector2d mid = 0.5 * (ankle[0][i].head<2>() + ankle[1][i].head<2>());
    Vector2d pos = 0.5 * (path[i] + mid);  // pelvis between its path and the feet
    double sway_yaw = 0.0;
    {
      Vector2d fwd(std::cos(yaw[i]), std::sin(yaw[i]));
      sway_yaw = 0.4 * (ankle[1][i].head<2>() - ankle[0][i].head<2>()).dot(fwd) * 0.3;
    }
    Rp[i] = rotZ(yaw[i] + sway_yaw) * base;
    Vector2d left(-std::sin(yaw[i]), std::cos(yaw[i]));
    pos += shift[i] * left;
    P[i] = Vector3d(pos.x(), pos.y(), 0);
    double h = 0.985 * stand_h;
    for (int s = 0; s < 2; ++s) {
      Vector3d off = Rp[i] * (J(kHip[s]) - J(kPelvis));
      Vector2d dxy = pos + off.head<2>() - ankle[s][i].head<2>();
      double reach = 0.995 * leg[s];
      double dz2 = reach * reach - dxy.squaredNorm();
      double zmax = ankle[s][i].z() - off.z() + (dz2 > 0 ? std::sqrt(dz2) : 0.0);
      h = std::min(h, zmax);
    }
    hz[i] = h;
  }
  std::vector<double> hs = hz;
  for (int pass = 0; pass < 2; ++pass) {
    smooth(hs, 0.05, dt);
    for (int64_t i = 0; i < T; ++i) hs[i] = std::min(hs[i], hz[i]);
  }
  for (int64_t i = 0; i < T; ++i) P[i].z() = hs[i];
  return pt;
}

// The SMPL-X parameters per frame: root from the pelvis, legs by two-bone IK to the ankles
// (knees toward the foot's facing), feet flat, a forward lean with speed, arms swinging
// against the legs; the lowest pelvis and the longest leg extension in `out`.
void poseFrames(const Measures& m, const Velocities& v, const RootPath& root, const FeetTrack& feet,
                const PelvisTrack& pelvis, Locomotion& out) {
  const int64_t T = static_cast<int64_t>(root.path.size());
  const double dt = root.dt;
  const std::vector<double>&vf = v.vf, &vl = v.vl;
  const std::vector<double>& yaw = root.yaw;
  const std::vector<Vector3d>* ankle = feet.ankle;
  const std::vector<double>* foot_yaw = feet.foot_yaw;
  const std::vector<Matrix3d>& Rp = pelvis.Rp;
  const std::vector<Vector3d>& P = pelvis.P;
  const double *L1 = m.L1, *L2 = m.L2, *leg = m.leg;
  const double stand_h = m.stand_h;
  auto J = [&](int j) -> const Vector3d& { return m.J[j]; };
  MotionSequence& seq = out.seq;
  seq.transl.resize(T * 3);
  seq.root_orient.resize(T * 3);
  seq.pose_body.assign(T * 63, 0.f);
  auto setLocal = [&](int64_t i, int joint, const Matrix3d& R) {
    Vector3d a = rotationToAa(R);
    for (int k = 0; k < 3; ++k)
      seq.pose_body[i * 63 + 3 * (joint - 1) + k] = static_cast<float>(a[k]);
  };
  const Vector3d model_fwd = Vector3d::UnitZ();
  for (int64_t i = 0; i < T; ++i) {
    if (P[i].z() / stand_h < out.min_pelvis_ratio) {
      out.min_pelvis_ratio = P[i].z() / stand_h;
      out.min_pelvis_time = i * dt;
    }
  }
  for (int64_t i = 0; i < T; ++i) {
    const Matrix3d& R0 = Rp[i];
    Vector3d transl = P[i] - J(kPelvis);
    Vector3d ra = rotationToAa(R0);
    for (int k = 0; k < 3; ++k) {
      seq.transl[i * 3 + k] = static_cast<float>(transl[k]);
      seq.root_orient[i * 3 + k] = static_cast<float>(ra[k]);
    }
    const double speed = std::hypot(vf[i], vl[i]);
    for (int s = 0; s < 2; ++s) {
      Vector3d hip = P[i] + R0 * (J(kHip[s]) - J(kPelvis));
      Vector3d a = ankle[s][i];
      Vector3d fwd(std::cos(foot_yaw[s][i]), std::sin(foot_yaw[s][i]), 0);
      Vector3d d = a - hip;
      double dist = std::clamp(d.norm(), std::abs(L1[s] - L2[s]) + 1e-4, leg[s] * 0.9999);
      out.max_leg_extension = std::max(out.max_leg_extension, d.norm() / leg[s]);
      Vector3d u = d.normalized();
      Vector3d n = (fwd - fwd.dot(u) * u);
      if (n.norm() < 1e-6) n = R0 * model_fwd;
      n.normalize();
      double cos_a =
          std::clamp((L1[s] * L1[s] + dist * dist - L2[s] * L2[s]) / (2 * L1[s] * dist), -1.0, 1.0);
      Vector3d knee = hip + L1[s] * (cos_a * u + std::sqrt(1 - cos_a * cos_a) * n);
      Vector3d ankle_pos = hip + u * dist;
      Matrix3d Rhip = frameRotation(J(kKnee[s]) - J(kHip[s]), model_fwd, knee - hip, fwd);
      Matrix3d Rknee = frameRotation(J(kAnkle[s]) - J(kKnee[s]), model_fwd, ankle_pos - knee, fwd);
      Matrix3d Rank = frameRotation(Vector3d::UnitY(), model_fwd, Vector3d::UnitZ(), fwd);
      setLocal(i, kHip[s], R0.transpose() * Rhip);
      setLocal(i, kKnee[s], Rhip.transpose() * Rknee);
      setLocal(i, kAnkle[s], Rknee.transpose() * Rank);
    }
    // Upper body: forward lean with speed, arms down and swinging against the legs.
    const double lean = 0.03 + 0.05 * std::max(0.0, vf[i]);
    for (int j : kSpine) setLocal(i, j, rotX(lean / 3));
    setLocal(i, kNeck, rotX(-0.6 * lean));
    setLocal(i, kHead, Matrix3d::Identity());
    Vector2d fwd2(std::cos(yaw[i]), std::sin(yaw[i]));
    const double lead = (ankle[1][i].head<2>() - ankle[0][i].head<2>()).dot(fwd2);
    for (int s = 0; s < 2; ++s) {
      const double side = s == 0 ? 1.0 : -1.0;
      const double swing = -0.7 * (s == 0 ? lead : -lead);
      setLocal(i, kShoulder[s], rotX(swing) * rotZ(-side * 1.25));
      setLocal(i, kElbow[s], rotY(-side * (0.25 + 0.15 * speed)));
    }
  }
}

}  // namespace

Locomotion synthesizeLocomotion(const BodyModel& model, Gender gender,
                                const std::vector<float>& betas_in, const LocomotionOptions& o,
                                std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto uni = [&](double a, double b) { return a + (b - a) * U(rng); };
  const double dt = 1.0 / o.fps;
  const int64_t T = static_cast<int64_t>(std::floor(o.duration * o.fps)) + 1;
  at::NoGradGuard ng;
  const Measures m = measure(model, at::tensor(betas_in).reshape({1, -1}));
  const double cadence_scale = uni(0.9, 1.1), lift_scale = uni(0.8, 1.2);

  Locomotion out;
  const Velocities v = planVelocities(o, dt, T, m.meanLeg(), rng, out.segments);
  const RootPath root = integratePath(v, uni(-M_PI, M_PI), dt, m.half_width);
  const std::vector<Swing> swings =
      planFootsteps(root, v, m, cadence_scale, lift_scale, o.duration);
  const FeetTrack feet = trackFeet(root, swings, m.ankle_h, out);
  const PelvisTrack pelvis = trackPelvis(root, feet, m);
  out.seq.gender = gender;
  out.seq.betas = betas_in;
  out.seq.fps = o.fps;
  out.seq.frames = T;
  poseFrames(m, v, root, feet, pelvis, out);
  return out;
}

GaitStats measureGait(const BodyModel& model, const Locomotion& loco, const MarkerSet& ms) {
  at::NoGradGuard ng;
  const MotionSequence& s = loco.seq;
  const int64_t T = s.frames;
  auto params = at::zeros({T, kBodyParams});
  params.narrow(1, 0, 3).copy_(at::tensor(s.transl).reshape({T, 3}));
  params.narrow(1, 3, 3).copy_(at::tensor(s.root_orient).reshape({T, 3}));
  params.narrow(1, 6, 63).copy_(at::tensor(s.pose_body).reshape({T, 63}));
  auto feet = ms.footIndices();  // R heel, toe, rstbeef, L heel, toe, rstbeef
  std::vector<int64_t> ids;
  for (auto f : feet) ids.push_back(ms.vertex_ids[f]);
  auto cache = model.prepare({at::tensor(s.betas).reshape({1, -1}), {}}, ids);
  auto out = model.forwardSelected(cache, BodyPose::fromParams93(params));
  auto m = out.vertices.to(at::kDouble).contiguous();  // [T,6,3]
  auto pel = out.joints.select(1, 0).select(1, 2).to(at::kDouble).contiguous();
  const double* mp = m.data_ptr<double>();
  GaitStats g;
  g.frames = T;
  g.max_leg_extension = loco.max_leg_extension;
  g.min_pelvis_ratio = loco.min_pelvis_ratio;
  for (int64_t t = 0; t < T; ++t) {
    double lo = 1e9;
    for (int k = 0; k < 6; ++k) lo = std::min(lo, mp[(t * 6 + k) * 3 + 2]);
    g.lowest.push_back(lo);
    if (t + 1 >= T) continue;
    for (int k = 0; k < 6; ++k) {
      const auto& st = k < 3 ? loco.stance_right : loco.stance_left;
      if (!st[t] || !st[t + 1]) continue;
      double d2 = 0;
      for (int c = 0; c < 3; ++c) {
        double d = mp[((t + 1) * 6 + k) * 3 + c] - mp[(t * 6 + k) * 3 + c];
        d2 += d * d;
      }
      g.stance_speeds.push_back(std::sqrt(d2) * s.fps);
    }
  }
  g.pelvis_min = pel.min().item<double>();
  g.pelvis_max = pel.max().item<double>();
  return mergeGait({g});
}

GaitStats mergeGait(const std::vector<GaitStats>& parts) {
  GaitStats g;
  g.pelvis_min = 1e9;
  g.pelvis_max = -1e9;
  for (const auto& p : parts) {
    g.frames += p.frames;
    g.stance_speeds.insert(g.stance_speeds.end(), p.stance_speeds.begin(), p.stance_speeds.end());
    g.lowest.insert(g.lowest.end(), p.lowest.begin(), p.lowest.end());
    g.pelvis_min = std::min(g.pelvis_min, p.pelvis_min);
    g.pelvis_max = std::max(g.pelvis_max, p.pelvis_max);
    g.max_leg_extension = std::max(g.max_leg_extension, p.max_leg_extension);
    g.min_pelvis_ratio = std::min(g.min_pelvis_ratio, p.min_pelvis_ratio);
  }
  g.stance_samples = static_cast<int64_t>(g.stance_speeds.size());
  if (!g.stance_speeds.empty()) {
    std::vector<double> v = g.stance_speeds;
    std::sort(v.begin(), v.end());
    double sum = 0;
    for (double x : v) sum += x;
    g.stance_speed_mean = sum / v.size();
    g.stance_speed_p95 = v[static_cast<size_t>(0.95 * (v.size() - 1))];
    g.stance_speed_max = v.back();
  }
  if (!g.lowest.empty()) {
    double sum = 0;
    g.lowest_min = 1e9;
    g.lowest_max = -1e9;
    for (double x : g.lowest) {
      sum += x;
      g.lowest_min = std::min(g.lowest_min, x);
      g.lowest_max = std::max(g.lowest_max, x);
    }
    g.lowest_mean = sum / g.lowest.size();
  }
  return g;
}

}  // namespace gm
