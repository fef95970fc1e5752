#include "scene/population_step.h"

#include <ATen/ATen.h>

#include <chrono>
#include <vector>

namespace gm {

namespace {

std::vector<int64_t> bodiesWhere(const at::Tensor& mask) {
  auto idx = mask.nonzero().squeeze(1).contiguous();
  return std::vector<int64_t>(idx.data_ptr<int64_t>(), idx.data_ptr<int64_t>() + idx.numel());
}

// The kept candidates of every body, [B*keep] indices into the B*m candidates (body-major):
// the hooks' selection or the `keep` cheapest; bodies asked to stand keep the first child of
// their best node; a body whose best kept candidate is rejected stands (`standing` gains
// it) and its other rejected nodes become copies of its best, so none is committed.
// lv.c.cost may be replaced by the one the hooks' selection leaves.
at::Tensor selectKept(const Synthesizer& s, Synthesizer::Level& lv, const StepHooks& hooks,
                      at::Tensor& standing) {
  const int64_t B = s.numBodies(), m = lv.per_body, keep = s.keepPerBody(lv);
  at::Tensor sel;
  if (hooks.select) {
    auto cm = lv.c.cost.reshape({B, m});
    sel = hooks.select(cm, lv.c.joints);
    lv.c.cost = cm.reshape({-1});
  } else {
    sel = s.cheapest(lv);
  }
  // A body asked to stand keeps the first child of its best node (the one its caller
  // judged), in every kept slot.
  if (hooks.hold.defined() && standing.any().item<bool>()) {
    auto first_child = (at::arange(B, at::kLong) * m).unsqueeze(1).expand({B, keep});
    sel = at::where(standing.unsqueeze(1).expand({B, keep}), first_child, sel.reshape({B, keep}))
              .reshape({-1});
  }
  // A body stands when asked to, or when its best kept candidate is rejected; its other
  // rejected nodes (keep > 1) become copies of its best, so none can be committed.
  auto kc = lv.c.cost.index_select(0, sel).reshape({B, keep});
  standing = standing | kc.select(1, 0).isinf();
  auto best = sel.reshape({B, keep}).select(1, 0).unsqueeze(1).expand({B, keep});
  return at::where(kc.isinf(), best, sel.reshape({B, keep})).reshape({-1});
}

}  // namespace

const PrimitiveLevel& populationStep(Synthesizer& s, LatentSource& latents, const at::Tensor& goal,
                                     const at::Tensor& floor, const StepHooks& hooks,
                                     int64_t* redraws) {
  at::NoGradGuard ng;
  const int64_t B = s.numBodies();
  Synthesizer::Level lv = s.prepare(goal, floor);
  auto standing = hooks.hold.defined() ? hooks.hold.to(at::kBool) : at::zeros({B}, at::kBool);
  // Bodies asked to stand draw nothing: their rows are the stand they commit anyway.
  if (hooks.hold.defined() && standing.any().item<bool>()) {
    s.stand(lv);
    const std::vector<int64_t> moving = bodiesWhere(~standing);
    if (!moving.empty()) s.decode(lv, latents, &moving, hooks.cost);
  } else {
    s.decode(lv, latents, nullptr, hooks.cost);
  }
  // Bodies whose every candidate is rejected draw all of theirs again.
  for (int r = 0; r < hooks.resample; ++r) {
    auto bad = lv.c.cost.reshape({B, lv.per_body}).isinf().all(1) & ~standing;
    if (hooks.no_redraw.defined()) bad = bad & ~hooks.no_redraw.to(at::kBool);
    if (!bad.any().item<bool>()) break;
    LatentSource& src = hooks.resample_latents ? *hooks.resample_latents : latents;
    const std::vector<int64_t> redo = bodiesWhere(bad);
    s.decode(lv, src, &redo, hooks.cost);
    if (redraws) *redraws += static_cast<int64_t>(redo.size());
  }
  if (hooks.scene_rejected)
    *hooks.scene_rejected =
        (lv.c.cost.reshape({B, lv.per_body}).isinf().all(1) & ~standing).contiguous();
  const auto t0 = std::chrono::steady_clock::now();
  const at::Tensor sel = selectKept(s, lv, hooks, standing);
  lv.search_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s.commit(lv, sel, standing);
}

}  // namespace gm
