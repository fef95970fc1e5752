#pragma once
// Arms kept out of the scene before the body is fitted (our addition; the official code
// has no scene terms here). A walking body's farthest finger or thumb marker is about
// 0.41 m from its pelvis (docs/inference.md), so in a 1 m door, a corridor or beside a
// cabinet most candidate primitives put a hand into the jamb and the search rejects them
// all: the body stands. People pull their arms in where it is tight. This does the same
// to the predicted markers of every candidate, before the body regressor fits a body to
// them: per arm and frame, the arm's point nearest the scene (its markers from the biceps
// to the finger and thumb, and the finger and thumb tips beyond them) is moved away from
// the obstacle until it is `clearance` from it, and every other marker of that arm moves
// the same way by the share of its distance from the shoulder (a swing in about the
// shoulder, to first order). The body regressor then fits a body with the arm pulled in;
// the scene judge still judges the fitted body, so a push the body cannot follow is
// rejected as before.
#include <ATen/core/Tensor.h>

#include <array>
#include <cstdint>
#include <vector>

namespace gm {

class SceneMap;
struct MarkerSet;

struct ArmChains {
  struct Arm {
    int64_t shoulder = -1;
    std::vector<int64_t> points;               // markers of the arm below the shoulder
    std::vector<std::array<int64_t, 2>> tips;  // wrist -> finger / thumb: tips beyond them
  };
  std::vector<Arm> arms;  // the sides whose shoulder and wrist markers exist
};
ArmChains armChains(const MarkerSet& markers);

struct ArmPushOptions {
  float clearance = 0;     // [m] wanted distance of the arm's points from obstacles (0: off)
  float max_push = 0.15f;  // [m] at most this far per arm and frame
  int iterations = 2;      // pushes per arm and frame (the nearest point may change)
};

// Pushes the arms of markers [N,F,K,3] (world, float, contiguous; edited in place) away
// from the obstacles of `map`. Returns how many (row, frame, arm) were moved.
int64_t pushArms(const SceneMap& map, const ArmChains& arms, const ArmPushOptions& o,
                 at::Tensor& markers);

}  // namespace gm
