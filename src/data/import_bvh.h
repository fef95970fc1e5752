#pragma once
// `gamma data import-bvh`: BVH files -> retargeted AMASS-format SMPL-X npz sequences,
// with a JSON report per run (per-clip bone-direction error, scale, floor shift).
#include <cstdint>
#include <string>
#include <vector>

#include "data/retarget.h"

namespace gm {

struct ImportBvhOptions {
  std::string skeleton = "bandai";  // bandai | cmu | path to a skeleton map YAML
  BodyModelConfig body;             // the target body model folder
  RetargetOptions retarget;
  // Varied shapes: each clip gets its own betas ~ N(0, betas_std^2), drawn from (seed, the
  // clip's output path), so a rerun gives the same bodies. 0 = retarget.betas for every clip.
  double betas_std = 0;
  uint64_t seed = 0;
  std::vector<std::string> inputs;  // BVH files or folders (searched recursively, sorted)
  std::string output_dir;           // <output_dir>/<relative path>.npz
};

struct ImportedClip {
  std::string input, output;
  RetargetReport report;
};

struct ImportBvhReport {
  std::vector<ImportedClip> clips;
  std::string report_json, skeleton_yaml;
  double seconds = 0;
};

ImportBvhReport runImportBvh(const ImportBvhOptions& opts);

}  // namespace gm
