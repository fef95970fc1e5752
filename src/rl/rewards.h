#pragma once
// The per-primitive reward of Eq. 4-9 as named terms, each in [0, 1], and the episode's
// goal bonus. Computed on the blended markers and joints of a synthesized level in the
// world frame (the terms are invariant to the canonical frame the official code uses).
#include <ATen/core/Tensor.h>

#include "models/pose_prior.h"
#include "rl/rl_config.h"

namespace gm {

struct PrimitiveLevel;

struct StepRewards {
  at::Tensor path, ori, contact, vposer;  // [N] Eq. 5, 6, 7, 8 (vposer zeros without prior)
  at::Tensor progress;                    // [N] closing speed / progress_speed, in [0, 1]
  at::Tensor arrive;                      // [N] at rest near the goal, in [0, 1]
  at::Tensor dist;                        // [N] xy pelvis-goal distance at the last frame
  at::Tensor total;                       // [N] weighted sum without the goal bonus
};

// Markers [N,L,K,3], joints [N,L,3,3] (pelvis, hips), body pose [N,L,63], goal [N,3].
StepRewards stepRewards(const at::Tensor& markers, const at::Tensor& joints,
                        const at::Tensor& body_pose, const at::Tensor& goal, const RewardConfig& w,
                        PosePrior* prior, double fps);
StepRewards stepRewards(const PrimitiveLevel& level, const at::Tensor& goal, const RewardConfig& w,
                        PosePrior* prior, double fps);

// Eq. 9 from the smallest distance d* of an episode: ((L - d*) / L)+, or 1 once
// d* <= thresh (official: d* set to 0 there). L = env.bonus_range (official 10 m). [N].
at::Tensor goalBonus(const at::Tensor& min_dist, double range, double thresh);

}  // namespace gm
