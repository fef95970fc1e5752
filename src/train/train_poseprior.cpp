// The pose-prior trainer: a VAE over standardised 63-number body poses of the prepared
// primitives; the standardisation statistics are buffers of the model (in checkpoints).
#include <torch/types.h>

#include <memory>

#include "core/dist.h"
#include "core/error.h"
#include "data/dataset.h"
#include "train/dataset_trainer.h"
#include "train/losses.h"
#include "train/trainers.h"

namespace gm {

PosePrior buildPosePrior(const TrainPosePriorConfig& c) {
  return PosePrior(posePriorOptionsFor(c));
}

namespace {

torch::Tensor poses(const PrimitiveBatch& b) {
  return b.params.narrow(2, 6, 63).reshape({-1, 63});
}

class PosePriorTrainer : public DatasetTrainer {
 public:
  explicit PosePriorTrainer(const TrainPosePriorConfig& c) : c_(c) {
    openData(c.data, {}, c.optim.batch_size, "primitives");
    model_ = buildPosePrior(c);
    // Standardisation from the training poses (sum and sum of squares, in chunks).
    torch::Tensor s = torch::zeros({63}, torch::kDouble), s2 = torch::zeros({63}, torch::kDouble);
    int64_t n = 0;
    for (int64_t i = 0; i < train_->size(); i += 1024) {
      std::vector<int64_t> idx;
      for (int64_t k = i; k < std::min(train_->size(), i + 1024); ++k) idx.push_back(k);
      auto p = poses(train_->get(idx)).to(torch::kDouble);
      s += p.sum(0);
      s2 += (p * p).sum(0);
      n += p.size(0);
    }
    auto mean = s / n;
    auto var = (s2 / n - mean * mean).clamp_min(0);
    model_->setNormalization(mean.to(torch::kFloat), var.sqrt().to(torch::kFloat));
  }
  std::string kind() const override { return "poseprior"; }
  std::string network() const override { return optionsYaml(model_->options); }
  torch::nn::Module& module() override { return *model_; }

 private:
  StepLoss loss(const PrimitiveSet& ds, const std::vector<int64_t>& idx) override {
    auto p = poses(ds.get(idx));
    auto out = model_->forward(p);
    auto rec = dist::shardShare((out.pose - p).abs().mean());  // shares: dist.h
    auto kld = dist::shardShare(gaussianKld(out.mu, out.logvar));
    StepLoss s;
    s.total = rec + c_.weight_kld * kld;
    s.terms = {
        {"loss", s.total.item<double>()}, {"rec", rec.item<double>()}, {"kld", kld.item<double>()}};
    s.samples = p.size(0);
    return s;
  }

  TrainPosePriorConfig c_;
  PosePrior model_{nullptr};
};

}  // namespace

TrainResult trainPosePrior(const TrainPosePriorConfig& c, const TrainFlags& f) {
  torch::manual_seed(c.optim.seed);  // weight initialisation follows the seed too
  PosePriorTrainer t(c);
  return runTraining(t, {c.optim, c.output_dir, toYaml(c), f});
}

}  // namespace gm
