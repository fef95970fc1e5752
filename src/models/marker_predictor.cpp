#include "models/marker_predictor.h"

#include <torch/nn/modules/activation.h>

#include "core/dist.h"
#include "core/error.h"

namespace gm {
namespace {

// The official MLP applies tanh after every layer, the last one included.
torch::nn::Sequential tanhMlp(int64_t in, const std::vector<int64_t>& dims) {
  torch::nn::Sequential s;
  for (int64_t d : dims) {
    s->push_back(torch::nn::Linear(in, d));
    s->push_back(torch::nn::Tanh());
    in = d;
  }
  return s;
}

}  // namespace

torch::Tensor goalFeatures(const torch::Tensor& seed, const torch::Tensor& goal) {
  const int64_t B = seed.size(0), t = seed.size(1), D = seed.size(2);
  auto d = goal.reshape({B, 1, 1, 3}) - seed.reshape({B, t, D / 3, 3});
  return (d / d.norm(2, -1, true).clamp_min(1e-6)).reshape({B, t, D});
}

MarkerPredictorImpl::MarkerPredictorImpl(const MarkerPredictorOptions& o) : options(o) {
  const int64_t D = o.in_dim(), H = o.h_dim(), Z = o.z_dim();
  x_enc_ = register_module(
      "x_enc", torch::nn::GRU(torch::nn::GRUOptions(D + o.goal_dim(), H).batch_first(true)));
  e_rnn_ = register_module("e_rnn", torch::nn::GRU(torch::nn::GRUOptions(D, H).batch_first(true)));
  e_mlp_ = register_module("e_mlp", tanhMlp(2 * H, o.hdims_mlp()));
  e_mu_ = register_module("e_mu", torch::nn::Linear(o.hdims_mlp().back(), Z));
  e_logvar_ = register_module("e_logvar", torch::nn::Linear(o.hdims_mlp().back(), Z));
  std::vector<int64_t> dd = o.hdims_mlp();
  dd.push_back(H);
  drnn_mlp_ = register_module("drnn_mlp", tanhMlp(H, dd));
  d_rnn_ = register_module("d_rnn", torch::nn::GRUCell(torch::nn::GRUCellOptions(H + Z + D, H)));
  d_mlp_ = register_module("d_mlp", tanhMlp(H, o.hdims_mlp()));
  d_out_ = register_module("d_out", torch::nn::Linear(o.hdims_mlp().back(), D));
}

torch::Tensor MarkerPredictorImpl::encodeSeed(const torch::Tensor& x, const torch::Tensor& goal) {
  GAMMA_CHECK(goal.defined() == (options.goal_dim() > 0),
              options.goal_dim() > 0
                  ? "this predictor is goal-conditioned (g-CVAE): a goal is required"
                  : "this predictor takes no goal");
  auto out = x_enc_->forward(goal.defined() ? torch::cat({x, goal}, -1) : x);
  return std::get<1>(out).squeeze(0);  // final hidden state [B,H]
}

PredictorOutput MarkerPredictorImpl::forward(const torch::Tensor& x, const torch::Tensor& y,
                                             const torch::Tensor& goal) {
  auto hx = encodeSeed(x, goal);
  auto hy = std::get<1>(e_rnn_->forward(y)).squeeze(0);
  auto h = e_mlp_->forward(torch::cat({hx, hy}, -1));
  auto mu = e_mu_->forward(h), logvar = e_logvar_->forward(h);
  // This rank's rows of the whole batch's noise under data-parallel training.
  auto z = mu + dist::shardRandn(mu.sizes().vec()) * torch::exp(0.5 * logvar);
  PredictorOutput out;
  out.mu = mu;
  out.logvar = logvar;
  out.y = decodeFrom(hx, x, z);  // the seed is encoded once
  return out;
}

torch::Tensor MarkerPredictorImpl::decode(const torch::Tensor& x, const torch::Tensor& z,
                                          const torch::Tensor& goal) {
  GAMMA_CHECK(x.size(0) > 0 && z.size(0) % x.size(0) == 0, "decode: the latents (", z.size(0),
              " rows) must be a whole number of runs per seed (", x.size(0), " seeds)");
  return decodeFrom(encodeSeed(x, goal), x, z);
}

// The decoder GRU cell written out (gates r, z, n as in torch::nn::GRUCell) so that the
// parts of its input that do not change over the frames are multiplied once: the seed's
// encoding (once per seed, shared by its runs of latents) and z (once per row); only the
// previous frame's markers change from frame to frame. About a third of the decoder's
// multiply-adds (docs/benchmarks.md, synthesis).
torch::Tensor MarkerPredictorImpl::decodeFrom(const torch::Tensor& hx, const torch::Tensor& x,
                                              const torch::Tensor& z) {
  const int64_t H = options.h_dim(), Z = options.z_dim(), D = options.in_dim();
  const int64_t r = z.size(0) / hx.size(0);
  auto perRow = [r](const torch::Tensor& a) { return r == 1 ? a : a.repeat_interleave(r, 0); };
  const auto& w_ih = d_rnn_->weight_ih;  // [3H, H+Z+D]: seed encoding, z, previous frame
  const auto& b_ih = d_rnn_->bias_ih;
  auto gi_seed = torch::matmul(hx, w_ih.narrow(1, 0, H).t());
  if (b_ih.defined()) gi_seed = gi_seed + b_ih;
  auto gi_const = torch::addmm(perRow(gi_seed), z, w_ih.narrow(1, H, Z).t());
  const auto w_prev = w_ih.narrow(1, H + Z, D).t(), w_hh = d_rnn_->weight_hh.t();
  const auto& b_hh = d_rnn_->bias_hh;
  auto h = perRow(drnn_mlp_->forward(hx));
  auto prev = perRow(x.select(1, x.size(1) - 1));
  std::vector<torch::Tensor> frames;
  frames.reserve(options.t_pred());
  for (int64_t t = 0; t < options.t_pred(); ++t) {
    auto gi = torch::addmm(gi_const, prev, w_prev).chunk(3, 1);
    auto gh_all = torch::matmul(h, w_hh);
    if (b_hh.defined()) gh_all = gh_all + b_hh;
    auto gh = gh_all.chunk(3, 1);
    auto reset = torch::sigmoid(gi[0] + gh[0]);
    auto update = torch::sigmoid(gi[1] + gh[1]);
    auto cand = torch::tanh(gi[2] + reset * gh[2]);
    h = cand + update * (h - cand);  // (1 - update) * cand + update * h
    auto y = d_out_->forward(d_mlp_->forward(h));
    if (options.residual()) y = y + prev;
    frames.push_back(y);
    prev = y;
  }
  return torch::stack(frames, 1);
}

}  // namespace gm
