#include <cstdio>
#include <cxxopts.hpp>
#include <iostream>

#include "cli/commands.h"
#include "cli/launch.h"
#include "cli/registry.h"
#include "core/error.h"
#include "infer/evaluate_realism.h"
#include "infer/generate.h"
#include "infer/infer_config.h"
#include "rl/evaluate_control.h"
#include "rl/rl_config.h"

namespace gm::cli {
// --config FILE [--threads N] [--quiet]; returns "" after printing help.
std::string parseConfigOnly(int argc, char** argv, const char* name, const char* help, bool* quiet,
                            int* nproc) {
  cxxopts::Options o(name, help);
  o.add_options()("config", "YAML config", cxxopts::value<std::string>())(
      "threads", "intra-op threads", cxxopts::value<int>()->default_value("1"))("h,help",
                                                                                "show help");
  if (quiet) o.add_options()("quiet", "no progress lines");
  if (nproc)
    o.add_options()("nproc", "split the work across N local ranks (rank 0 writes the results)",
                    cxxopts::value<int>()->default_value("1"));
  auto r = o.parse(argc, argv);
  if (r.count("help")) {
    std::cout << o.help() << "\n";
    return "";
  }
  if (!r.count("config")) throw CheckError("--config FILE is required");
  applyThreads(r["threads"].as<int>());
  if (quiet) *quiet = r.count("quiet") > 0;
  if (nproc) *nproc = r["nproc"].as<int>();
  return r["config"].as<std::string>();
}

int generateCmd(int argc, char** argv) {
  bool quiet = false;
  int nproc = 1;
  const std::string cfg = parseConfigOnly(
      argc, argv, "gamma generate",
      "Random long-term motion: npz (AMASS SMPL-X), primitive HDF5 and GLB per sequence.", &quiet,
      &nproc);
  if (cfg.empty()) return 0;
  if (nproc > 1) return launchRanks(nproc);
  const GenerateConfig c = loadGenerateConfig(cfg);
  joinGroup(c.output_dir);
  GenerateResult g = runGenerate(c, quiet);
  std::printf("generated %lld sequences, %.1f body-seconds in %.2f s (%.1f body-s/s)\n",
              static_cast<long long>(g.total_sequences), g.total_body_seconds, g.wall_seconds,
              g.wall_seconds > 0 ? g.total_body_seconds / g.wall_seconds : 0.0);
  std::printf("outputs in %s (summary.json, seq_NNNN.{npz,glb}, seq_NNNN_primitives.h5)\n",
              c.output_dir.c_str());
  return 0;
}

int evaluateRealismCmd(int argc, char** argv) {
  bool quiet = false;
  const std::string cfg = parseConfigOnly(
      argc, argv, "gamma evaluate realism",
      "Contact score (Eq. 11), skating, jitter and pose-prior plausibility per variant.", &quiet);
  if (cfg.empty()) return 0;
  const EvaluateRealismConfig c = loadEvaluateRealismConfig(cfg);
  RealismResult r = runEvaluateRealism(c, quiet);
  // speed: median and p90 [m/s]; runs: the share of running windows followed by another.
  std::printf("%-22s %9s %8s %8s %8s %9s %10s %8s %8s %8s %10s %8s\n", "variant", "prims", "q1",
              "median", "q3", "skating", "jerk", "prior", "speed", "p90", "foot_z_mm", "runs");
  for (const auto& row : r.rows)
    std::printf("%-22s %9lld %8.3f %8.3f %8.3f %9.3f %10.1f %8.3f %8.2f %8.2f %10.1f %8.3f\n",
                row.name.c_str(), static_cast<long long>(row.contact.count), row.contact.q1,
                row.contact.median, row.contact.q3, row.skating, row.jerk, row.prior_norm,
                row.pelvis_speed.median, row.pelvis_speed.p90, row.foot_height.median * 1000,
                row.runs.share());
  std::printf("written: %s, %s, %s\n", r.csv.c_str(), r.json.c_str(), r.png.c_str());
  return 0;
}

int evaluateControlCmd(int argc, char** argv) {
  bool quiet = false;
  int nproc = 1;
  const std::string cfg = parseConfigOnly(
      argc, argv, "gamma evaluate control",
      "Table 1: steps, success rate, average distance and contact score per method.", &quiet,
      &nproc);
  if (cfg.empty()) return 0;
  if (nproc > 1) return launchRanks(nproc);
  const EvaluateControlConfig c = loadEvaluateControlConfig(cfg);
  joinGroup(c.output_dir);
  ControlResult r = runEvaluateControl(c, quiet);
  std::printf("%s\nwritten: %s, %s\n", r.markdown.c_str(), r.md_path.c_str(), r.csv_path.c_str());
  return 0;
}

std::vector<Command> inferCommands() {
  return {
      {"generate", "random long-term motion to npz, HDF5 and GLB from a YAML config", generateCmd,
       true, ConfigSpec{"generate/random.yaml", "", resolveWith(loadGenerateConfig)}},
      {"evaluate realism", "contact score (Eq. 11) and realism metrics per variant",
       evaluateRealismCmd, false,
       ConfigSpec{"evaluate/realism.yaml", "realism", resolveWith(loadEvaluateRealismConfig)}},
      {"evaluate control", "Table 1: steps, success, distance, contact per method",
       evaluateControlCmd, true,
       ConfigSpec{"evaluate/control.yaml", "control", resolveWith(loadEvaluateControlConfig)}},
  };
}

}  // namespace gm::cli
