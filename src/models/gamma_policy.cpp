#include "models/gamma_policy.h"

#include <torch/nn/functional/activation.h>
#include <torch/torch.h>

#include <cmath>

namespace gm {

GammaPolicyImpl::GammaPolicyImpl(const GammaPolicyOptions& o) : options(o) {
  const int64_t H = o.h_dim();
  gru_ = register_module(
      "gru",
      torch::nn::GRU(torch::nn::GRUOptions(o.inputDim(), H).num_layers(1).batch_first(true)));
  actor_ = register_module("actor", torch::nn::ModuleList());
  critic_ = register_module("critic", torch::nn::ModuleList());
  // Each residual block: two Linear(H, H) + LeakyReLU, with a skip (official MLPBlock).
  for (int64_t b = 0; b < o.n_blocks() * 2; ++b) {
    actor_->push_back(torch::nn::Linear(H, H));
    critic_->push_back(torch::nn::Linear(H, H));
  }
  actor_out_ = register_module("actor_out", torch::nn::Linear(H, 2 * o.z_dim()));
  critic_out_ = register_module("critic_out", torch::nn::Linear(H, 1));
}

torch::Tensor GammaPolicyImpl::mlp(torch::nn::ModuleList& blocks, const torch::Tensor& h0) {
  auto h = h0;
  for (size_t b = 0; b + 1 < blocks->size(); b += 2) {
    auto y = torch::leaky_relu(blocks[b]->as<torch::nn::Linear>()->forward(h));
    y = torch::leaky_relu(blocks[b + 1]->as<torch::nn::Linear>()->forward(y));
    h = h + y;
  }
  return h;
}

PolicyOutput GammaPolicyImpl::forward(const torch::Tensor& states) {
  auto h = std::get<1>(gru_->forward(states)).select(0, 0);  // final hidden [N,H]
  PolicyOutput out;
  auto a = actor_out_->forward(mlp(actor_, h));
  const int64_t Z = options.z_dim();
  out.mu = a.narrow(1, 0, Z);
  out.logvar_raw = a.narrow(1, Z, Z);
  out.logvar = out.logvar_raw.clamp(options.min_logvar(), options.max_logvar());
  out.value = critic_out_->forward(mlp(critic_, h)).squeeze(1);
  return out;
}

torch::Tensor gaussianLogProb(const torch::Tensor& z, const torch::Tensor& mu,
                              const torch::Tensor& logvar) {
  auto d = z - mu;
  return (-0.5 * (d * d * torch::exp(-logvar) + logvar + std::log(2 * M_PI))).sum(1);
}

}  // namespace gm
