#pragma once
// Helpers the command families share (each command parses its own options with cxxopts;
// its record is in its family's list, cli/registry.h).
#include <string>

namespace gm::cli {

// Parses `--config FILE [--threads N] [--quiet] [--nproc N] [--help]`; returns "" after
// printing help. `quiet` null: the command has no --quiet option; `nproc` null: no --nproc
// (data-parallel ranks, cli/launch.h).
std::string parseConfigOnly(int argc, char** argv, const char* name, const char* help, bool* quiet,
                            int* nproc = nullptr);

// Applies the common --threads option (call after parsing).
void applyThreads(int threads);

}  // namespace gm::cli
