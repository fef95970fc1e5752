#include "models/pose_prior.h"

#include <torch/nn/modules/activation.h>

#include "core/dist.h"

namespace gm {

PosePriorImpl::PosePriorImpl(const PosePriorOptions& o) : options(o) {
  const int64_t P = o.pose_dim(), H = o.h_dim(), Z = o.z_dim();
  enc_ = register_module("enc",
                         torch::nn::Sequential(torch::nn::Linear(P, H), torch::nn::LeakyReLU(),
                                               torch::nn::Linear(H, H), torch::nn::LeakyReLU()));
  mu_ = register_module("mu", torch::nn::Linear(H, Z));
  logvar_ = register_module("logvar", torch::nn::Linear(H, Z));
  dec_ =
      register_module("dec", torch::nn::Sequential(torch::nn::Linear(Z, H), torch::nn::LeakyReLU(),
                                                   torch::nn::Linear(H, H), torch::nn::LeakyReLU(),
                                                   torch::nn::Linear(H, P)));
  mean_ = register_buffer("pose_mean", torch::zeros({P}));
  std_ = register_buffer("pose_std", torch::ones({P}));
}

void PosePriorImpl::setNormalization(const torch::Tensor& mean, const torch::Tensor& std) {
  torch::NoGradGuard ng;
  mean_.copy_(mean);
  std_.copy_(std.clamp_min(1e-3));
}

torch::Tensor PosePriorImpl::encodeMean(const torch::Tensor& pose) {
  return mu_->forward(enc_->forward((pose - mean_) / std_));
}

torch::Tensor PosePriorImpl::decode(const torch::Tensor& z) {
  return dec_->forward(z) * std_ + mean_;
}

PosePriorOutput PosePriorImpl::forward(const torch::Tensor& pose) {
  auto h = enc_->forward((pose - mean_) / std_);
  PosePriorOutput out;
  out.mu = mu_->forward(h);
  out.logvar = logvar_->forward(h);
  auto z = out.mu + dist::shardRandn(out.mu.sizes().vec()) * torch::exp(0.5 * out.logvar);
  out.pose = decode(z);
  return out;
}

}  // namespace gm
