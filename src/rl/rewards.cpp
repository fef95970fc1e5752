#include "rl/rewards.h"

#include <torch/torch.h>

#include "core/canonical.h"
#include "infer/synthesizer.h"

namespace gm {

namespace {
at::Tensor unitXy(const at::Tensor& v) {
  auto xy = v.narrow(-1, 0, 2);
  return xy / xy.norm(2, -1, true).clamp_min(1e-6);
}
}  // namespace

StepRewards stepRewards(const at::Tensor& markers, const at::Tensor& joints,
                        const at::Tensor& body_pose, const at::Tensor& goal, const RewardConfig& w,
                        PosePrior* prior, double fps) {
  const int64_t N = markers.size(0), L = markers.size(1);
  StepRewards r;
  auto p0 = joints.select(1, 0).select(1, 0), pT = joints.select(1, L - 1).select(1, 0);
  r.path = ((unitXy(pT - p0) * unitXy(goal - p0)).sum(1) + 1) / 2;
  auto facing = canonicalFrame(joints.select(1, L - 1)).R.select(2, 1);
  r.ori = ((unitXy(facing) * unitXy(goal - pT)).sum(1) + 1) / 2;
  auto v = (markers.narrow(1, 2, L - 2) - markers.narrow(1, 0, L - 2)).norm(2, -1) * (fps / 2);
  r.contact =
      at::exp(-(pT.select(1, 2) - p0.select(1, 2)).abs()) * at::exp(-v.reshape({N, -1}).amin(1));
  if (prior && w.weight_vposer > 0) {
    auto mu = (*prior)->encodeMean(body_pose.reshape({N * L, -1}));
    r.vposer = at::exp(-mu.norm(2, 1).reshape({N, L}).mean(1));
  } else {
    r.vposer = at::zeros({N}, markers.options());
  }
  r.dist = (goal - pT).narrow(1, 0, 2).norm(2, 1);
  // Not in the paper: Eq. 5 pays for the direction only, so a slow walk earns as much per
  // primitive as a run, and with more primitives to the goal, more in all. This term pays
  // for the distance actually closed per second, so that the policy picks faster latents
  // toward far goals (issue 30); it cannot exceed the distance left, so near goals it asks
  // for nothing more than arriving.
  const double duration = double(L - 1) / fps;
  auto d0 = (goal - p0).narrow(1, 0, 2).norm(2, 1);
  r.progress = ((d0 - r.dist) / (w.progress_speed * duration)).clamp(0, 1);
  // Not in the paper either: the progress term pays for closing fast and nothing pays for
  // stopping, so fast policies run through their goals. This term pays for being at rest
  // near the goal.
  auto pS = joints.select(1, L - 3).select(1, 0);
  auto v_end = (pT - pS).narrow(1, 0, 2).norm(2, 1) * (fps / 2);
  auto still = at::exp(-v_end / w.arrive_speed);
  r.arrive = at::where(r.dist < w.arrive_radius, still, at::zeros_like(still));
  // Nor this: Eq. 5 judges the direction of travel, which a body at rest has none of, so
  // at its goal the paper's terms pay for walking on (and the policy circles the goal).
  // A primitive that starts this near the goal is paid for rest in their place.
  if (w.rest_radius > 0) {
    auto rest = d0 < w.rest_radius;
    auto pay = w.rest_graded ? still * (1 - r.dist / w.rest_radius).clamp_min(0) : still;
    r.path = at::where(rest, pay, r.path);
    r.progress = at::where(rest, pay, r.progress);
  }
  r.total = w.weight_path * r.path + w.weight_ori * r.ori + w.weight_contact * r.contact +
            w.weight_vposer * r.vposer + w.weight_progress * r.progress +
            w.weight_arrive * r.arrive;
  return r;
}

StepRewards stepRewards(const PrimitiveLevel& lv, const at::Tensor& goal, const RewardConfig& w,
                        PosePrior* prior, double fps) {
  return stepRewards(lv.blended, lv.joints, lv.params.narrow(2, 6, 63), goal, w, prior, fps);
}

at::Tensor goalBonus(const at::Tensor& d, double range, double thresh) {
  return at::where(d <= thresh, at::ones_like(d), ((range - d) / range).clamp_min(0));
}

}  // namespace gm
