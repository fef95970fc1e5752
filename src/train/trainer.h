#pragma once
// The training loop shared by all trainers: Adam with GAMMA's constant-then-linear
// learning-rate schedule, optional gradient clipping, validation every epoch, a progress
// line per epoch, a CSV log, a PNG of the loss curves, and atomic checkpoints holding
// weights, optimizer state, epoch, seed and the resolved config. Batches and sampling
// noise are derived from (seed, epoch), so `resume` reaches the uninterrupted result.
#include <torch/nn/module.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "models/checkpoint.h"  // the file format the loop writes
#include "train/train_config.h"

namespace torch::optim {
class Optimizer;
}

namespace gm {

struct StepLoss {
  torch::Tensor total;  // with gradient
  // For the log. Under data-parallel training each rank's share (dist::shardShare): the
  // training loop sums them over ranks; with one rank they are the batch's values.
  std::vector<std::pair<std::string, double>> terms;
  int64_t samples = 0;
};

class Trainer {
 public:
  virtual ~Trainer() = default;
  virtual std::string kind() const = 0;  // "predictor", "regressor", "poseprior"
  virtual torch::nn::Module& module() = 0;
  // The network's options as the checkpoint stores them (optionsYaml() in models/load.h).
  virtual std::string network() const = 0;
  virtual int64_t trainSize() const = 0;  // items the sampler draws from
  virtual StepLoss step(const std::vector<int64_t>& batch) = 0;
  // Validation terms (no gradient); must include "loss".
  virtual std::vector<std::pair<std::string, double>> validate() = 0;
};

struct TrainFlags {
  bool resume = false;    // continue from <output_dir>/checkpoints/last.pt
  std::string init_from;  // start from these weights (fine-tuning)
  bool quiet = false;     // no progress lines (tests)
  int stop_after = -1;    // stop after this many epochs in this call (-1 = run to the end)
};

struct TrainOptions {
  OptimConfig optim;
  std::string output_dir;
  std::string config_yaml;  // the resolved config, stored in checkpoints and next to them
  TrainFlags flags;
};

// Averages of the step terms over all n items in batches, weighted by batch size (no
// gradient): the validation pass of every trainer.
std::vector<std::pair<std::string, double>> averageTerms(
    int64_t n, int64_t batch, const std::function<StepLoss(const std::vector<int64_t>&)>& loss);

struct TrainResult {
  int epochs_run = 0;  // in this call
  std::vector<std::pair<std::string, double>> last_train, last_val;
  double samples_per_s = 0;  // of the whole group under data-parallel training
  std::string checkpoint, log_csv, plot_png;
  // Data-parallel traffic of this call (zeros for one rank): the collectives of training
  // (gradients with the loss-term shares, the robust KLD's global mean) and validation,
  // not the start broadcast.
  int ranks = 1;
  int64_t steps = 0;
  double collective_seconds = 0;
  int64_t collective_bytes = 0;
  // Where this rank's training steps spent their time, summed over the steps (seconds):
  // data and forward, backward, the gradient sum over ranks, the optimizer.
  struct Phases {
    double forward = 0, backward = 0, reduce = 0, update = 0;
  } phase;
};

TrainResult runTraining(Trainer& trainer, const TrainOptions& options);

// Data parallel (core/dist.h; a no-op for one rank): rank 0's parameters and buffers to
// every rank. The gradients are summed by a GradientReducer (train/grad_reducer.h).
void broadcastModule(torch::nn::Module& module);

}  // namespace gm
