#pragma once
// A small VAE over the 63 body-pose numbers (21 joints, axis-angle), playing VPoser's
// role in GAMMA: sampling plausible start poses, and the r_vposer reward from the
// encoder mean. Poses are standardised with the training set's mean and std, which
// are part of the module's state (buffers), so checkpoints carry them.
#include <torch/nn/module.h>
#include <torch/nn/modules/container/sequential.h>
#include <torch/nn/modules/linear.h>
#include <torch/nn/pimpl.h>

namespace gm {

struct PosePriorOptions {
  TORCH_ARG(int64_t, pose_dim) = 63;
  TORCH_ARG(int64_t, h_dim) = 512;
  TORCH_ARG(int64_t, z_dim) = 32;  // VPoser's latent size
};

struct PosePriorOutput {
  torch::Tensor pose;  // [B,63] reconstruction
  torch::Tensor mu, logvar;
};

class PosePriorImpl : public torch::nn::Module {
 public:
  explicit PosePriorImpl(const PosePriorOptions& options = {});
  PosePriorOutput forward(const torch::Tensor& pose);
  torch::Tensor encodeMean(const torch::Tensor& pose);  // [B,z_dim], for r_vposer
  torch::Tensor decode(const torch::Tensor& z);         // [B,63]
  void setNormalization(const torch::Tensor& mean, const torch::Tensor& std);

  PosePriorOptions options;

 private:
  torch::nn::Sequential enc_{nullptr}, dec_{nullptr};
  torch::nn::Linear mu_{nullptr}, logvar_{nullptr};
  torch::Tensor mean_, std_;
};
TORCH_MODULE(PosePrior);

}  // namespace gm
