#include "models/body_regressor.h"

#include <torch/nn/functional/activation.h>

#include "core/rotation.h"

namespace gm {

BodyRegressorImpl::BodyRegressorImpl(const BodyRegressorOptions& o) : options(o) {
  const int64_t H = o.h_dim();
  in_ = register_module("fc_in", torch::nn::Linear(o.in_dim() + kEstimate + o.num_betas(), H));
  blocks_ = register_module("blocks", torch::nn::ModuleList());
  for (int64_t b = 0; b < o.n_blocks(); ++b) {
    blocks_->push_back(torch::nn::Linear(H, H));
    blocks_->push_back(torch::nn::Linear(H, H));
  }
  out_ = register_module("fc_out", torch::nn::Linear(H, kEstimate));
}

torch::Tensor BodyRegressorImpl::forward(const torch::Tensor& markers, const torch::Tensor& betas) {
  const int64_t N = markers.size(0), M = options.in_dim();
  // fc_in reads [markers, estimate, betas]; markers and betas stay the same over the
  // recursions, so their part is multiplied once, and the first estimate (zeros) not at all.
  const auto& w = in_->weight;  // [H, M + kEstimate + num_betas]
  auto fixed = torch::addmm(in_->bias, markers, w.narrow(1, 0, M).t())
                   .addmm(betas, w.narrow(1, M + kEstimate, options.num_betas()).t());
  const auto w_est = w.narrow(1, M, kEstimate).t();
  // Without gradients (synthesis) the blocks run in place in two scratch buffers: the
  // same products, without 60 allocations and copies per call.
  const bool in_place = !torch::GradMode::is_enabled();
  torch::Tensor est, y1, y2;
  if (in_place) y1 = torch::empty_like(fixed), y2 = torch::empty_like(fixed);
  for (int64_t r = 0; r < options.n_recur(); ++r) {
    auto h = r == 0 ? (in_place ? fixed.clone() : fixed) : torch::addmm(fixed, est, w_est);
    for (size_t b = 0; b < blocks_->size(); b += 2) {
      const auto& l1 = blocks_[b]->as<torch::nn::Linear>();
      const auto& l2 = blocks_[b + 1]->as<torch::nn::Linear>();
      if (in_place) {
        torch::addmm_out(y1, l1->bias, h, l1->weight.t()).relu_();
        torch::addmm_out(y2, l2->bias, y1, l2->weight.t()).relu_();
        h.add_(y2);
      } else {
        auto y = torch::relu(l1->forward(h));
        y = torch::relu(l2->forward(y));
        h = h + y;  // residual block
      }
    }
    est = r == 0 ? out_->forward(h) : est + out_->forward(h);
  }
  auto transl = est.narrow(1, 0, 3);
  auto rot6 = est.narrow(1, 3, 22 * 6).reshape({N, 22, 6});
  auto aa = rot::matrixToAa(rot::cont6dToMatrix(rot6)).reshape({N, 66});
  auto hands = est.narrow(1, 3 + 132, 24);
  return torch::cat({transl, aa, hands}, 1);
}

}  // namespace gm
