#pragma once
// The configs of `gamma data synth`, `data prepare` and `data import-bvh --skeleton`; read,
// emitted and documented by the Section calls in data_config.cpp (core/config_section.h).
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "body/body_config.h"
#include "core/layout.h"

namespace gm {

// `gamma data synth --config`: procedural locomotion as AMASS-format SMPL-X npz files.
struct DataSynthConfig {
  BodyModelConfig body;
  std::string markers;
  std::string output_dir;
  std::vector<std::pair<std::string, int>> subsets;
  double duration = 20;
  double fps = 120;
  uint64_t seed = 0;
  std::string gender = "random";
  double betas_std = 1.0;
  double speed_min = 0.5;
  double speed_max = 1.8;
  int workers = 2;
};

// `gamma data prepare --config`: AMASS-format sequences -> canonical 40 fps HDF5 datasets.
struct DataPrepareConfig {
  BodyModelConfig body;
  std::string markers;
  std::string input_dir;
  std::string output_dir;
  std::vector<std::pair<std::string, std::vector<std::string>>> splits;
  double fps = 40;
  int primitive_frames = kPrimitiveFrames;
  int clip_primitives = 10;
  int max_sequences = 0;
  int workers = 2;
};

// `gamma data import-bvh --skeleton FILE.yaml`: which BVH joint drives each SMPL-X body
// joint, and the file's units and axes. Built-in maps: bandai, cmu (retarget.cpp).
struct SkeletonMapConfig {
  std::string name;
  double unit = 0.01;
  std::string up_axis = "y";
  int skip_frames = 0;
  std::vector<std::pair<std::string, std::string>> joints;
};

DataSynthConfig loadDataSynthConfig(const std::string& path);
DataPrepareConfig loadDataPrepareConfig(const std::string& path);
std::string toYaml(const DataSynthConfig& c);
std::string toYaml(const DataPrepareConfig& c);

SkeletonMapConfig loadSkeletonMapConfig(const std::string& path);
SkeletonMapConfig loadSkeletonMapConfigText(const std::string& text, const std::string& origin);
std::string toYaml(const SkeletonMapConfig& c);

}  // namespace gm
