#pragma once
// The sections every motion-synthesising command shares (models, synthesis, search, start,
// write) and the configs of `gamma generate` and `gamma evaluate realism`; read, emitted
// and documented by the Section calls in infer_config.cpp (core/config_section.h).
#include <cstdint>
#include <string>
#include <vector>

#include "body/body_config.h"

namespace gm {

// Trained checkpoints an inference run loads (section `models:`). Empty = not used;
// a run that needs a missing one says which key to set.
struct ModelsConfig {
  std::string predictor_1f;
  std::string predictor_2f;
  std::string regressor_male;
  std::string regressor_female;
  std::string regressor_neutral;
  std::string pose_prior;
};

// How primitives are chained (section `synthesis:`; paper 3.3, official GenOP).
struct SynthesisConfig {
  double reproj_factor = 0.5;
  bool blend_params = false;
  bool use_2frame = true;
  bool floor_anchor = false;
  int workers = 1;
  double latent_std = 1.0;  // z ~ N(0, latent_std^2 I) where latents are sampled, not chosen
};

// Tree-based search (section `search:`; paper 3.3.2). children 1 = no search.
struct SearchConfig {
  int children = 1;
  int keep = 1;
  double floor_slack = 0.05;
  double speed_slack = 0.075;
  double weight_floor = 1.0;
  double weight_skate = 1.0;
  double weight_goal = 0.05;
  double weight_facing = 0.1;
  double goal_near = 0;         // [m] within this of the goal the goal term is steeper ...
  double weight_goal_near = 0;  // [1/m] ... by this much (0: the official linear term)
  std::string contact_markers = "all";
};

// Start bodies (section `start:`).
struct StartConfig {
  std::string source = "pose_prior";
  std::string dataset;
  std::string gender = "random";
  double betas_std = 1.0;
  double spacing = 3.0;
};

// `gamma generate --config`: random long-term motion (paper 4.1).
struct GenerateConfig {
  BodyModelConfig body;
  std::string markers;
  ModelsConfig models;
  SynthesisConfig synthesis;
  SearchConfig search;
  StartConfig start;
  int num_sequences = 4;
  double duration = 10;
  int batch = 128;
  uint64_t seed = 0;
  std::string output_dir;
  bool write_npz = true;
  bool write_details = true;
  bool write_glb = true;
};

// One column of the realism box plot: models and synthesis switches.
struct RealismVariant {
  std::string name;
  std::string predictor_1f, predictor_2f;
  SynthesisConfig synthesis;
  SearchConfig search;
};

// `gamma evaluate realism --config`: contact score (Eq. 11) and friends (paper Fig. 3).
struct EvaluateRealismConfig {
  BodyModelConfig body;
  std::string markers;
  ModelsConfig models;
  std::vector<RealismVariant> variants;
  StartConfig start;
  int num_sequences = 100;
  double duration = 10;
  int batch = 128;
  uint64_t seed = 0;
  std::string real_data;
  int real_primitives = 2000;
  std::string contact_markers = "all";
  double run_speed = 1.8;
  std::string output_dir;
};

GenerateConfig loadGenerateConfig(const std::string& path);
EvaluateRealismConfig loadEvaluateRealismConfig(const std::string& path);
std::string toYaml(const GenerateConfig& c);
std::string toYaml(const EvaluateRealismConfig& c);

namespace config_detail {
class Section;
}
// Sections the commands that synthesise motion share (their keys described once, here).
void readModels(config_detail::Section s, ModelsConfig& m);
void readSynthesisKeys(config_detail::Section& s, SynthesisConfig& c);
void readSynthesis(config_detail::Section& s, SynthesisConfig& c);  // the `synthesis:` section
void readSearch(config_detail::Section s, SearchConfig& c);
void readStart(config_detail::Section s, StartConfig& c);
void readWrite(config_detail::Section s, bool& npz, bool& details, bool& glb);

}  // namespace gm
