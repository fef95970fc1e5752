#pragma once
// The trained networks and body models one inference run uses, loaded from the
// checkpoints named in a `models:` section. Each network is rebuilt from the training
// config stored in its checkpoint, so a checkpoint is all a user has to point at.
#include <map>
#include <string>
#include <vector>

#include "body/body_config.h"
#include "body/body_model.h"
#include "body/marker_set.h"
#include "infer/infer_config.h"
#include "models/body_regressor.h"
#include "models/marker_predictor.h"
#include "models/pose_prior.h"

namespace gm {

class InferenceModels {
 public:
  // Loads what the config names; `need_pose_prior` makes a missing pose prior an error.
  // Body models are loaded for every gender that has a regressor.
  static InferenceModels load(const ModelsConfig& models, const BodyModelConfig& body,
                              const std::string& markers_path, bool need_pose_prior);

  // The 1- or 2-frame marker predictor; ConfigError naming the key if it was not given.
  MarkerPredictor& predictor(int t_his);
  bool hasPredictor(int t_his) const;
  BodyRegressor& regressor(Gender g);
  const BodyModel& body(Gender g) const;
  bool hasGender(Gender g) const { return regressors_.count(g) > 0; }
  PosePrior& posePrior();
  bool hasPosePrior() const { return !pose_prior_.is_empty(); }

  const MarkerSet& markers() const { return markers_; }
  int64_t numMarkers() const { return markers_.size(); }
  int64_t zDim() const;  // latent size of the predictors
  // Replaces a predictor (evaluation variants swap models, keep bodies and regressors);
  // the checkpoint already loaded for t_his is not read again.
  void setPredictor(int t_his, const std::string& checkpoint);

 private:
  MarkerPredictor p1_{nullptr}, p2_{nullptr};
  std::string p1_path_, p2_path_;  // checkpoints behind p1_, p2_
  std::map<Gender, BodyRegressor> regressors_;
  std::map<Gender, BodyModel> bodies_;
  PosePrior pose_prior_{nullptr};
  MarkerSet markers_;
};

}  // namespace gm
