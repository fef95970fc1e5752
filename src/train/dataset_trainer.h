#pragma once
// A Trainer over prepared datasets: draws training batches from `train_` (the `train`
// file and any `mix` files) and validates on all of `val_` with the same loss, so each
// trainer only writes loss().
#include <memory>

#include "core/error.h"
#include "data/dataset.h"
#include "train/trainer.h"

namespace gm {

class DatasetTrainer : public Trainer {
 public:
  int64_t trainSize() const override { return train_->size(); }
  StepLoss step(const std::vector<int64_t>& idx) override { return loss(*train_, idx); }
  std::vector<std::pair<std::string, double>> validate() override {
    return averageTerms(val_->size(), val_batch_,
                        [&](const std::vector<int64_t>& idx) { return loss(*val_, idx); });
  }

 protected:
  // Opens both splits; `what` names the data in errors about an empty split.
  void openData(const TrainDataConfig& d, const PrimitiveDatasetOptions& o, int64_t val_batch,
                const std::string& what) {
    std::vector<PrimitiveSet::Part> parts = {{d.train, 1.0}};
    for (const auto& m : d.mix) parts.push_back({m.file, m.weight});
    for (auto& p : parts) p.fast_speed = d.fast_speed, p.fast_repeat = d.fast_repeat;
    train_ = std::make_unique<PrimitiveSet>(parts, o);
    val_ = std::make_unique<PrimitiveSet>(std::vector<PrimitiveSet::Part>{{d.val, 1.0}}, o);
    if (train_->size() == 0) throw IoError(d.train + ": no " + what + " to train on");
    if (val_->size() == 0) throw IoError(d.val + ": no " + what + " to validate on");
    if (val_->numMarkers() != train_->numMarkers())
      throw IoError(d.val + ": marker count differs from " + d.train);
    val_batch_ = val_batch;
  }
  virtual StepLoss loss(const PrimitiveSet& ds, const std::vector<int64_t>& idx) = 0;

  std::unique_ptr<PrimitiveSet> train_, val_;
  int64_t val_batch_ = 64;
};

}  // namespace gm
