#pragma once
// The configs of `gamma train predictor | regressor | poseprior`; read, emitted and
// documented by the Section calls in train_config.cpp (core/config_section.h).
#include <cstdint>
#include <string>
#include <vector>

#include "body/body_config.h"

namespace gm {

// Optimisation settings shared by the trainers (section `optim:`).
struct OptimConfig {
  double learning_rate = 5e-4;
  int batch_size = 64;
  int num_epochs = 300;
  int num_epochs_fix = 60;
  double grad_clip = 0;
  int save_every = 30;
  uint64_t seed = 0;
};

// Prepared datasets a trainer reads (section `data:`).
struct TrainDataConfig {
  std::string train;
  std::string val;
  struct Mix {
    std::string file;
    double weight = 1;
  };
  std::vector<Mix> mix;
  double fast_speed = 0;  // [m/s] training rows at least this fast (0: off) ...
  int fast_repeat = 1;    // ... count this many times
};

// `gamma train predictor`: the marker-predictor CVAE (paper Eq. 1).
struct TrainPredictorConfig {
  TrainDataConfig data;
  std::string output_dir;
  int t_his = 1;
  int h_dim = 256;
  int z_dim = 128;
  bool residual = true;
  double weight_rec = 1.0;
  double weight_td = 3.0;
  double weight_kld = 1.0;
  bool robust_kld = true;
  double weight_contact = 0;      // ours: 1 - Eq. 11 on decodes of prior latents (0: off)
  double contact_latent_std = 1;  // those latents ~ N(0, std^2 I)
  bool rollout = false;
  int max_rollout = 8;
  bool goal_cond = false;
  double goal_max_distance = 10;
  OptimConfig optim;
};

// `gamma train regressor`: markers -> body parameters with the FK loss (paper Eq. 2).
struct TrainRegressorConfig {
  TrainDataConfig data;
  BodyModelConfig body;
  std::string gender = "male";
  std::string output_dir;
  int h_dim = 128;
  int n_blocks = 10;
  int n_recur = 3;
  double weight_rec = 1.0;
  double weight_hand = 0.01;
  double weight_pose = 0;  // ours: L1 of the body-pose rotation matrices against the data's
  OptimConfig optim{.learning_rate = 3e-4,
                    .batch_size = 16,
                    .num_epochs = 100,
                    .num_epochs_fix = 20,
                    .grad_clip = 0,
                    .save_every = 10,
                    .seed = 0};
};

// `gamma train poseprior`: the VAE over body poses (VPoser's role).
struct TrainPosePriorConfig {
  TrainDataConfig data;
  std::string output_dir;
  int h_dim = 512;
  int z_dim = 32;
  double weight_kld = 0.005;
  OptimConfig optim{.learning_rate = 1e-3,
                    .batch_size = 64,
                    .num_epochs = 100,
                    .num_epochs_fix = 20,
                    .grad_clip = 0,
                    .save_every = 10,
                    .seed = 0};
};

TrainPredictorConfig loadTrainPredictorConfig(const std::string& path);
TrainRegressorConfig loadTrainRegressorConfig(const std::string& path);
TrainPosePriorConfig loadTrainPosePriorConfig(const std::string& path);
// The same from YAML text; `origin` names it in errors and anchors relative paths.
TrainPredictorConfig loadTrainPredictorConfigText(const std::string& text,
                                                  const std::string& origin);
std::string toYaml(const TrainPredictorConfig& c);
std::string toYaml(const TrainRegressorConfig& c);
std::string toYaml(const TrainPosePriorConfig& c);

struct MarkerPredictorOptions;
struct BodyRegressorOptions;
struct PosePriorOptions;

// The network options a training config gives (marker count and frames from the data).
MarkerPredictorOptions predictorOptionsFor(const TrainPredictorConfig& c, int64_t num_markers,
                                           int64_t primitive_frames);
BodyRegressorOptions regressorOptionsFor(const TrainRegressorConfig& c, int64_t num_markers);
PosePriorOptions posePriorOptionsFor(const TrainPosePriorConfig& c);

}  // namespace gm
