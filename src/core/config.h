#pragma once
// Every YAML config of the project is a plain struct declared here and parsed in
// config.cpp (one place). Each field states its unit and valid range; unknown keys,
// wrong types and out-of-range values are ConfigError naming file, key and expectation.
//
// Paths: a relative path resolves against the directory of the config file; a path
// starting with "${GAMMA_DATA}" or "$GAMMA_DATA" resolves against that environment
// variable. Absolute paths are accepted but never used in shipped configs.
#include <cstdint>
#include <string>

namespace gm {

// Options of the SMPL-X-format body model (section `body:` of larger configs).
struct BodyModelConfig {
  std::string model_dir;        // path: folder holding SMPLX_{MALE,FEMALE,NEUTRAL}.npz
  int num_betas = 10;           // [count] 1..300, shape components used (GAMMA: 10)
  int num_pca_comps = 12;       // [count] 1..45, hand PCA coefficients per hand (GAMMA: 12)
  bool flat_hand_mean = false;  // smplx default: add the mean hand pose
};

// `gamma body demo --config`: a few random bodies written as one OBJ.
struct BodyDemoConfig {
  BodyModelConfig body;
  std::string markers;            // path: marker-set JSON; empty = <model_dir>/markers_ssm2_67.json
  int num_bodies = 5;             // [count] 1..100
  uint64_t seed = 0;              // [-] any non-negative integer
  std::string gender = "random";  // one of random, male, female, neutral
  double betas_std = 1.0;         // [std-devs] 0..3, spread of sampled betas
  double pose_std = 0.15;         // [rad] 0..1, std-dev of random body-joint rotations
  double spacing = 1.6;           // [m] 0.1..10, distance between bodies along x
  std::string output;             // path: OBJ file to write (markers go to <stem>_markers.obj)
};

BodyDemoConfig loadBodyDemoConfig(const std::string& path);

// Resolves a config path value as described above. `key` is used in errors.
std::string resolveConfigPath(const std::string& value, const std::string& config_file,
                              const std::string& key);

// The resolved config as YAML text (written next to every output).
std::string toYaml(const BodyDemoConfig& c);

}  // namespace gm
