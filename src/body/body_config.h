#pragma once
// The configs of the body model (section `body:` of larger configs) and of `gamma body
// demo`; read, emitted and documented by the Section calls in body_config.cpp
// (core/config_section.h).
#include <cstdint>
#include <string>

namespace gm {

// Options of the SMPL-X-format body model (section `body:` of larger configs).
struct BodyModelConfig {
  std::string model_dir;
  int num_betas = 10;
  int num_pca_comps = 12;
  bool flat_hand_mean = false;
};

// `gamma body demo --config`: a few random bodies written as one OBJ.
struct BodyDemoConfig {
  BodyModelConfig body;
  std::string markers;
  int num_bodies = 5;
  uint64_t seed = 0;
  std::string gender = "random";
  double betas_std = 1.0;
  double pose_std = 0.15;
  double spacing = 1.6;
  std::string output;
};

BodyDemoConfig loadBodyDemoConfig(const std::string& path);
// The resolved config as YAML text (written next to every output).
std::string toYaml(const BodyDemoConfig& c);

namespace config_detail {
class Section;
}
// The `body:` section of the configs that build bodies.
void readBodyModel(config_detail::Section s, BodyModelConfig& c);
// The `markers:` key beside it; empty: the body model folder's markers_ssm2_67.json.
void readMarkers(config_detail::Section& s, std::string& markers, const BodyModelConfig& body);

}  // namespace gm
