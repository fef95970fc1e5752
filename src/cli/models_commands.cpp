// `gamma models ...`: checkpoints as files (half-precision copies, official imports, one
// network's forward pass).
#include <algorithm>
#include <cstdio>
#include <cxxopts.hpp>
#include <filesystem>
#include <iostream>

#include "cli/commands.h"
#include "cli/registry.h"
#include "core/error.h"
#include "core/fs.h"
#include "core/npy.h"
#include "models/checkpoint.h"
#include "models/forward.h"
#include "models/official.h"

namespace fs = std::filesystem;

namespace gm::cli {

int modelsHalfCmd(int argc, char** argv) {
  cxxopts::Options o("gamma models half",
                     "Copy checkpoints without optimizer state, weights in half precision.");
  o.add_options()("in", "input checkpoint", cxxopts::value<std::string>())(
      "out", "output checkpoint", cxxopts::value<std::string>())("h,help", "show help");
  auto r = o.parse(argc, argv);
  if (r.count("help")) {
    std::cout << o.help() << "\n";
    return 0;
  }
  if (!r.count("in") || !r.count("out")) throw CheckError("--in FILE and --out FILE are required");
  const int64_t bytes = writeHalfCheckpoint(r["in"].as<std::string>(), r["out"].as<std::string>());
  std::printf("wrote %s (%.2f MB)\n", r["out"].as<std::string>().c_str(), bytes / 1e6);
  return 0;
}

int modelsImportOfficialCmd(int argc, char** argv) {
  cxxopts::Options o(
      "gamma models import-official",
      "Import official GAMMA checkpoints (.ckp, torch.save; a GAMMAPrimitiveCombo file serves "
      "as its predictor or its regressor) as gamma checkpoints DIR/<role>.pt. The architecture "
      "comes from CFG_DIR/<cfg>.yml (docs/official-models.md).");
  o.add_options()("cfg-dir", "folder of the official cfg YAMLs (exp_GAMMAPrimitive/cfg)",
                  cxxopts::value<std::string>())("out", "folder for the gamma checkpoints",
                                                 cxxopts::value<std::string>());
  const OfficialRole roles[] = {OfficialRole::Predictor1f, OfficialRole::Predictor2f,
                                OfficialRole::RegressorMale, OfficialRole::RegressorFemale,
                                OfficialRole::Policy};
  auto optName = [](OfficialRole role) {
    std::string n = roleName(role);
    std::replace(n.begin(), n.end(), '_', '-');
    return n;
  };
  for (OfficialRole role : roles)
    o.add_options()(optName(role),
                    std::string("official .ckp (built from ") + defaultCfgName(role) + ".yml)",
                    cxxopts::value<std::string>());
  o.add_options()("table", "print the parameter-name tables of the cfgs (Markdown) and exit")(
      "h,help", "show help");
  auto r = o.parse(argc, argv);
  if (r.count("help")) {
    std::cout << o.help() << "\n";
    return 0;
  }
  if (!r.count("cfg-dir")) throw CheckError("--cfg-dir DIR is required");
  const std::string cfg_dir = r["cfg-dir"].as<std::string>();
  if (!fs::is_directory(cfg_dir)) throw ConfigError(cfg_dir + ": --cfg-dir is not a folder");
  if (r.count("table")) {
    std::cout << officialParameterMarkdown(cfg_dir);
    return 0;
  }
  if (!r.count("out")) throw CheckError("--out DIR is required");
  const std::string out = r["out"].as<std::string>();
  int done = 0;
  for (OfficialRole role : roles) {
    if (!r.count(optName(role))) continue;
    fs::create_directories(out);
    const auto res = importOfficialCheckpoint(
        role, r[optName(role)].as<std::string>(),
        (fs::path(cfg_dir) / (std::string(defaultCfgName(role)) + ".yml")).string(),
        (fs::path(out) / (std::string(roleName(role)) + ".pt")).string());
    std::printf("%-16s %s%s -> %s  (%lld parameters, official epoch %d)\n", roleName(role),
                res.source.c_str(), res.combo ? " [combo]" : "", res.out.c_str(),
                static_cast<long long>(res.parameters), res.epoch);
    ++done;
  }
  if (done == 0)
    throw CheckError(
        "no checkpoint given: pass one or more of --predictor-1f, --predictor-2f, "
        "--regressor-male, --regressor-female, --policy");
  return 0;
}

int modelsForwardCmd(int argc, char** argv) {
  cxxopts::Options o("gamma models forward",
                     "Run one network of a checkpoint on the arrays of an npz and write its "
                     "outputs (keys in src/models/forward.h and docs/official-models.md).");
  o.add_options()("model", "checkpoint (predictor, regressor or policy)",
                  cxxopts::value<std::string>())("input", "npz of inputs",
                                                 cxxopts::value<std::string>())(
      "out", "npz to write", cxxopts::value<std::string>())("h,help", "show help");
  auto r = o.parse(argc, argv);
  if (r.count("help")) {
    std::cout << o.help() << "\n";
    return 0;
  }
  if (!r.count("model") || !r.count("input") || !r.count("out"))
    throw CheckError("--model CKPT, --input IN.npz and --out OUT.npz are required");
  const std::string in = r["input"].as<std::string>(), out = r["out"].as<std::string>();
  if (!fs::exists(in)) throw IoError(in + ": input not found");
  const NpzContents c = readNpz(in);
  const auto res = runForward(r["model"].as<std::string>(), c.arrays, in);
  writeNpz(out, res.outputs);
  std::printf("%s: wrote", res.kind.c_str());
  for (const auto& [k, v] : res.outputs) std::printf(" %s", k.c_str());
  std::printf(" to %s\n", out.c_str());
  return 0;
}

std::vector<Command> modelsCommands() {
  return {
      {"models half", "copy a checkpoint's weights in half precision (for shipping)", modelsHalfCmd,
       false, std::nullopt},
      {"models import-official",
       "official GAMMA .ckp checkpoints to gamma checkpoints (docs/official-models.md)",
       modelsImportOfficialCmd, false, std::nullopt},
      {"models forward", "run one network of a checkpoint on the arrays of an npz",
       modelsForwardCmd, false, std::nullopt},
  };
}

}  // namespace gm::cli
