#include <cstdio>
#include <cxxopts.hpp>
#include <iostream>

#include "cli/commands.h"
#include "core/config.h"
#include "core/error.h"
#include "data/inspect.h"
#include "data/prepare.h"
#include "data/procedural.h"

namespace gm::cli {
namespace {

// Parses the common `--config FILE [--threads N]` options; returns "" after --help.
std::string configOption(int argc, char** argv, const char* name, const char* help) {
  cxxopts::Options o(name, help);
  o.add_options()("config", "YAML config", cxxopts::value<std::string>())(
      "threads", "intra-op threads", cxxopts::value<int>()->default_value("1"))("h,help",
                                                                                "show help");
  auto r = o.parse(argc, argv);
  if (r.count("help")) {
    std::cout << o.help() << "\n";
    return "";
  }
  if (!r.count("config")) throw CheckError("--config FILE is required");
  applyThreads(r["threads"].as<int>());
  return r["config"].as<std::string>();
}

}  // namespace

int dataPrepare(int argc, char** argv) {
  const std::string cfg = configOption(
      argc, argv, "gamma data prepare",
      "Resample AMASS-format sequences to 40 fps, evaluate the body model and write canonical "
      "10-frame primitives and 100-frame clips to one HDF5 file per split.");
  if (cfg.empty()) return 0;
  auto rep = runDataPrepare(loadDataPrepareConfig(cfg));
  for (const auto& s : rep.splits)
    std::printf(
        "%s: %lld sequences, %lld frames, %lld primitives, %lld clips, %zu skipped "
        "(%.0f frames/s) -> %s\n",
        s.split.c_str(), static_cast<long long>(s.sequences), static_cast<long long>(s.frames),
        static_cast<long long>(s.primitives), static_cast<long long>(s.clips), s.skipped.size(),
        s.seconds > 0 ? s.frames / s.seconds : 0.0, s.output.c_str());
  std::printf("report %s, resolved config %s\n", rep.report_json.c_str(), rep.config_yaml.c_str());
  return 0;
}

int dataInspect(int argc, char** argv) {
  cxxopts::Options o("gamma data inspect",
                     "Print counts, shapes and statistics of a prepared file.");
  o.add_options()("file", "prepared .h5 file", cxxopts::value<std::string>())("h,help",
                                                                              "show help");
  o.parse_positional({"file"});
  o.positional_help("FILE");
  auto r = o.parse(argc, argv);
  if (r.count("help")) {
    std::cout << o.help() << "\n";
    return 0;
  }
  if (!r.count("file")) throw CheckError("a FILE argument is required");
  std::cout << inspectDataset(r["file"].as<std::string>());
  return 0;
}

int dataSynth(int argc, char** argv) {
  const std::string cfg = configOption(
      argc, argv, "gamma data synth",
      "Write procedural locomotion (walks, turns, stops, standing, side and back steps) as "
      "AMASS-format SMPL-X npz sequences, with foot-contact statistics.");
  if (cfg.empty()) return 0;
  auto rep = runDataSynth(loadDataSynthConfig(cfg));
  std::printf("%s", formatSynthReport(rep).c_str());
  return 0;
}

}  // namespace gm::cli
