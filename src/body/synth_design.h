#pragma once
// Internal to the synthetic body: the layout of tubes and joints (synth_design.cpp)
// and the linear shape edits applied to it. Not part of the public API.
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()
#include <array>
#include <utility>
#include <vector>

namespace gm::synth {

using Vec3 = Eigen::Vector3d;
using Weights = std::vector<std::pair<int, double>>;  // (joint, weight)

enum class Part { Torso, Leg, Foot, Arm, Palm, Finger, Jaw, Eye };

// One cross-section: an ellipse centred at pos with half-axes ru (along the tube's u)
// and rw (along axis x u), carrying skinning weights. joint >= 0 marks the ring whose
// vertex mean defines that joint in the regressor.
struct ControlPoint {
  Vec3 pos;
  double ru, rw;
  Weights w;
  int joint = -1;
};

struct Tube {
  Part part;
  int side;                       // +1 body-left, -1 body-right, 0 centre
  Vec3 axis;                      // unit direction from the first to the last control point
  Vec3 u;                         // unit, perpendicular to axis
  double cap0 = 0.9, cap1 = 0.9;  // cap lengths, in units of the mean end radius
  std::vector<ControlPoint> cps;
};

struct Design {
  std::array<Vec3, 55> joints;
  std::vector<Tube> tubes;
};

constexpr int kNumShapeComponents = 10;

// The male layout in SMPL-X model space (metres, Y up, +Z front, +X body-left).
Design maleDesign();
// d + amount * (edit k evaluated on ref). Linear in amount, so shapedirs are exact.
void applyEdit(Design& d, const Design& ref, int k, double amount);

}  // namespace gm::synth
