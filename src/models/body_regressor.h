#pragma once
// GAMMA's body regressor (paper 3.2.1, official MoshRegressor): per frame, markers and
// betas -> the 93 body parameters, by a residual MLP applied recursively from a zero
// estimate, with rotations as 6D inside. One model per gender.
#include <torch/nn/module.h>
#include <torch/nn/modules/container/modulelist.h>
#include <torch/nn/modules/linear.h>
#include <torch/nn/pimpl.h>

#include <string>

namespace gm {

struct BodyRegressorOptions {
  TORCH_ARG(int64_t, in_dim) = 201;  // 67 markers x 3
  TORCH_ARG(int64_t, num_betas) = 10;
  TORCH_ARG(int64_t, h_dim) = 128;
  TORCH_ARG(int64_t, n_blocks) = 10;
  TORCH_ARG(int64_t, n_recur) = 3;
  // The body it is trained for (male | female | neutral): a regressor serves one gender.
  TORCH_ARG(std::string, gender) = "neutral";
};

class BodyRegressorImpl : public torch::nn::Module {
 public:
  explicit BodyRegressorImpl(const BodyRegressorOptions& options = {});
  // markers [N,in_dim], betas [N,num_betas] -> params [N,93] (axis-angle, GAMMA layout).
  torch::Tensor forward(const torch::Tensor& markers, const torch::Tensor& betas);

  BodyRegressorOptions options;
  static constexpr int64_t kEstimate = 3 + 22 * 6 + 24;  // transl, 6D x 22, hand PCA = 159

 private:
  torch::nn::Linear in_{nullptr}, out_{nullptr};
  torch::nn::ModuleList blocks_{nullptr};
};
TORCH_MODULE(BodyRegressor);

}  // namespace gm
