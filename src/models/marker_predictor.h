#pragma once
// GAMMA's marker predictor (paper 3.2.1, official GAMMAPrimitiveVAE): a CVAE over one
// motion primitive of 67 markers (201 numbers per frame). GRU encoders of the seed X
// and the future Y, a 128-d latent, and a GRU-cell decoder fed at every step with the
// seed encoding, z and the previous frame, producing residual per-frame updates.
// One class serves the 1-frame (1 + 9) and 2-frame (2 + 8) variants.
#include <torch/nn/module.h>
#include <torch/nn/modules/container/sequential.h>
#include <torch/nn/modules/linear.h>
#include <torch/nn/modules/rnn.h>
#include <torch/nn/pimpl.h>

namespace gm {

struct MarkerPredictorOptions {
  TORCH_ARG(int64_t, in_dim) = 201;  // 67 markers x 3
  TORCH_ARG(int64_t, h_dim) = 256;
  TORCH_ARG(int64_t, z_dim) = 128;
  TORCH_ARG(int64_t, t_his) = 1;   // seed frames: 1 or 2
  TORCH_ARG(int64_t, t_pred) = 9;  // future frames: 10 - t_his
  TORCH_ARG(std::vector<int64_t>, hdims_mlp) = std::vector<int64_t>{512, 256};
  TORCH_ARG(bool, residual) = true;  // each frame = previous frame + network output
  // g-CVAE: 0 for GAMMA's predictor; in_dim for the goal-conditioned baseline, whose
  // seed encoder reads [seed | goal features] (Eq. 3 unit vectors, see goalFeatures()).
  TORCH_ARG(int64_t, goal_dim) = 0;
};

// Eq. 3 goal features: unit vectors from each marker of the seed [B,t,K*3] to the goal
// [B,3] (same canonical frame), [B,t,K*3].
torch::Tensor goalFeatures(const torch::Tensor& seed, const torch::Tensor& goal);

struct PredictorOutput {
  torch::Tensor y;       // [B,t_pred,in_dim] reconstructed / sampled future
  torch::Tensor mu;      // [B,z_dim] (undefined when sampling from the prior)
  torch::Tensor logvar;  // [B,z_dim]
};

class MarkerPredictorImpl : public torch::nn::Module {
 public:
  explicit MarkerPredictorImpl(const MarkerPredictorOptions& options = {});
  // Training: encode (X, Y), sample z by reparameterisation, decode.
  // `goal` [B,t_his,goal_dim]: goal features, required iff options.goal_dim() > 0.
  PredictorOutput forward(const torch::Tensor& x, const torch::Tensor& y,
                          const torch::Tensor& goal = {});
  // Inference: decode the future of seed X [B,t_his,in_dim] with latents z [B*r,z_dim]
  // (N(0,I) or a policy): r rows of z per seed, seed b's at rows b*r .. b*r+r-1 (the
  // children of one search node share their seed, which is then encoded once).
  torch::Tensor decode(const torch::Tensor& x, const torch::Tensor& z,
                       const torch::Tensor& goal = {});

  MarkerPredictorOptions options;

 private:
  torch::Tensor encodeSeed(const torch::Tensor& x, const torch::Tensor& goal);  // [B,h_dim]
  torch::Tensor decodeFrom(const torch::Tensor& hx, const torch::Tensor& x, const torch::Tensor& z);
  torch::nn::GRU x_enc_{nullptr}, e_rnn_{nullptr};
  torch::nn::Sequential e_mlp_{nullptr}, drnn_mlp_{nullptr}, d_mlp_{nullptr};
  torch::nn::Linear e_mu_{nullptr}, e_logvar_{nullptr}, d_out_{nullptr};
  torch::nn::GRUCell d_rnn_{nullptr};
};
TORCH_MODULE(MarkerPredictor);

}  // namespace gm
