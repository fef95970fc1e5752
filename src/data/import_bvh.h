#pragma once
// `gamma data import-bvh`: BVH files -> retargeted AMASS-format SMPL-X npz sequences,
// with a JSON report per run (per-clip bone-direction error, scale, floor shift).
#include <string>
#include <vector>

#include "data/retarget.h"

namespace gm {

struct ImportBvhOptions {
  std::string skeleton = "bandai";  // bandai | cmu | path to a skeleton map YAML
  BodyModelConfig body;             // the target body model folder
  RetargetOptions retarget;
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
