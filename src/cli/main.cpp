// The `gamma` command line: a thin front end that parses options, builds library
// objects and reports. User errors print one line on stderr and exit non-zero.
#include <ATen/Parallel.h>

#include <algorithm>
#include <cstdlib>
#include <cxxopts.hpp>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/launch.h"
#include "core/error.h"
#include "core/runtime.h"

namespace {

struct Command {
  const char* help;
  int (*run)(int argc, char** argv);
};

const std::map<std::string, Command>& commands() {
  static const std::map<std::string, Command> c = {
      {"body synth",
       {"write the synthetic SMPL-X-format body model and its 67 markers", gm::cli::bodySynth}},
      {"body demo", {"write an OBJ of a few random bodies from a model folder", gm::cli::bodyDemo}},
      {"data synth",
       {"write procedural locomotion as AMASS-format SMPL-X npz", gm::cli::dataSynth}},
      {"data prepare",
       {"resample to 40 fps and cut canonical primitives into HDF5", gm::cli::dataPrepare}},
      {"data import-bvh",
       {"retarget BVH mocap (Bandai-Namco, CMU, any map) to AMASS SMPL-X npz",
        gm::cli::dataImportBvh}},
      {"data inspect",
       {"print counts, shapes and statistics of a prepared file", gm::cli::dataInspect}},
      {"train predictor",
       {"train the marker-predictor CVAE from a YAML config", gm::cli::trainPredictorCmd}},
      {"train regressor",
       {"train the body regressor (one gender) from a YAML config", gm::cli::trainRegressorCmd}},
      {"train poseprior",
       {"train the pose prior VAE from a YAML config", gm::cli::trainPosePriorCmd}},
      {"train policy",
       {"train the goal-reaching latent policy with PPO from a YAML config",
        gm::cli::trainPolicyCmd}},
      {"evaluate control",
       {"Table 1: steps, success, distance, contact per method", gm::cli::evaluateControlCmd}},
      {"scene demo",
       {"write the project's demo scene OBJ (rooms and obstacles)", gm::cli::sceneDemoCmd}},
      {"scene rooms",
       {"random furnished rooms with navmeshes (DIMOS's protocol scenes)", gm::cli::sceneRoomsCmd}},
      {"populate",
       {"bodies walk navmesh paths in a scene with the policy and search", gm::cli::populateCmd}},
      {"models half",
       {"copy a checkpoint's weights in half precision (for shipping)", gm::cli::modelsHalfCmd}},
      {"models import-official",
       {"official GAMMA .ckp checkpoints to gamma checkpoints (docs/official-models.md)",
        gm::cli::modelsImportOfficialCmd}},
      {"models forward",
       {"run one network of a checkpoint on the arrays of an npz", gm::cli::modelsForwardCmd}},
      {"generate",
       {"random long-term motion to npz, HDF5 and GLB from a YAML config", gm::cli::generateCmd}},
      {"evaluate scene",
       {"scene metrics of populations: reach, penetration, feet off, body distances",
        gm::cli::evaluateSceneCmd}},
      {"config reference",
       {"print every config key, what it expects and its default (docs/configs.md)",
        gm::cli::configReferenceCmd}},
      {"config resolve",
       {"check a config and print it resolved, as a run records it", gm::cli::configResolveCmd}},
      {"view",
       {"play a result folder or GLB in the browser (local page, three.js)", gm::cli::viewCmd}},
      {"evaluate realism",
       {"contact score (Eq. 11) and realism metrics per variant", gm::cli::evaluateRealismCmd}},
  };
  return c;
}

void usage(std::ostream& os) {
  os << "gamma: generative motion primitives of 3D human bodies (GAMMA, CVPR 2022)\n\n"
        "usage: gamma <command> [options]    (gamma <command> --help for its options)\n\n"
        "commands:\n";
  size_t width = 0;
  for (const auto& entry : commands()) width = std::max(width, entry.first.size() + 2);
  for (const auto& [name, cmd] : commands())
    os << "  " << name << std::string(width - name.size(), ' ') << cmd.help << "\n";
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
  // Two-word commands ("body synth") or one-word ones.
  std::string name = args[1];
  size_t consumed = 2;
  if (!commands().count(name) && args.size() >= 3) {
    std::string two = name + " " + args[2];
    if (commands().count(two)) {
      name = two;
      consumed = 3;
    }
  }
  auto it = commands().find(name);
  if (it == commands().end()) {
    std::cerr << "gamma: unknown command '" << name << "' (see gamma --help)\n";
    return 2;
  }
  std::vector<char*> sub = {args[0]};
  sub.insert(sub.end(), args.begin() + consumed, args.end());
  // Only these commands split their work across data-parallel ranks; any other would
  // repeat the whole job on every rank.
  const char* ws = std::getenv("WORLD_SIZE");
  const bool splits = name.rfind("train ", 0) == 0 || name == "generate" ||
                      name == "evaluate control" || name == "populate" || name == "evaluate scene";
  if (ws && std::string(ws) != "1" && std::string(ws) != "" && !splits) {
    std::cerr << "gamma " << name << ": WORLD_SIZE=" << ws
              << " is set, but this command does not run data parallel (the train commands, "
                 "generate, evaluate control and populate do; docs/training.md)\n";
    return 1;
  }
  try {
    at::set_num_threads(1);  // fastest with OpenBLAS pthreads on 2 cores (README)
    return it->second.run(static_cast<int>(sub.size()), sub.data());
  } catch (const cxxopts::exceptions::exception& e) {
    std::cerr << "gamma " << name << ": " << e.what() << " (see gamma " << name << " --help)\n";
  } catch (const std::exception& e) {
    std::cerr << "gamma " << name << ": " << e.what() << "\n";
  }
  return 1;
}
