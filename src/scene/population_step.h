#pragma once
// One level of a population (gamma populate, evaluate scene), on the synthesizer's stages
// (infer/synthesizer.h: prepare, decode, commit): bodies asked to hold stand and draw
// nothing, the others' candidates are judged against the scene (a cost hook that may
// reject them), drawn again when all of a body's are rejected, and chosen by a selection
// hook (e.g. keeping bodies apart) or the cheapest; a body whose best kept candidate is
// rejected stands, so that no rejected candidate is ever committed. Generation and the
// policy's rollouts use Synthesizer::step, which knows none of this.
#include <ATen/core/Tensor.h>

#include <cstdint>
#include <functional>

#include "infer/synthesizer.h"

namespace gm {

class LatentSource;

// The scene hooks of one level. Candidates are body-major: the m candidates of body b are
// rows [b*m, (b+1)*m) of N = B*m.
struct StepHooks {
  // Extra search cost of candidates (Synthesizer::CostHook): +inf rejects. Candidates are
  // drawn only for bodies that do not hold, and re-drawn only for rejected ones.
  Synthesizer::CostHook cost;
  // Chooses the kept candidates instead of the per-body cheapest: cost [B,m] (the hook may
  // set entries to +inf, e.g. when a candidate comes too close to another body's choice)
  // and joints [N,L,3,3]; returns flat candidate indices [B*keep], body-major.
  std::function<at::Tensor(at::Tensor& cost, const at::Tensor& joints)> select;
  // Fresh draws of all candidates of a body whose every candidate is rejected, at most;
  // from `resample_latents` when set (e.g. z ~ N(0, I) for more varied escapes than a
  // policy gives), else from the level's latents.
  int resample = 0;
  LatentSource* resample_latents = nullptr;
  // [B] bool, or undefined: bodies not drawn again this level (e.g. those that stood the
  // level before with every candidate rejected: drawing them again every level costs the
  // most and frees few).
  at::Tensor no_redraw;
  // [B] bool, or undefined: bodies that stand still this level (e.g. at their goal).
  at::Tensor hold;
  // Output (if set): [B] bool, the bodies that did not hold and had every candidate
  // rejected by `cost` after the re-draws (they stand because of the scene, not because
  // the selection kept them apart from the others).
  at::Tensor* scene_rejected = nullptr;
};

// One level for every body of `s` (goal [B,3] and floor [B] as Synthesizer::step). The
// level's `held` names the bodies that stood. `redraws` (if given) counts the bodies drawn
// again.
const PrimitiveLevel& populationStep(Synthesizer& s, LatentSource& latents, const at::Tensor& goal,
                                     const at::Tensor& floor, const StepHooks& hooks,
                                     int64_t* redraws = nullptr);

}  // namespace gm
