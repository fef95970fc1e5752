#pragma once
// The policy as the synthesizer's latent source: builds the Eq. 3 state of every
// candidate from its canonical seed and goal, samples z ~ pi(z|s) (or takes the mean),
// and optionally records (state, z, log-prob, value) for PPO.
#include <ATen/core/Generator.h>

#include <functional>
#include <memory>
#include <vector>

#include "infer/latent.h"
#include "models/gamma_policy.h"

namespace gm {

// Eq. 3: [seed markers | unit vectors from each marker to the goal], [N,t,2*K*3].
at::Tensor policyState(const at::Tensor& seed, const at::Tensor& goal);

// The floor around each candidate, for a policy with a walkability map (its options'
// map_cells > 0): scene/walkability.h implements it from a scene map.
class FloorMapSource {
 public:
  virtual ~FloorMapSource() = default;
  // [N, cells * cells] from the candidates' canonical frames (LatentRequest::frame_R, frame_t).
  virtual at::Tensor sample(const at::Tensor& frame_R, const at::Tensor& frame_t) const = 0;
  virtual int64_t cells() const = 0;
  virtual double extent() const = 0;
};

// Open ground (Table 1's world): every cell walkable, for a policy with a map.
class OpenFloorMap : public FloorMapSource {
 public:
  OpenFloorMap(int64_t cells, double extent) : cells_(cells), extent_(extent) {}
  at::Tensor sample(const at::Tensor& frame_R, const at::Tensor& frame_t) const override;
  int64_t cells() const override { return cells_; }
  double extent() const override { return extent_; }

 private:
  int64_t cells_;
  double extent_;
};

class PolicyLatent : public LatentSource {
 public:
  // `floor`: required when the policy sees a map (kept by the caller).
  PolicyLatent(GammaPolicy policy, uint64_t seed, bool use_mean = false, bool record = false,
               const FloorMapSource* floor = nullptr);
  at::Tensor sample(const LatentRequest& request) override;

  struct Step {
    int t_his = 1;
    at::Tensor states, z, logp, value;  // [N,t,402], [N,Z], [N], [N]
  };
  std::vector<Step> steps;  // one per sample() call when recording

 private:
  GammaPolicy policy_;
  at::Generator gen_;
  bool use_mean_, record_;
  const FloorMapSource* floor_;
};

// The floor map a policy that sees one is given (open ground, a scene's walkability).
using FloorMapFactory =
    std::function<std::unique_ptr<FloorMapSource>(const GammaPolicyOptions& options)>;

// A policy's latents and, when `fast` is not empty, a second policy's for the last
// round(fast_share * children) children of every search node (MixedLatent; seeded apart).
// Each policy with a map gets its own from `floor`. source() is null without a policy.
class PolicyLatents {
 public:
  PolicyLatents(GammaPolicy main, GammaPolicy fast, double fast_share, uint64_t seed, bool use_mean,
                const FloorMapFactory& floor);
  LatentSource* source();

 private:
  std::unique_ptr<PolicyLatent> make(GammaPolicy p, uint64_t seed, bool use_mean,
                                     const FloorMapFactory& floor);
  std::vector<std::unique_ptr<FloorMapSource>> floors_;
  std::unique_ptr<PolicyLatent> main_, fast_;
  std::unique_ptr<MixedLatent> mixed_;
};

}  // namespace gm
