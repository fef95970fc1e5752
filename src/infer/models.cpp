#include "infer/models.h"

#include "body/body_loading.h"
#include "core/error.h"
#include "models/load.h"

namespace gm {

InferenceModels InferenceModels::load(const ModelsConfig& mc, const BodyModelConfig& body,
                                      const std::string& markers_path, bool need_pose_prior) {
  InferenceModels r;
  r.markers_ = loadMarkerSet(markers_path);
  if (!mc.predictor_1f.empty()) r.setPredictor(1, mc.predictor_1f);
  if (!mc.predictor_2f.empty()) r.setPredictor(2, mc.predictor_2f);
  const std::pair<Gender, std::string> regs[] = {{Gender::Male, mc.regressor_male},
                                                 {Gender::Female, mc.regressor_female},
                                                 {Gender::Neutral, mc.regressor_neutral}};
  for (const auto& [g, path] : regs) {
    if (path.empty()) continue;
    std::string trained_for;
    r.regressors_.emplace(g, loadBodyRegressor(path, r.numMarkers(), &trained_for));
    if (trained_for != genderName(g))
      throw ConfigError(path + ": key 'models.regressor_" + std::string(genderName(g)) +
                        "' holds a regressor trained for " + trained_for + " bodies");
    r.bodies_.emplace(g, loadBodyModel(body, g));
  }
  if (r.regressors_.empty())
    throw ConfigError(
        "key 'models.regressor_male' / 'models.regressor_female': at least one "
        "body regressor is needed");
  if (!mc.pose_prior.empty()) r.pose_prior_ = loadPosePrior(mc.pose_prior);
  if (need_pose_prior && r.pose_prior_.is_empty())
    throw ConfigError("key 'models.pose_prior': a pose-prior checkpoint is needed here");
  return r;
}

bool InferenceModels::hasPredictor(int t_his) const {
  return t_his == 1 ? !p1_.is_empty() : !p2_.is_empty();
}

MarkerPredictor& InferenceModels::predictor(int t_his) {
  if (!hasPredictor(t_his))
    throw ConfigError("key 'models.predictor_" + std::to_string(t_his) + "f': this run needs the " +
                      std::to_string(t_his) + "-frame predictor");
  return t_his == 1 ? p1_ : p2_;
}

void InferenceModels::setPredictor(int t_his, const std::string& checkpoint) {
  std::string& current = t_his == 1 ? p1_path_ : p2_path_;
  if (checkpoint == current) return;
  (t_his == 1 ? p1_ : p2_) = loadMarkerPredictor(checkpoint, numMarkers());
  current = checkpoint;
}

BodyRegressor& InferenceModels::regressor(Gender g) {
  auto it = regressors_.find(g);
  if (it == regressors_.end())
    throw ConfigError(std::string("key 'models.regressor_") + genderName(g) +
                      "': no body regressor for " + genderName(g) + " bodies");
  return it->second;
}

const BodyModel& InferenceModels::body(Gender g) const {
  auto it = bodies_.find(g);
  GAMMA_CHECK(it != bodies_.end(), std::string("no body model loaded for ") + genderName(g));
  return it->second;
}

PosePrior& InferenceModels::posePrior() {
  if (pose_prior_.is_empty()) throw ConfigError("key 'models.pose_prior': not given");
  return pose_prior_;
}

int64_t InferenceModels::zDim() const {
  if (!p1_.is_empty()) return p1_->options.z_dim();
  if (p2_.is_empty())
    throw ConfigError("key 'models.predictor_1f': a marker-predictor checkpoint is needed");
  return p2_->options.z_dim();
}

}  // namespace gm
