#include "body/synth_design.h"

#include <algorithm>
#include <cmath>

namespace gm::synth {
namespace {

// SMPL-X joint indices used below.
enum J {
  kPelvis = 0,
  kLHip = 1,
  kSpine1 = 3,
  kLKnee = 4,
  kSpine2 = 6,
  kLAnkle = 7,
  kSpine3 = 9,
  kLFoot = 10,
  kNeck = 12,
  kLCollar = 13,
  kHead = 15,
  kLShoulder = 16,
  kLElbow = 18,
  kLWrist = 20,
  kJaw = 22,
  kLEye = 23,
  kLIndex1 = 25
};

int mirrorJoint(int j) {
  static const int pairs[][2] = {{1, 2},   {4, 5},   {7, 8},   {10, 11}, {13, 14},
                                 {16, 17}, {18, 19}, {20, 21}, {23, 24}};
  for (auto& p : pairs) {
    if (j == p[0]) return p[1];
    if (j == p[1]) return p[0];
  }
  if (j >= 25 && j <= 39) return j + 15;
  if (j >= 40 && j <= 54) return j - 15;
  return j;
}

Vec3 mirror(const Vec3& v) {
  return Vec3(-v.x(), v.y(), v.z());
}

Tube mirrorTube(const Tube& t) {
  Tube m = t;
  m.side = -t.side;
  m.axis = mirror(t.axis);
  m.u = mirror(t.u);
  for (auto& c : m.cps) {
    c.pos = mirror(c.pos);
    for (auto& w : c.w) w.first = mirrorJoint(w.first);
    if (c.joint >= 0) c.joint = mirrorJoint(c.joint);
  }
  return m;
}

ControlPoint cp(const Vec3& p, double ru, double rw, Weights w, int joint = -1) {
  return {p, ru, rw, std::move(w), joint};
}

// A tube through joints a -> b -> ... with a mid control point per bone. `owner[i]` is
// the joint that moves bone i; ring weights blend half/half at the inner joints.
void fingerTube(Design& d, int first_joint, const Vec3& tip, const Vec3& axis, double r0,
                double r1) {
  Tube t{Part::Finger, 1, axis.normalized(), Vec3::UnitY(), 0.6, 0.7, {}};
  t.u = (Vec3::UnitY() - Vec3::UnitY().dot(t.axis) * t.axis).normalized();
  const Vec3 pts[4] = {d.joints[first_joint], d.joints[first_joint + 1], d.joints[first_joint + 2],
                       tip};
  for (int i = 0; i < 3; ++i) {
    double r = r0 + (r1 - r0) * i / 3.0, rn = r0 + (r1 - r0) * (i + 1) / 3.0;
    int j = first_joint + i;
    int parent = i == 0 ? kLWrist : j - 1;
    t.cps.push_back(cp(pts[i], r, r, {{parent, 0.5}, {j, 0.5}}, j));
    t.cps.push_back(cp(0.5 * (pts[i] + pts[i + 1]), 0.5 * (r + rn), 0.5 * (r + rn), {{j, 1.0}}));
  }
  t.cps.push_back(cp(tip, r1, r1, {{first_joint + 2, 1.0}}));
  d.tubes.push_back(t);
}

double bump(double y, double centre, double half_width) {
  return std::max(0.0, 1.0 - std::abs(y - centre) / half_width);
}

}  // namespace

Design maleDesign() {
  Design d;
  auto& J = d.joints;
  J.fill(Vec3::Zero());
  J[kPelvis] = {0, -0.35, 0};
  J[kLHip] = {0.085, -0.44, -0.005};
  J[kSpine1] = {0, -0.23, -0.01};
  J[kLKnee] = {0.095, -0.83, 0.0};
  J[kSpine2] = {0, -0.10, 0.0};
  J[kLAnkle] = {0.10, -1.22, -0.03};
  J[kSpine3] = {0, -0.02, 0.01};
  J[kLFoot] = {0.11, -1.285, 0.10};
  J[kNeck] = {0, 0.16, -0.02};
  J[kLCollar] = {0.075, 0.10, -0.01};
  J[kHead] = {0, 0.24, 0.0};
  J[kLShoulder] = {0.18, 0.12, -0.02};
  J[kLElbow] = {0.43, 0.12, -0.03};
  J[kLWrist] = {0.68, 0.12, -0.02};
  J[kJaw] = {0, 0.215, 0.035};
  J[kLEye] = {0.032, 0.31, 0.105};
  // Fingers, T-pose palms down: index, middle, pinky, ring (SMPL-X order), then thumb.
  const double fz[4] = {0.028, 0.009, -0.032, -0.012};
  const double flen[4] = {0.095, 0.10, 0.075, 0.095};
  const double fx0[4] = {0.775, 0.78, 0.765, 0.775};
  for (int f = 0; f < 4; ++f) {
    double x = fx0[f];
    for (int k = 0; k < 3; ++k) {
      J[kLIndex1 + 3 * f + k] = {x, 0.12, fz[f]};
      x += flen[f] * (k == 0 ? 0.45 : 0.3);
    }
  }
  const Vec3 thumb_dir = Vec3(0.65, -0.15, 0.74).normalized();
  for (int k = 0; k < 3; ++k)
    J[kLIndex1 + 12 + k] = Vec3(0.705, 0.11, 0.035) + thumb_dir * (0.035 * k);

  // Torso, neck and head: one tube along +Y.
  Tube torso{Part::Torso, 0, Vec3::UnitY(), Vec3::UnitX(), 0.55, 0.95, {}};
  torso.cps = {
      cp({0, -0.47, 0.0}, 0.13, 0.095, {{kPelvis, 1}}),
      cp(J[kPelvis], 0.165, 0.11, {{kPelvis, 1}}, kPelvis),
      cp({0, -0.29, -0.005}, 0.155, 0.105, {{kPelvis, 1}}),
      cp(J[kSpine1], 0.145, 0.10, {{kPelvis, 0.5}, {kSpine1, 0.5}}, kSpine1),
      cp({0, -0.165, -0.005}, 0.14, 0.10, {{kSpine1, 1}}),
      cp(J[kSpine2], 0.15, 0.105, {{kSpine1, 0.5}, {kSpine2, 0.5}}, kSpine2),
      cp({0, -0.06, 0.005}, 0.16, 0.11, {{kSpine2, 1}}),
      cp(J[kSpine3], 0.165, 0.115, {{kSpine2, 0.5}, {kSpine3, 0.5}}, kSpine3),
      cp({0, 0.05, 0.0}, 0.175, 0.11, {{kSpine3, 1}}),
      cp({0, 0.11, -0.01}, 0.165, 0.09, {{kSpine3, 0.7}, {kLCollar, 0.15}, {kLCollar + 1, 0.15}}),
      cp({0, 0.14, -0.015}, 0.11, 0.07, {{kSpine3, 0.8}, {kNeck, 0.2}}),
      cp(J[kNeck], 0.056, 0.056, {{kSpine3, 0.4}, {kNeck, 0.6}}, kNeck),
      cp({0, 0.20, -0.012}, 0.052, 0.055, {{kNeck, 1}}),
      cp(J[kHead], 0.06, 0.07, {{kNeck, 0.4}, {kHead, 0.6}}, kHead),
      cp({0, 0.27, 0.02}, 0.075, 0.09, {{kHead, 1}}),
      cp({0, 0.33, 0.02}, 0.085, 0.10, {{kHead, 1}}),
      cp({0, 0.39, 0.01}, 0.075, 0.09, {{kHead, 1}}),
  };
  d.tubes.push_back(torso);

  // Left leg along -Y; the hip ring sits inside the torso.
  Tube leg{Part::Leg, 1, -Vec3::UnitY(), Vec3::UnitX(), 0.9, 0.8, {}};
  leg.cps = {
      cp(J[kLHip], 0.085, 0.085, {{kPelvis, 0.5}, {kLHip, 0.5}}, kLHip),
      cp({0.09, -0.54, 0.0}, 0.08, 0.082, {{kLHip, 1}}),
      cp({0.092, -0.68, 0.0}, 0.065, 0.068, {{kLHip, 1}}),
      cp(J[kLKnee], 0.052, 0.055, {{kLHip, 0.5}, {kLKnee, 0.5}}, kLKnee),
      cp({0.097, -0.93, -0.01}, 0.052, 0.055, {{kLKnee, 1}}),
      cp({0.099, -1.10, -0.025}, 0.038, 0.04, {{kLKnee, 1}}),
      cp(J[kLAnkle], 0.033, 0.036, {{kLKnee, 0.5}, {kLAnkle, 0.5}}, kLAnkle),
  };
  d.tubes.push_back(leg);

  // Left foot along +Z, flat sole at y = -1.31 (u = X is the width, Y the height).
  Tube foot{Part::Foot, 1, Vec3::UnitZ(), Vec3::UnitX(), 0.8, 0.9, {}};
  foot.cps = {
      cp({0.10, -1.265, -0.07}, 0.032, 0.045, {{kLAnkle, 1}}),
      cp({0.103, -1.26, -0.01}, 0.038, 0.05, {{kLAnkle, 1}}),
      cp({0.107, -1.278, 0.05}, 0.042, 0.032, {{kLAnkle, 0.8}, {kLFoot, 0.2}}),
      cp(J[kLFoot], 0.045, 0.025, {{kLAnkle, 0.5}, {kLFoot, 0.5}}, kLFoot),
      cp({0.112, -1.29, 0.14}, 0.042, 0.02, {{kLFoot, 1}}),
  };
  d.tubes.push_back(foot);

  // Left arm along +X from the collar (inside the torso) to the wrist.
  Tube arm{Part::Arm, 1, Vec3::UnitX(), Vec3::UnitY(), 0.6, 0.6, {}};
  arm.cps = {
      cp(J[kLCollar], 0.045, 0.045, {{kSpine3, 0.5}, {kLCollar, 0.5}}, kLCollar),
      cp({0.13, 0.115, -0.015}, 0.05, 0.05, {{kLCollar, 1}}),
      cp(J[kLShoulder], 0.05, 0.05, {{kLCollar, 0.5}, {kLShoulder, 0.5}}, kLShoulder),
      cp({0.25, 0.12, -0.022}, 0.048, 0.048, {{kLShoulder, 1}}),
      cp({0.36, 0.12, -0.027}, 0.04, 0.04, {{kLShoulder, 1}}),
      cp(J[kLElbow], 0.035, 0.036, {{kLShoulder, 0.5}, {kLElbow, 0.5}}, kLElbow),
      cp({0.50, 0.12, -0.027}, 0.035, 0.037, {{kLElbow, 1}}),
      cp({0.62, 0.12, -0.022}, 0.027, 0.03, {{kLElbow, 1}}),
      cp(J[kLWrist], 0.022, 0.028, {{kLElbow, 0.5}, {kLWrist, 0.5}}, kLWrist),
  };
  d.tubes.push_back(arm);

  Tube palm{Part::Palm, 1, Vec3::UnitX(), Vec3::UnitY(), 0.5, 0.5, {}};
  palm.cps = {
      cp(J[kLWrist], 0.018, 0.03, {{kLWrist, 1}}),
      cp({0.725, 0.12, 0.0}, 0.016, 0.042, {{kLWrist, 1}}),
      cp({0.77, 0.12, 0.0}, 0.014, 0.045, {{kLWrist, 1}}),
  };
  d.tubes.push_back(palm);

  for (int f = 0; f < 4; ++f) {
    int j = kLIndex1 + 3 * f;
    Vec3 tip = J[j + 2] + Vec3(flen[f] * 0.25, 0, 0);
    fingerTube(d, j, tip, Vec3::UnitX(), 0.0095, 0.0075);
  }
  fingerTube(d, kLIndex1 + 12, J[kLIndex1 + 14] + thumb_dir * 0.03, thumb_dir, 0.012, 0.009);

  // Jaw (chin) and eyes, small tubes along +Z.
  Tube jaw{Part::Jaw, 0, Vec3::UnitZ(), Vec3::UnitX(), 0.8, 0.8, {}};
  jaw.cps = {cp(J[kJaw] - Vec3(0, 0, 0.04), 0.035, 0.02, {{kHead, 0.5}, {kJaw, 0.5}}),
             cp(J[kJaw], 0.033, 0.02, {{kJaw, 1}}, kJaw),
             cp(J[kJaw] + Vec3(0, -0.005, 0.04), 0.025, 0.018, {{kJaw, 1}})};
  d.tubes.push_back(jaw);
  Tube eye{Part::Eye, 1, Vec3::UnitZ(), Vec3::UnitX(), 1.0, 1.0, {}};
  eye.cps = {cp(J[kLEye] - Vec3(0, 0, 0.006), 0.011, 0.011, {{kLEye, 1}}),
             cp(J[kLEye], 0.012, 0.012, {{kLEye, 1}}, kLEye),
             cp(J[kLEye] + Vec3(0, 0, 0.006), 0.011, 0.011, {{kLEye, 1}})};
  d.tubes.push_back(eye);

  // Right side: mirror every left tube and joint.
  const size_t n = d.tubes.size();
  for (size_t i = 0; i < n; ++i)
    if (d.tubes[i].side == 1) d.tubes.push_back(mirrorTube(d.tubes[i]));
  for (int j = 0; j < 55; ++j)
    if (mirrorJoint(j) != j && J[j].x() > 0) J[mirrorJoint(j)] = mirror(J[j]);
  return d;
}

namespace {

// Position change of edit k (per unit amount) for a point of `part` on `side`.
Vec3 editPos(int k, const Vec3& p, Part part, int side, const Design& r) {
  const auto& J = r.joints;
  const bool leg = part == Part::Leg || part == Part::Foot;
  const bool arm = part == Part::Arm || part == Part::Palm || part == Part::Finger;
  const bool head = part == Part::Jaw || part == Part::Eye;
  switch (k) {
    case 0:
      return 0.06 * p;  // stature
    case 2:
      return leg ? Vec3(0, 0.05 * (p.y() - J[kLHip].y()), 0) : Vec3::Zero();
    case 3:
      return arm ? Vec3(0.022 * side, 0, 0) : Vec3::Zero();
    case 4:
      return leg ? Vec3(0.015 * side, 0, 0) : Vec3::Zero();
    case 5: {
      double beyond = std::max(0.0, side * p.x() - J[kLShoulder].x());
      return arm ? Vec3(0.05 * side * beyond, 0, 0) : Vec3::Zero();
    }
    case 6: {
      double y0 = J[kPelvis].y(), y1 = J[kNeck].y();
      double t = std::clamp((p.y() - y0) / (y1 - y0), 0.0, 1.0);
      return Vec3(0, 0.04 * t, 0);
    }
    case 8: {
      double y0 = J[kNeck].y(), y1 = J[kHead].y();
      double s =
          head ? 1.0 : (part == Part::Torso ? std::clamp((p.y() - y0) / (y1 - y0), 0.0, 1.0) : 0.0);
      return 0.07 * s * (p - J[kHead]);
    }
    default:
      return Vec3::Zero();
  }
}

// Radius change (per unit amount) of a control point; `depth` selects rw over ru.
double editRadius(int k, const ControlPoint& c, double r, bool depth, Part part,
                  const Design& ref) {
  const auto& J = ref.joints;
  const bool body = part == Part::Torso || part == Part::Leg || part == Part::Arm;
  const double y = c.pos.y();
  switch (k) {
    case 0:
      return 0.03 * r;
    case 1:  // girth: trunk and limbs, not the head
      return (body && !(part == Part::Torso && y > J[kNeck].y()) ? 0.12 : 0.04) * r;
    case 3:
      return part == Part::Torso && !depth ? 0.022 * bump(y, J[kLShoulder].y(), 0.1) : 0.0;
    case 4:
      return part == Part::Torso && !depth ? 0.015 * bump(y, J[kLHip].y(), 0.16) : 0.0;
    case 7:
      return part == Part::Torso && depth ? 0.015 * bump(y, J[kSpine3].y() + 0.05, 0.12) : 0.0;
    case 8: {
      double y0 = J[kNeck].y(), y1 = J[kHead].y();
      double s = part == Part::Jaw || part == Part::Eye
                     ? 1.0
                     : (part == Part::Torso ? std::clamp((y - y0) / (y1 - y0), 0.0, 1.0) : 0.0);
      return 0.07 * s * r;
    }
    case 9:
      return (part == Part::Leg || part == Part::Arm) && c.joint < 0 ? 0.10 * r : 0.0;
    default:
      return 0.0;
  }
}

}  // namespace

void applyEdit(Design& d, const Design& ref, int k, double a) {
  // Joints move with the ring that defines them, so the regressor stays exact.
  std::array<Part, 55> jpart;
  std::array<int, 55> jside;
  jpart.fill(Part::Torso);
  jside.fill(0);
  for (const auto& t : ref.tubes)
    for (const auto& c : t.cps)
      if (c.joint >= 0) {
        jpart[c.joint] = t.part;
        jside[c.joint] = t.side;
      }
  for (int j = 0; j < 55; ++j)
    d.joints[j] += a * editPos(k, ref.joints[j], jpart[j], jside[j], ref);
  for (size_t ti = 0; ti < d.tubes.size(); ++ti) {
    const Tube& rt = ref.tubes[ti];
    for (size_t ci = 0; ci < rt.cps.size(); ++ci) {
      const ControlPoint& rc = rt.cps[ci];
      ControlPoint& c = d.tubes[ti].cps[ci];
      c.pos += a * editPos(k, rc.pos, rt.part, rt.side, ref);
      c.ru += a * editRadius(k, rc, rc.ru, false, rt.part, ref);
      c.rw += a * editRadius(k, rc, rc.rw, true, rt.part, ref);
    }
  }
}

}  // namespace gm::synth
