#pragma once
// One function per CLI command; each parses its own options with cxxopts.
#include <string>

namespace gm::cli {

int bodySynth(int argc, char** argv);
int bodyDemo(int argc, char** argv);
int dataSynth(int argc, char** argv);
int dataPrepare(int argc, char** argv);
int dataImportBvh(int argc, char** argv);
int dataInspect(int argc, char** argv);
int trainPredictorCmd(int argc, char** argv);
int trainRegressorCmd(int argc, char** argv);
int trainPosePriorCmd(int argc, char** argv);
int generateCmd(int argc, char** argv);
int evaluateRealismCmd(int argc, char** argv);
int evaluateControlCmd(int argc, char** argv);
int evaluateSceneCmd(int argc, char** argv);
int trainPolicyCmd(int argc, char** argv);
int sceneDemoCmd(int argc, char** argv);
int sceneRoomsCmd(int argc, char** argv);
int populateCmd(int argc, char** argv);
int modelsHalfCmd(int argc, char** argv);
int modelsImportOfficialCmd(int argc, char** argv);
int modelsForwardCmd(int argc, char** argv);
int viewCmd(int argc, char** argv);
int configReferenceCmd(int argc, char** argv);
int configResolveCmd(int argc, char** argv);

// Parses `--config FILE [--threads N] [--quiet] [--nproc N] [--help]`; returns "" after
// printing help. `quiet` null: the command has no --quiet option; `nproc` null: no --nproc
// (data-parallel ranks, cli/launch.h).
std::string parseConfigOnly(int argc, char** argv, const char* name, const char* help, bool* quiet,
                            int* nproc = nullptr);

// Applies the common --threads option (call after parsing).
void applyThreads(int threads);

}  // namespace gm::cli
