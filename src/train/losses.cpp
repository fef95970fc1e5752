#include "train/losses.h"

#include <ATen/ATen.h>

#include <algorithm>

#include "core/dist.h"

namespace gm {

at::Tensor gaussianKld(const at::Tensor& mu, const at::Tensor& logvar) {
  auto t = -1.0 - logvar + mu * mu + logvar.exp();
  // An empty batch (a data-parallel rank without rows) contributes 0, not NaN.
  return 0.5 * (t.numel() ? t.mean() : t.sum());
}

at::Tensor robustKld(const at::Tensor& kld) {
  return (1.0 + kld * kld).sqrt() - 1.0;
}

PredictorLoss predictorLoss(const at::Tensor& y, const at::Tensor& y_rec, const at::Tensor& mu,
                            const at::Tensor& logvar, const PredictorLossWeights& w) {
  PredictorLoss l;
  // Under data-parallel training every term is this rank's share of the global batch's
  // (summed over ranks by the trainer); the KLD takes its global mean first, as the robust
  // transform is nonlinear in it.
  l.rec = dist::shardShare((y - y_rec).abs().mean());
  const int64_t T = y.size(1);
  if (T > 1) {
    auto dy = y.narrow(1, 1, T - 1) - y.narrow(1, 0, T - 1);
    auto dr = y_rec.narrow(1, 1, T - 1) - y_rec.narrow(1, 0, T - 1);
    l.td = dist::shardShare((dy - dr).abs().mean());
  } else {
    l.td = at::zeros({}, y.options());
  }
  auto kld = gaussianKld(mu, logvar);
  l.kld = w.robust ? dist::asShare(robustKld(dist::shardMean(kld))) : dist::shardShare(kld);
  l.total = w.rec * l.rec + w.td * l.td + w.kld * l.kld;
  return l;
}

double lrFactor(int epoch, int num_epochs, int num_epochs_fix) {
  return 1.0 -
         std::max(0, epoch - num_epochs_fix) / static_cast<double>(num_epochs - num_epochs_fix + 1);
}

}  // namespace gm
