#pragma once
// Checkpoints of small, randomly initialised networks (fixed seeds) for the inference
// and policy tests: they exercise the mechanics, which do not depend on training.
#include "body/body_config.h"
#include "infer/infer_config.h"
#include "infer/models.h"

namespace gm::test {

const ModelsConfig& tinyModels();  // written once per process
BodyModelConfig smallBody();       // the small synthetic body of test_util
InferenceModels loadTiny();
// The small body and the tiny models as config keys (body: and models:).
std::string tinyModelsYaml();

}  // namespace gm::test
