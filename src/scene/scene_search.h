#pragma once
// The scene terms of the populate search: every candidate primitive is judged against
// the scene map (obstacles, walkable area, navmesh) and against the other bodies of the
// batch. A penetrating candidate is rejected (+inf), not merely penalised; the
// synthesizer re-draws for a body whose every candidate is rejected and, failing that,
// lets it stand for one primitive (StepHooks in scene/population_step.h).
#include <ATen/core/Tensor.h>

#include <array>
#include <cstdint>
#include <vector>

#include "scene/scene_config.h"

namespace gm {

class SceneMap;

struct MarkerSet;

// Capsules along the limbs between markers (shoulder-elbow-wrist-hand, knee-ankle-toe,
// heel-toe, across the hand, the foot and the head, and past the finger, thumb and
// forehead markers to the tips and the face), sampled at a few points each: the 67 markers
// alone leave the surface between them unchecked (a hand's back in a door jamb, toes
// under a desk). A sample is in an obstacle when it is nearer to it than the capsule's
// radius.
struct LimbCapsules {
  // Where the tips past a tip pair's second marker are sampled, as multiples of the pair's
  // vector from its first marker (the finger and thumb tips beyond FIN and THMB seen from
  // the wrist; the face beyond the forehead); the arm push (arm_push.h) uses the same.
  static constexpr float kTipAt[2] = {1.35f, 1.7f};
  std::vector<std::array<int64_t, 2>> segments;  // marker pairs
  std::vector<std::array<int64_t, 2>> tips;  // wrist -> finger, back -> front of the head: beyond
  float radius = 0;                          // [m]
  int samples = 3;                           // interior points per segment
};
// The capsules of the set's marker names that exist (radius 0: none).
LimbCapsules limbCapsules(const MarkerSet& markers, double radius);

// How deep each body already is in obstacles and off the walkable area [m] (from one
// frame of markers [B,K,3]): a body placed or pushed into a wall may move out again.
struct ScenePenetration {
  std::vector<float> depth, off_walkable;  // [B], 0 when clear
  std::vector<float> pelvis_off;           // [B] pelvis off the navmesh [m] (empty: not judged)
};
ScenePenetration scenePenetration(const SceneMap& map, const at::Tensor& markers,
                                  const std::vector<int64_t>& feet,
                                  const LimbCapsules* limbs = nullptr);

// Cost [N] of candidates from their world markers [N,L,K,3] and joints [N,L,3,3]
// (pelvis first), frames `first`..L-1 (the new ones): +inf when a marker lies more than
// c.penetration_slack inside an obstacle or a foot marker (`feet`, marker indices) more
// than c.walkable_slack off the walkable area; otherwise c.weight_off_navmesh times the
// distance of the last frame's pelvis off the navmesh plus c.weight_clearance times the
// shortfall of the closest marker's obstacle distance below c.clearance (bodies keep off
// walls before a swinging arm would touch them) plus c.weight_feet_off_navmesh times the
// mean over the new frames of the farthest foot marker's distance off the navmesh.
// With c.clearance_fade > 0 and judge.goals, the clearance term scales by
// min(1, last pelvis to the body's goal / clearance_fade).
// With c.pelvis_slack > 0 and `now` carrying pelvis_off, a candidate whose pelvis in a new
// frame is farther than that off the navmesh (and farther than it is now) is rejected too.
// With `now` (per body, candidates body-major), the slacks grow to what the body already
// has, so that it is not stuck where it stands (it may not go deeper); `bodies` names the
// body of each equal block of rows (null: blocks are bodies 0, 1, ...).
// What the judge of candidates reads besides the candidates: the scene map, the foot
// markers, the settings (as `c` above) and the limb capsules (null: markers only).
struct SceneJudge {
  const SceneMap& map;
  const std::vector<int64_t>& feet;
  const AvoidConfig& c;
  const LimbCapsules* limbs = nullptr;
  const float* goals = nullptr;  // [3B] each body's goal (world), read by c.clearance_fade
};
at::Tensor sceneCandidateCost(const SceneJudge& judge, const at::Tensor& markers,
                              const at::Tensor& joints, int first,
                              const ScenePenetration* now = nullptr,
                              const std::vector<int64_t>* bodies = nullptr);

// avoid.stuck_slack: body k, which the scene has stood run[k] primitives in a row, may go
// min(run[k] * stuck_slack, stuck_slack_max) past penetration_slack and walkable_slack
// (now's depth and off_walkable raised to those; they only ever grow). Off when either is 0.
void growStuckSlack(ScenePenetration& now, const std::vector<int>& run, const AvoidConfig& a);

// Cost of keeping to a plan in time: `weight` times the horizontal distance of each
// candidate's pelvis in its last frame from its body's target in `track` [3B] (world).
// joints [N,L,J,3]; the rows are body-major over `bodies` (N / bodies.size() rows each,
// body k = bodies[row / that]). Returns [N].
at::Tensor trackCost(const at::Tensor& joints, const float* track,
                     const std::vector<int64_t>& bodies, double weight);

// Selection that keeps bodies apart. Bodies in index order take their cheapest finite
// candidates (up to `keep`) whose pelvis stays at least `min_separation` (horizontal)
// from every other body in every new frame: from every chosen candidate of an earlier
// body, from every kept node of a later or standing one (any of them may end up on a
// traced path). A candidate closer than that, but not closer than its parent node is
// now, is allowed (bodies too close may part). A body with no such candidate gets +inf
// on its cheapest one in `cost`, so that it stands.
// cost [B,m] (edited; m = nodes * children, node-major), joints [B*m,L,3,3], nodes
// [B,npb,2] pelvis xy of the kept nodes now, standing [B] bool (bodies that stand this
// level anyway). With `personal_space` (> min_separation; 0: off) a candidate whose last
// frame ends nearer than that to another body, and nearer than it is now, is refused too.
// Returns flat indices [B*keep].
at::Tensor separationSelect(at::Tensor& cost, const at::Tensor& joints, const at::Tensor& nodes,
                            const at::Tensor& standing, int first, int keep, double min_separation,
                            double personal_space = 0);

}  // namespace gm
