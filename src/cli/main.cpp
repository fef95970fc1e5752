// The `gamma` command line: a thin front end that parses options, builds library
// objects and reports. User errors print one line on stderr and exit non-zero.
#include <ATen/Parallel.h>

#include <algorithm>
#include <cstdlib>
#include <cxxopts.hpp>
#include <iostream>
#include <string>
#include <vector>

#include "cli/launch.h"
#include "cli/registry.h"
#include "core/error.h"
#include "core/runtime.h"

namespace {

void usage(std::ostream& os) {
  os << "gamma: generative motion primitives of 3D human bodies (GAMMA, CVPR 2022)\n\n"
        "usage: gamma <command> [options]    (gamma <command> --help for its options)\n\n"
        "commands:\n";
  std::vector<const gm::cli::Command*> sorted;
  size_t width = 0;
  for (const auto& c : gm::cli::commands()) {
    sorted.push_back(&c);
    width = std::max(width, c.name.size() + 2);
  }
  std::sort(sorted.begin(), sorted.end(), [](auto* a, auto* b) { return a->name < b->name; });
  for (const auto* c : sorted)
    os << "  " << c->name << std::string(width - c->name.size(), ' ') << c->help << "\n";
  os << "\nglobal option: --threads N (intra-op threads, default 1; see README)\n";
}

}  // namespace

int main(int argc, char** argv) {
  gm::keepFreedMemory();  // first: threads and page faults (core/runtime.h)
  std::vector<char*> args(argv, argv + argc);
  gm::cli::setOriginalArgs(argc, argv);
  if (args.size() < 2 || std::string(args[1]) == "--help" || std::string(args[1]) == "-h") {
    usage(std::cout);
    return args.size() < 2 ? 2 : 0;
  }
  // Two-word commands (body synth) or one-word ones.
  std::string name = args[1];
  size_t consumed = 2;
  const gm::cli::Command* cmd = gm::cli::findCommand(name);
  if (!cmd && args.size() >= 3) {
    cmd = gm::cli::findCommand(name + " " + args[2]);
    if (cmd) {
      name = cmd->name;
      consumed = 3;
    }
  }
  if (!cmd) {
    std::cerr << "gamma: unknown command '" << name << "' (see gamma --help)\n";
    return 2;
  }
  gm::cli::setCommandName(name);
  std::vector<char*> sub = {args[0]};
  sub.insert(sub.end(), args.begin() + consumed, args.end());
  // A command that does not split its work across data-parallel ranks would repeat the
  // whole job on every rank.
  const char* ws = std::getenv("WORLD_SIZE");
  if (ws && std::string(ws) != "1" && std::string(ws) != "" && !cmd->data_parallel) {
    std::string parallel;
    for (const auto& c : gm::cli::commands())
      if (c.data_parallel) parallel += (parallel.empty() ? "" : ", ") + c.name;
    std::cerr << "gamma " << name << ": WORLD_SIZE=" << ws
              << " is set, but this command does not run data parallel (these do: " << parallel
              << "; docs/training.md)\n";
    return 1;
  }
  try {
    at::set_num_threads(1);  // fastest with OpenBLAS pthreads on 2 cores (README)
    return cmd->run(static_cast<int>(sub.size()), sub.data());
  } catch (const cxxopts::exceptions::exception& e) {
    std::cerr << "gamma " << name << ": " << e.what() << " (see gamma " << name << " --help)\n";
  } catch (const std::exception& e) {
    std::cerr << "gamma " << name << ": " << e.what() << "\n";
  }
  return 1;
}
