#include "body/body_loading.h"

#include <filesystem>

#include "core/error.h"

namespace gm {

BodyModelOptions bodyModelOptions(const BodyModelConfig& c) {
  BodyModelOptions o;
  o.num_betas = c.num_betas;
  o.num_pca_comps = c.num_pca_comps;
  o.flat_hand_mean = c.flat_hand_mean;
  return o;
}

BodyModel loadBodyModel(const BodyModelConfig& c, Gender g) {
  const std::string p = (std::filesystem::path(c.model_dir) / bodyModelFileName(g)).string();
  if (!std::filesystem::exists(p))
    throw IoError(p + ": body model not found (key 'body.model_dir'; `gamma body synth --out " +
                  c.model_dir + "` makes one, or point it at SMPL-X model files)");
  return BodyModel::load(p, bodyModelOptions(c));
}

}  // namespace gm
