#pragma once
// The project's YAML configs are plain structs declared next to the code they configure
// (body/body_config.h, data/data_config.h, train/train_config.h, infer/infer_config.h,
// rl/rl_config.h, scene/scene_config.h). Each field is described once, by its Section
// call in the matching *_config.cpp (key, range, unit, meaning; default = the struct's
// initialiser): the same calls parse the file (unknown keys, wrong types and out-of-range
// values are ConfigError naming file, key and expectation), write the resolved config next
// to every output, and generate docs/configs.md (core/config_section.h has the machinery).
//
// Paths: a relative path resolves against the directory of the config file; a path
// starting with "${GAMMA_DATA}" or "$GAMMA_DATA" resolves against that environment
// variable. Absolute paths are accepted but never used in shipped configs.
#include <string>

namespace gm {

// Resolves a config path value as described above. `key` is used in errors.
std::string resolveConfigPath(const std::string& value, const std::string& config_file,
                              const std::string& key);

}  // namespace gm
