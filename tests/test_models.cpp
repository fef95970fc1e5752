#include "test_models.h"

#include <torch/torch.h>

#include "test_util.h"
#include "train/trainers.h"

namespace gm::test {

// Checkpoints of small, randomly initialised networks, written once per process.
const ModelsConfig& tinyModels() {
  static const ModelsConfig m = [] {
    const std::string dir = scratchDir("infer_models");
    ModelsConfig mc;
    torch::manual_seed(3);
    for (int t : {1, 2}) {
      TrainPredictorConfig c;
      c.t_his = t;
      c.h_dim = 32;
      c.z_dim = 8;
      c.output_dir = dir;
      c.data.train = dir + "/unused_train.h5";
      c.data.val = dir + "/unused_val.h5";
      auto p = buildPredictor(c, 67, 10);
      const std::string path = dir + "/p" + std::to_string(t) + ".pt";
      saveCheckpoint(path, "predictor", *p, nullptr, 1, 0, toYaml(c));
      (t == 1 ? mc.predictor_1f : mc.predictor_2f) = path;
    }
    for (const char* g : {"male", "female"}) {
      TrainRegressorConfig c;
      c.body.model_dir = smallBodyDir();
      c.gender = g;
      c.h_dim = 32;
      c.n_blocks = 2;
      c.n_recur = 1;
      c.output_dir = dir;
      c.data.train = dir + "/unused_train.h5";
      c.data.val = dir + "/unused_val.h5";
      auto r = buildRegressor(c, 67);
      const std::string path = dir + "/r_" + g + ".pt";
      saveCheckpoint(path, "regressor", *r, nullptr, 1, 0, toYaml(c));
      (std::string(g) == "male" ? mc.regressor_male : mc.regressor_female) = path;
    }
    TrainPosePriorConfig c;
    c.h_dim = 32;
    c.z_dim = 4;
    c.output_dir = dir;
    c.data.train = dir + "/unused_train.h5";
    c.data.val = dir + "/unused_val.h5";
    auto pp = buildPosePrior(c);
    // Small poses: scale the standardisation so decoded poses stay near the rest pose.
    pp->setNormalization(at::zeros({63}), at::full({63}, 0.1));
    mc.pose_prior = dir + "/prior.pt";
    saveCheckpoint(mc.pose_prior, "poseprior", *pp, nullptr, 1, 0, toYaml(c));
    return mc;
  }();
  return m;
}

BodyModelConfig smallBody() {
  BodyModelConfig b;
  b.model_dir = smallBodyDir();
  return b;
}

InferenceModels loadTiny() {
  return InferenceModels::load(tinyModels(), smallBody(), smallBodyDir() + "/markers_ssm2_67.json",
                               true);
}

std::string tinyModelsYaml() {
  const ModelsConfig& m = tinyModels();
  return "body: {model_dir: " + smallBodyDir() + "}\nmodels:\n  predictor_1f: " + m.predictor_1f +
         "\n  predictor_2f: " + m.predictor_2f + "\n  regressor_male: " + m.regressor_male +
         "\n  regressor_female: " + m.regressor_female + "\n  pose_prior: " + m.pose_prior + "\n";
}

}  // namespace gm::test
