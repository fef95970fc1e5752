#pragma once
// Loaders over prepared primitive datasets (docs/datasets.md) for the trainers:
// 10-frame primitives (predictor seed/future pairs, regressor batches per gender) and
// 100-frame clips for rollout training. Small files are held in memory; larger ones
// are read per batch with HDF5 hyperslabs.
#include <ATen/core/Tensor.h>

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace gm {

class H5Reader;

struct PrimitiveBatch {
  at::Tensor markers;        // [B,F,K,3] canonical
  at::Tensor joints;         // [B,F,22,3]
  at::Tensor params;         // [B,F,93]
  at::Tensor betas;          // [B,nb]
  at::Tensor gender;         // [B] int64: male 0, female 1, neutral 2
  at::Tensor transf_rotmat;  // [B,3,3] canonical -> world
  at::Tensor transf_transl;  // [B,3]

  // Marker features [B,t,K*3] of the first t_his frames (the seed X) and of the rest (Y).
  at::Tensor seed(int t_his) const;
  at::Tensor future(int t_his) const;
};

struct PrimitiveDatasetOptions {
  std::string group = "primitives";  // "primitives" (10 frames) or "clips" (100 frames)
  int gender = -1;                   // -1 all, else only this gender code
  int64_t memory_limit_mb = 2048;    // larger files are read per batch
};

class PrimitiveDataset {
 public:
  PrimitiveDataset(const std::string& path, const PrimitiveDatasetOptions& opts = {});
  ~PrimitiveDataset();
  int64_t size() const { return static_cast<int64_t>(rows_.size()); }
  int64_t frames() const { return frames_; }
  int64_t numMarkers() const { return markers_; }
  bool inMemory() const { return in_memory_; }
  // Windows `indices` (positions in this, possibly gender-filtered, dataset).
  PrimitiveBatch get(const std::vector<int64_t>& indices) const;
  // Per row: the pelvis's horizontal displacement from the first to the last frame over
  // that time [m/s] (prepared data is at kDataFps).
  std::vector<float> pelvisSpeeds() const;
  // Per row: the row of /sources it was cut from and its first frame there (the schema's
  // `source` and `frame_start`; empty if the file lacks either), so that consecutive windows
  // of one clip can be told apart from a clip boundary.
  struct Origin {
    int32_t source = -1, frame_start = -1;
  };
  std::vector<Origin> origins() const;

 private:
  std::unique_ptr<H5Reader> reader_;
  std::string group_;
  std::vector<int64_t> rows_;  // file rows selected by the gender filter
  int64_t frames_ = 0, markers_ = 0, betas_ = 0;
  bool in_memory_ = false;
  std::vector<float> m_, j_, p_, b_, r_, t_;
  std::vector<int32_t> g_;
};

// The rows a trainer draws from: one prepared file, or several mixed with weights
// (TrainDataConfig::mix). Part p contributes round(weight_p x size_p) rows (at least one):
// weight 1 every row once, below 1 an evenly spaced subset, above 1 rows repeated. Rows
// whose pelvis speed is at least fast_speed [m/s] (0: off) then count fast_repeat times:
// the rare running primitives drawn as often as a larger share of the data would be.
class PrimitiveSet {
 public:
  struct Part {
    std::string path;
    double weight = 1;
    double fast_speed = 0;
    int fast_repeat = 1;
  };
  PrimitiveSet(const std::vector<Part>& parts, const PrimitiveDatasetOptions& opts = {});
  ~PrimitiveSet();
  int64_t size() const { return static_cast<int64_t>(map_.size()); }
  int64_t numMarkers() const;
  // Rows `indices` in the given order, gathered from their parts.
  PrimitiveBatch get(const std::vector<int64_t>& indices) const;

 private:
  std::vector<std::unique_ptr<PrimitiveDataset>> parts_;
  std::vector<std::pair<int, int64_t>> map_;  // row -> (part, row in part)
};

// Shuffled mini-batches over n items; the same seed gives the same order every run.
class BatchSampler {
 public:
  BatchSampler(int64_t n, int64_t batch, uint64_t seed, bool drop_last = true);
  // The batches of the next epoch.
  std::vector<std::vector<int64_t>> epoch();

 private:
  int64_t n_, batch_;
  bool drop_last_;
  std::mt19937_64 rng_;
};

}  // namespace gm
