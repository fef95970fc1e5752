#pragma once
// The configuration reference (docs/configs.md) and `gamma config resolve`: every
// command's loader and emitter by name, from the command records (cli/registry.h). The reference
// lists every key each loader reads, what it expects (type, range, unit or choices), its meaning
// and its default, recorded from the same field descriptions that parse and emit the files
// (core/config_section.h) while each loader reads a shipped config.
#include <string>
#include <vector>

namespace gm {

// Markdown; `configs_dir` is the source tree's configs/ folder (the example files).
std::string configReferenceMarkdown(const std::string& configs_dir);

// The commands that read a config, as `gamma config resolve --command` names them
// (their records' names, cli/registry.h).
std::vector<std::string> configCommandNames();

// The command whose config `path` looks like, from its folder and name under configs/
// (train/predictor_1f.yaml: train predictor); empty when it cannot tell.
std::string guessConfigCommand(const std::string& path);

// Loads `path` as `command`'s config (every check of a real run) and returns the resolved
// config as the run would write it next to its outputs. ConfigError on bad input or an
// unknown command.
std::string resolveConfigYaml(const std::string& command, const std::string& path);

}  // namespace gm
