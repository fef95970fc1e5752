#pragma once
// `gamma train predictor|regressor|poseprior`: build the model from its config, wire
// it to the prepared datasets, and run the shared training loop.
#include <string>

#include "models/body_regressor.h"
#include "models/load.h"
#include "models/marker_predictor.h"
#include "models/pose_prior.h"
#include "train/train_config.h"
#include "train/trainer.h"

namespace gm {

// Models exactly as the trainers build them (marker count and frames from the data).
MarkerPredictor buildPredictor(const TrainPredictorConfig& c, int64_t num_markers,
                               int64_t primitive_frames);
BodyRegressor buildRegressor(const TrainRegressorConfig& c, int64_t num_markers);
PosePrior buildPosePrior(const TrainPosePriorConfig& c);

TrainResult trainPredictor(const TrainPredictorConfig& c, const TrainFlags& f = {});
TrainResult trainRegressor(const TrainRegressorConfig& c, const TrainFlags& f = {});
TrainResult trainPosePrior(const TrainPosePriorConfig& c, const TrainFlags& f = {});

}  // namespace gm
