#pragma once
// GAMMA's goal-driven policy (paper 3.3.1, Fig. 2; official GAMMAPolicy): a GRU over the
// seed states (Eq. 3: canonical markers and unit marker-to-goal vectors) shared by an
// actor and a critic, each a residual MLP. The actor is a diagonal Gaussian over the
// CVAE latent with clamped log-variance; its sample replaces z ~ N(0, I).
#include <torch/nn/module.h>
#include <torch/nn/modules/container/modulelist.h>
#include <torch/nn/modules/linear.h>
#include <torch/nn/modules/rnn.h>
#include <torch/nn/pimpl.h>

namespace gm {

struct GammaPolicyOptions {
  TORCH_ARG(int64_t, state_dim) = 402;  // 67 markers x 3 x 2
  TORCH_ARG(int64_t, h_dim) = 512;
  TORCH_ARG(int64_t, z_dim) = 128;  // the predictors' latent size
  TORCH_ARG(int64_t, n_blocks) = 2;
  TORCH_ARG(double, min_logvar) = -2.5;
  TORCH_ARG(double, max_logvar) = 2.5;
  // DIMOS's local walkability map (scene/walkability.h): map_cells x map_cells cells over
  // map_extent x map_extent metres around the pelvis in the body's canonical frame, +1
  // walkable / -1 blocked, appended to every frame of the state. 0: blind (GAMMA's policy).
  TORCH_ARG(int64_t, map_cells) = 0;
  TORCH_ARG(double, map_extent) = 1.6;  // [m]
  // A cell is walkable when its centre is at least map_margin inside the walkable area (the
  // floor free of obstacles). DIMOS judges cells on its navmesh, baked with a 0.2 m agent
  // radius: a margin of 0.2 m is that floor whatever radius a scene's own navmesh was baked
  // with. 0: the walkable area itself (as policies written before the margin read).
  TORCH_ARG(double, map_margin) = 0;  // [m]

 public:
  // The GRU's input per frame: the Eq. 3 state and the map.
  int64_t inputDim() const { return state_dim() + map_cells() * map_cells(); }
};

struct PolicyOutput {
  torch::Tensor mu, logvar;  // [N,z_dim], logvar clamped to [min_logvar, max_logvar]
  // [N,z_dim] before the clamp: the KL regulariser reads it (official calc_loss_policy_val),
  // so a log-variance outside the range is still pulled back; sampling uses `logvar`.
  torch::Tensor logvar_raw;
  torch::Tensor value;  // [N]
};

class GammaPolicyImpl : public torch::nn::Module {
 public:
  explicit GammaPolicyImpl(const GammaPolicyOptions& options = {});
  PolicyOutput forward(const torch::Tensor& states);  // states [N,t,inputDim()], t = 1 or 2

  GammaPolicyOptions options;

 private:
  torch::Tensor mlp(torch::nn::ModuleList& blocks, const torch::Tensor& h);
  torch::nn::GRU gru_{nullptr};
  torch::nn::ModuleList actor_{nullptr}, critic_{nullptr};
  torch::nn::Linear actor_out_{nullptr}, critic_out_{nullptr};
};
TORCH_MODULE(GammaPolicy);

// log N(z; mu, exp(logvar)) summed over dimensions, [N].
torch::Tensor gaussianLogProb(const torch::Tensor& z, const torch::Tensor& mu,
                              const torch::Tensor& logvar);

}  // namespace gm
