#pragma once
// Data-parallel front end: `--nproc N` local ranks, or one rank of a job started by
// torchrun / srun (the torchrun environment variables; core/dist.h).
#include <string>

namespace gm::cli {

// The whole command line and the command's name, kept by main() so that --nproc can start
// the ranks with it and name the command in its messages.
void setOriginalArgs(int argc, char** argv);
void setCommandName(const std::string& name);

// Runs the command line (less --nproc) as `nproc` child ranks on 127.0.0.1 and waits for
// them; returns the exit code (1 when a rank failed; the others are stopped).
int launchRanks(int nproc);

// Joins the job this process belongs to (nothing without WORLD_SIZE > 1). Ranks other
// than 0 first send their output to <output_dir>/rank-<r>.log.
void joinGroup(const std::string& output_dir);

}  // namespace gm::cli
