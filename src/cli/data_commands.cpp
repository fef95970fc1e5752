#include <algorithm>
#include <cstdio>
#include <cxxopts.hpp>
#include <iostream>

#include "cli/commands.h"
#include "cli/registry.h"
#include "core/error.h"
#include "data/data_config.h"
#include "data/import_bvh.h"
#include "data/inspect.h"
#include "data/prepare.h"
#include "data/procedural.h"

namespace gm::cli {

int dataPrepare(int argc, char** argv) {
  const std::string cfg = parseConfigOnly(
      argc, argv, "gamma data prepare",
      "Resample AMASS-format sequences to 40 fps, evaluate the body model and write canonical "
      "10-frame primitives and 100-frame clips to one HDF5 file per split.",
      nullptr);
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
  const std::string cfg = parseConfigOnly(
      argc, argv, "gamma data synth",
      "Write procedural locomotion (walks, turns, stops, standing, side and back steps) as "
      "AMASS-format SMPL-X npz sequences, with foot-contact statistics.",
      nullptr);
  if (cfg.empty()) return 0;
  auto rep = runDataSynth(loadDataSynthConfig(cfg));
  std::printf("%s", formatSynthReport(rep).c_str());
  return 0;
}

int dataImportBvh(int argc, char** argv) {
  cxxopts::Options o("gamma data import-bvh",
                     "Retarget BVH mocap onto the SMPL-X body tree and write AMASS-format SMPL-X "
                     "npz sequences (then `gamma data prepare` reads them unchanged).");
  o.add_options()("skeleton", "bandai, cmu or a skeleton map YAML file",
                  cxxopts::value<std::string>()->default_value("bandai"))(
      "body", "target body model folder (SMPLX_<GENDER>.npz)", cxxopts::value<std::string>())(
      "gender", "neutral, male or female", cxxopts::value<std::string>()->default_value("neutral"))(
      "fit-betas", "fit the shape coefficients to the source bone lengths")(
      "betas-std", "varied shapes: per clip betas ~ N(0, s^2), drawn from --seed and the clip",
      cxxopts::value<double>()->default_value("0"))("seed", "seed of --betas-std",
                                                    cxxopts::value<uint64_t>()->default_value("0"))(
      "fps", "resample to this rate [Hz]; 0 keeps the source rate (prepare resamples to 40)",
      cxxopts::value<double>()->default_value("0"))(
      "no-floor", "keep the source heights (default: lowest body vertex at z = 0)")(
      "out", "output folder", cxxopts::value<std::string>())(
      "inputs", "BVH files or folders", cxxopts::value<std::vector<std::string>>())(
      "threads", "intra-op threads", cxxopts::value<int>()->default_value("1"))("h,help",
                                                                                "show help");
  o.parse_positional({"inputs"});
  o.positional_help("IN...");
  auto r = o.parse(argc, argv);
  if (r.count("help")) {
    std::cout << o.help() << "\n";
    return 0;
  }
  applyThreads(r["threads"].as<int>());
  if (!r.count("body")) throw CheckError("--body MODEL_DIR is required");
  if (!r.count("out")) throw CheckError("--out DIR is required");
  if (!r.count("inputs")) throw CheckError("at least one BVH file or folder is required");
  ImportBvhOptions opt;
  opt.skeleton = r["skeleton"].as<std::string>();
  opt.body.model_dir = r["body"].as<std::string>();
  opt.retarget.gender = parseGender(r["gender"].as<std::string>());
  opt.retarget.fit_betas = r.count("fit-betas") > 0;
  opt.betas_std = r["betas-std"].as<double>();
  opt.seed = r["seed"].as<uint64_t>();
  opt.retarget.fps = r["fps"].as<double>();
  if (opt.retarget.fps < 0 || opt.retarget.fps > 1000)
    throw CheckError("--fps: expected 0 (keep) or a rate in (0, 1000] Hz");
  opt.retarget.align_floor = r.count("no-floor") == 0;
  opt.inputs = r["inputs"].as<std::vector<std::string>>();
  opt.output_dir = r["out"].as<std::string>();
  auto rep = runImportBvh(opt);
  double mean = 0, worst = 0, scale_lo = 1e9, scale_hi = 0;
  for (const auto& c : rep.clips) {
    mean += c.report.bone_angle_mean / rep.clips.size();
    worst = std::max(worst, c.report.bone_angle_max);
    scale_lo = std::min(scale_lo, c.report.root_scale);
    scale_hi = std::max(scale_hi, c.report.root_scale);
  }
  std::printf(
      "%zu clips -> %s (%.1f s); bone directions vs source: mean %.2f deg, max %.1f deg; "
      "root scale %.3f..%.3f\nreport %s, skeleton map %s\n",
      rep.clips.size(), opt.output_dir.c_str(), rep.seconds, mean, worst, scale_lo, scale_hi,
      rep.report_json.c_str(), rep.skeleton_yaml.c_str());
  return 0;
}

std::vector<Command> dataCommands() {
  return {
      {"data synth", "write procedural locomotion as AMASS-format SMPL-X npz", dataSynth, false,
       ConfigSpec{"data/synth.yaml", "synth", resolveWith(loadDataSynthConfig)}},
      {"data prepare", "resample to 40 fps and cut canonical primitives into HDF5", dataPrepare,
       false, ConfigSpec{"data/prepare_synth.yaml", "prepare", resolveWith(loadDataPrepareConfig)}},
      {"data import-bvh", "retarget BVH mocap (Bandai-Namco, CMU, any map) to AMASS SMPL-X npz",
       dataImportBvh, false,
       ConfigSpec{"skeletons/lafan1.yaml", "", resolveWith(loadSkeletonMapConfig), "--skeleton"}},
      {"data inspect", "print counts, shapes and statistics of a prepared file", dataInspect, false,
       std::nullopt},
  };
}

}  // namespace gm::cli
