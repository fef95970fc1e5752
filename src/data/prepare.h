#pragma once
// `gamma data prepare`: AMASS-format sequences -> canonical primitive datasets in HDF5,
// one file per split. Schema: docs/datasets.md.
#include <string>
#include <vector>

#include "data/data_config.h"
#include "data/motion.h"

namespace gm {

struct SkippedFile {
  std::string file, reason;
};

struct SplitReport {
  std::string split, output;
  int64_t sequences = 0, frames = 0, primitives = 0, clips = 0;
  std::vector<SkippedFile> skipped;
  double seconds = 0;
};

struct PrepareReport {
  std::vector<SplitReport> splits;
  std::string report_json, config_yaml;
};

PrepareReport runDataPrepare(const DataPrepareConfig& config);

// Every *.npz below `dir` (recursively), sorted, so runs are reproducible.
std::vector<std::string> listNpzFiles(const std::string& dir);

// Gender codes stored in the datasets.
int genderCode(Gender g);  // male 0, female 1, neutral 2

}  // namespace gm
