#pragma once
// Networks from checkpoints (models/checkpoint.h), ready for inference: float weights,
// eval mode, no gradients. Options come from the file's `network` key; files written
// before that key existed (e.g. the shipped models/default) carry only the training
// config, from which the options are read as the trainers built them. Sizes that must match the
// caller's marker set or predictor are checked, with an error naming the file.
#include <cstdint>
#include <string>

#include "models/body_regressor.h"
#include "models/gamma_policy.h"
#include "models/marker_predictor.h"
#include "models/pose_prior.h"

namespace gm {

class OptionsYaml;

// Every option of each network, in a fixed order (checkpoint `network` key).
void visitOptions(OptionsYaml& y, MarkerPredictorOptions& o);
void visitOptions(OptionsYaml& y, BodyRegressorOptions& o);
void visitOptions(OptionsYaml& y, PosePriorOptions& o);
void visitOptions(OptionsYaml& y, GammaPolicyOptions& o);
template <typename Options>
std::string optionsYaml(Options o);

MarkerPredictor loadMarkerPredictor(const std::string& path, int64_t num_markers);
// `gender`: the body the regressor was trained for (male | female | neutral).
BodyRegressor loadBodyRegressor(const std::string& path, int64_t num_markers,
                                std::string* gender = nullptr);
PosePrior loadPosePrior(const std::string& path);
// z_dim: the predictors' latent size, which the policy's actions must have.
GammaPolicy loadGammaPolicy(const std::string& path, int64_t num_markers, int64_t z_dim);

}  // namespace gm
