#pragma once
// Loading the gender's SMPL-X-format model named by a config's `body:` section.
#include "body/body_config.h"
#include "body/body_model.h"

namespace gm {

BodyModelOptions bodyModelOptions(const BodyModelConfig& c);
// <model_dir>/SMPLX_<GENDER>.npz; IoError naming the path (and how to make one) if missing.
BodyModel loadBodyModel(const BodyModelConfig& c, Gender g);

}  // namespace gm
