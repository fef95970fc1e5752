#include "data/data_config.h"

#include <algorithm>
#include <filesystem>

#include "core/config_section.h"

namespace gm {
using namespace config_detail;

namespace fs = std::filesystem;

namespace {

const char* kMarkersDoc = "marker-set JSON; empty: <body.model_dir>/markers_ssm2_67.json";

void describeDataSynth(Section& s, DataSynthConfig& c) {
  readBodyModel(s.sub("body"), c.body);
  s.path("markers", c.markers, kMarkersDoc);
  s.path("output_dir", c.output_dir, "sequences go to <output_dir>/<subset>/seq_NNNN.npz");
  s.counts("subsets", c.subsets, 1, 100000, "subset name -> number of sequences");
  s.number("duration", c.duration, 2, 600, "seconds", "length of each sequence");
  s.number("fps", c.fps, 10, 500, "Hz", "rate the sequences are written at");
  s.number("seed", c.seed, 0, 1.8e19, "", "random seed of bodies, paths and speeds");
  s.choice("gender", c.gender, {"random", "male", "female", "neutral"}, "body model per sequence");
  s.number("betas_std", c.betas_std, 0, 3, "standard deviations", "spread of sampled betas");
  s.number("speed_min", c.speed_min, 0.1, 3, "m/s", "slowest walking speed");
  s.number("speed_max", c.speed_max, 0.1, 3, "m/s", "fastest walking speed (>= speed_min)");
  s.number("workers", c.workers, 1, 64, "threads", "sequences written in parallel");
  s.finish();
  s.require(!c.output_dir.empty(), "output_dir", "a folder to write the sequences to");
  s.require(!c.subsets.empty(), "subsets", "at least one subset, e.g. {SynthTrain: 100}");
  s.require(c.speed_max >= c.speed_min, "speed_max", "a value >= speed_min");
  if (c.markers.empty()) c.markers = (fs::path(c.body.model_dir) / "markers_ssm2_67.json").string();
}

void describeDataPrepare(Section& s, DataPrepareConfig& c) {
  readBodyModel(s.sub("body"), c.body);
  s.path("markers", c.markers, kMarkersDoc);
  s.path("input_dir", c.input_dir, "folder whose sub-folders are subsets (CMU/, KIT/, ...)");
  s.path("output_dir", c.output_dir, "the <split>.h5 files are written here");
  s.lists("splits", c.splits, "split name -> its subsets (splits must be disjoint)");
  s.number("fps", c.fps, 1, 500, "Hz", "target rate (GAMMA: 40)");
  s.number("primitive_frames", c.primitive_frames, 2, 100, "frames",
           "frames per motion primitive (GAMMA: 10)");
  s.number("clip_primitives", c.clip_primitives, 1, 100, "count",
           "primitives per rollout clip (GAMMA: 10)");
  s.number("max_sequences", c.max_sequences, 0, 1e9, "count per split", "0 = all");
  s.number("workers", c.workers, 1, 64, "threads", "sequences read in parallel");
  s.finish();
  s.require(!c.input_dir.empty(), "input_dir", "a folder whose sub-folders are subsets");
  s.require(!c.output_dir.empty(), "output_dir", "a folder for the <split>.h5 files");
  s.require(!c.splits.empty(), "splits", "at least one split, e.g. {train: [CMU]}");
  // Test subsets must never appear in training.
  for (const auto& [name, subsets] : c.splits)
    for (const auto& sub : subsets)
      for (const auto& [other, osubs] : c.splits)
        s.require(other == name || std::find(osubs.begin(), osubs.end(), sub) == osubs.end(),
                  "splits." + name,
                  "disjoint splits, but subset '" + sub + "' is also in '" + other + "'");
  if (c.markers.empty()) c.markers = (fs::path(c.body.model_dir) / "markers_ssm2_67.json").string();
}

}  // namespace

DataSynthConfig loadDataSynthConfig(const std::string& path) {
  return readYaml<DataSynthConfig>(loadYamlFile(path), path, describeDataSynth);
}
std::string toYaml(const DataSynthConfig& c) {
  return emitYaml(c, describeDataSynth);
}

DataPrepareConfig loadDataPrepareConfig(const std::string& path) {
  return readYaml<DataPrepareConfig>(loadYamlFile(path), path, describeDataPrepare);
}
std::string toYaml(const DataPrepareConfig& c) {
  return emitYaml(c, describeDataPrepare);
}

namespace {

void describeSkeletonMap(Section& s, SkeletonMapConfig& c) {
  s.string("name", c.name, "label written into reports");
  s.number("unit", c.unit, 1e-4, 100, "m per file unit", "cm: 0.01; CMU: 0.056444");
  s.choice("up_axis", c.up_axis, {"y", "z"}, "the file's vertical axis (y is rotated to z)");
  s.number("skip_frames", c.skip_frames, 0, 1e6, "frames",
           "leading frames dropped (CMU: 1, a T-pose)");
  const std::string expect = "a mapping of SMPL-X body joint names to BVH joint names";
  s.pairs("joints", c.joints, expect,
          "which BVH joint drives each SMPL-X body joint; pelvis, both hips, knees and "
          "ankles are required, an unmapped joint follows its neighbours");
  s.finish();
  s.require(!c.joints.empty(), "joints", expect);
}

}  // namespace

SkeletonMapConfig loadSkeletonMapConfig(const std::string& path) {
  return readYaml<SkeletonMapConfig>(loadYamlFile(path), path, describeSkeletonMap);
}
SkeletonMapConfig loadSkeletonMapConfigText(const std::string& text, const std::string& origin) {
  return readYaml<SkeletonMapConfig>(parseYamlText(text, origin), origin, describeSkeletonMap);
}
std::string toYaml(const SkeletonMapConfig& c) {
  return emitYaml(c, describeSkeletonMap);
}

}  // namespace gm
