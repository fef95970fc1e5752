#pragma once
// Data-parallel gradient sums that overlap with backward (core/dist.h), as PyTorch's
// DistributedDataParallel does: every parameter's gradient is a slice of one flat buffer,
// laid out in the reverse order of registration (about the order in which backward
// finishes them); the buffer is cut into buckets of contiguous slices, and a hook on each
// parameter's gradient accumulator starts the all-reduce of its bucket as soon as the
// bucket's last gradient is final, while backward goes on with the earlier layers.
// Buckets start in index order on every rank (a bucket whose gradients are done waits for
// the ones before it), so the collectives match across ranks whatever backward visits.
// No copies: the optimizer reads the summed slices in place.
#include <ATen/core/Tensor.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace torch::nn {
class Module;
}

namespace gm {

class GradientReducer {
 public:
  // `values`: how many extra numbers (e.g. loss-term shares) travel with the last bucket.
  // The module's parameters must share one dtype. bucket_bytes <= 0: bucketBytes().
  GradientReducer(torch::nn::Module& module, int64_t values = 0, int64_t bucket_bytes = 0);
  ~GradientReducer();
  GradientReducer(const GradientReducer&) = delete;
  GradientReducer& operator=(const GradientReducer&) = delete;

  // Before backward: zeroes every gradient (in place of optimizer.zero_grad()) and writes
  // `values` (at most the constructor's count) into their slots.
  void begin(const std::vector<std::pair<std::string, double>>& values = {});
  // After backward: starts the buckets not yet started, waits for all, and reads the
  // summed values back into `values`.
  void finish(std::vector<std::pair<std::string, double>>* values = nullptr);

  int64_t numBuckets() const;
  // Of the last finished step: how many buckets started while backward was still running
  // (the rest started in finish()).
  int64_t startedDuringBackward() const;
  // The bucket size: 4 MiB, or GAMMA_DIST_BUCKET_KB (1 .. 1048576; ConfigError else).
  // Every all-reduce has a fixed cost of thread hand-offs, and Gloo's threads take CPU
  // from backward, so small buckets lose; a few MiB let the first buckets overlap
  // backward without paying that cost often (the figures: docs/training.md).
  static int64_t bucketBytes();

 private:
  struct State;
  std::shared_ptr<State> s_;  // shared with the hooks
};

}  // namespace gm
