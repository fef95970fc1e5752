#pragma once
// The configuration reference (docs/configs.md): every key each command's loader reads,
// what it expects (type, range, unit or choices) and its default, recorded from the same
// reader calls that parse the files (core/config_section.h, reference mode) while each
// loader reads a shipped config.
#include <string>

namespace gm {

// Markdown; `configs_dir` is the source tree's configs/ folder (the example files).
std::string configReferenceMarkdown(const std::string& configs_dir);

}  // namespace gm
