#pragma once
// Loss terms of GAMMA's trainers, as named results.
#include <ATen/core/Tensor.h>

namespace gm {

// KL(N(mu, exp(logvar)) || N(0, I)), averaged over batch and latent dimensions (as the
// official code does), and the robust version Psi(s) = sqrt(1 + s^2) - 1 of paper Eq. 1.
at::Tensor gaussianKld(const at::Tensor& mu, const at::Tensor& logvar);
at::Tensor robustKld(const at::Tensor& kld);

struct PredictorLossWeights {
  double rec = 1.0, td = 3.0, kld = 1.0;
  bool robust = true;
};

struct PredictorLoss {
  at::Tensor total, rec, td, kld;  // kld after Psi when robust
  at::Tensor contact;              // the trainer's prior-contact term; undefined when off
};

// y, y_rec: [B,T,D]. rec = mean |Y - Y_rec|; td = mean |dY - dY_rec| over time.
PredictorLoss predictorLoss(const at::Tensor& y, const at::Tensor& y_rec, const at::Tensor& mu,
                            const at::Tensor& logvar, const PredictorLossWeights& w);

// Learning-rate factor of the official 'lambda' schedule: 1 for epochs < fix, then
// 1 - (epoch - fix) / (num_epochs - fix + 1). `epoch` counts from 0.
double lrFactor(int epoch, int num_epochs, int num_epochs_fix);

}  // namespace gm
