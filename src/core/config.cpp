#include "core/config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>
#include <vector>

#include "core/config_section.h"
#include "core/error.h"

namespace fs = std::filesystem;

namespace gm {
using namespace config_detail;
std::string resolveConfigPath(const std::string& value, const std::string& config_file,
                              const std::string& key) {
  for (const std::string var : {"${GAMMA_DATA}", "$GAMMA_DATA"}) {
    if (value.rfind(var, 0) == 0) {
      const char* env = std::getenv("GAMMA_DATA");
      if (!env || !*env)
        throw ConfigError(config_file + ": key '" + key + "': path '" + value +
                          "' uses GAMMA_DATA, but that environment variable is not set");
      std::string rest = value.substr(var.size());
      while (!rest.empty() && rest[0] == '/') rest.erase(0, 1);
      return (fs::path(env) / rest).lexically_normal().string();
    }
  }
  fs::path p(value);
  if (p.is_absolute()) return p.lexically_normal().string();
  fs::path base = fs::path(config_file).parent_path();
  return (base / p).lexically_normal().string();
}

namespace {

const char* kMarkersDoc = "marker-set JSON; empty: <body.model_dir>/markers_ssm2_67.json";

void describeBodyDemo(Section& s, BodyDemoConfig& c) {
  readBodyModel(s.sub("body"), c.body);
  s.path("markers", c.markers, kMarkersDoc);
  s.number("num_bodies", c.num_bodies, 1, 100, "count", "bodies written side by side");
  s.number("seed", c.seed, 0, 1.8e19, "", "random seed of shapes, genders and poses");
  s.choice("gender", c.gender, {"random", "male", "female", "neutral"}, "body model of each body");
  s.number("betas_std", c.betas_std, 0, 3, "standard deviations", "spread of sampled betas");
  s.number("pose_std", c.pose_std, 0, 1, "radians", "std-dev of random body-joint rotations");
  s.number("spacing", c.spacing, 0.1, 10, "metres", "distance between bodies along x");
  s.path("output", c.output, "OBJ file to write (markers go to <stem>_markers.obj)");
  s.finish();
  s.require(!c.output.empty(), "output", "a path for the OBJ file to write");
  if (c.markers.empty()) c.markers = (fs::path(c.body.model_dir) / "markers_ssm2_67.json").string();
}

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

BodyDemoConfig loadBodyDemoConfig(const std::string& path) {
  return readYaml<BodyDemoConfig>(loadYamlFile(path), path, describeBodyDemo);
}
std::string toYaml(const BodyDemoConfig& c) {
  return emitYaml(c, describeBodyDemo);
}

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

void readOptim(Section s, OptimConfig& o) {
  s.number("learning_rate", o.learning_rate, 1e-7, 1, "Adam step size",
           "learning rate at the start (constant for num_epochs_fix epochs)");
  s.number("batch_size", o.batch_size, 1, 65536, "windows", "training windows per step");
  s.number("num_epochs", o.num_epochs, 1, 100000, "epochs", "length of the training");
  s.number("num_epochs_fix", o.num_epochs_fix, 0, 100000, "epochs",
           "constant learning rate for these, then linear decay to 0 (<= num_epochs)");
  s.number("grad_clip", o.grad_clip, 0, 1e6, "L2 norm, 0 = off", "gradient norm clip");
  s.number("save_every", o.save_every, 1, 100000, "epochs",
           "checkpoint period (the last epoch is always saved)");
  s.number("seed", o.seed, 0, 1.8e19, "", "batches and noise are derived from (seed, epoch)");
  s.finish();
  s.require(o.num_epochs_fix <= o.num_epochs, s.full("num_epochs_fix"), "a value <= num_epochs");
}

void readTrainData(Section s, TrainDataConfig& d) {
  s.path("train", d.train, "<split>.h5 from `gamma data prepare`");
  s.path("val", d.val, "validation split");
  s.items("mix", d.mix, TrainDataConfig::Mix{}, ItemStyle{true, false},
          "a list of {file, weight} mappings",
          "further training files: each epoch draws round(weight x rows) rows of each beside "
          "every row of `train` once (weight < 1: an evenly spaced subset, > 1: rows "
          "repeated)",
          [](Section& m, TrainDataConfig::Mix& x) {
            m.path("file", x.file, "a prepared .h5 with the same markers");
            m.number("weight", x.weight, 0.001, 100, "draws per row and epoch",
                     "rows of this file drawn per epoch, as a multiple of its size");
            m.finish();
            m.require(!x.file.empty(), m.full("file"), "a path to a prepared .h5 file");
          });
  s.finish();
  s.require(!d.train.empty(), s.full("train"), "a path to a prepared .h5 file");
  s.require(!d.val.empty(), s.full("val"), "a path to a prepared .h5 file");
}

const char* kOutputDoc = "checkpoints, log.csv, losses.png and config.yaml go here";

void requireOutput(Section& s, const std::string& out) {
  s.require(!out.empty(), "output_dir", "a folder for checkpoints and logs");
}

void describeTrainPredictor(Section& s, TrainPredictorConfig& c) {
  readTrainData(s.sub("data"), c.data);
  s.path("output_dir", c.output_dir, kOutputDoc);
  Section m = s.sub("model");
  m.number("t_his", c.t_his, 1, 2, "seed frames", "the 1-frame and 2-frame models");
  m.number("h_dim", c.h_dim, 8, 4096, "", "hidden width of the encoder and decoder GRUs");
  m.number("z_dim", c.z_dim, 1, 1024, "", "latent size");
  m.boolean("residual", c.residual, "the decoder predicts offsets from the last seed frame");
  m.finish();
  Section l = s.sub("loss");
  l.number("weight_rec", c.weight_rec, 0, 1e3, "", "L1 reconstruction (Eq. 1)");
  l.number("weight_td", c.weight_td, 0, 1e3, "", "L1 of temporal differences (lambda in Eq. 1)");
  l.number("weight_kld", c.weight_kld, 0, 1e3, "", "KL divergence term");
  l.boolean("robust_kld", c.robust_kld, "Psi(s) = sqrt(1 + s^2) - 1 on the KLD (paper 3.2)");
  l.finish();
  Section r = s.sub("rollout");
  r.boolean("enabled", c.rollout, "fine-tune over chained primitives of the rollout clips");
  r.number("max_rollout", c.max_rollout, 1, 100, "primitives", "longest chain trained");
  r.finish();
  Section g = s.sub("goal");
  g.boolean("enabled", c.goal_cond,
            "g-CVAE (the Table-1 baseline): the seed encoder also sees the Eq. 3 goal "
            "features, goals drawn on the ray through the data's own future pelvis");
  g.number("max_distance", c.goal_max_distance, 0, 100, "m",
           "training goals lie on the ray from the primitive's first to its last pelvis, "
           "at a distance uniform in [its travel, this] (primitives moving < 5 cm: their "
           "last pelvis)");
  g.finish();
  readOptim(s.sub("optim"), c.optim);
  s.finish();
  requireOutput(s, c.output_dir);
  s.require(!(c.goal_cond && c.rollout), "goal.enabled",
            "false with rollout.enabled (the g-CVAE trains on single primitives)");
}

void describeTrainRegressor(Section& s, TrainRegressorConfig& c) {
  readTrainData(s.sub("data"), c.data);
  readBodyModel(s.sub("body"), c.body);
  s.choice("gender", c.gender, {"male", "female", "neutral"}, "body model the regressor is for");
  s.path("output_dir", c.output_dir, kOutputDoc);
  Section m = s.sub("model");
  m.number("h_dim", c.h_dim, 8, 4096, "", "hidden width");
  m.number("n_blocks", c.n_blocks, 1, 100, "count", "residual blocks");
  m.number("n_recur", c.n_recur, 1, 20, "count", "recurrent refinement passes");
  m.finish();
  Section l = s.sub("loss");
  l.number("weight_rec", c.weight_rec, 0, 1e3, "", "L1 of the markers through the body (Eq. 2)");
  l.number("weight_hand", c.weight_hand, 0, 1e3, "", "hand-PCA L2 (alpha in Eq. 2)");
  l.finish();
  readOptim(s.sub("optim"), c.optim);
  s.finish();
  requireOutput(s, c.output_dir);
}

void describeTrainPosePrior(Section& s, TrainPosePriorConfig& c) {
  readTrainData(s.sub("data"), c.data);
  s.path("output_dir", c.output_dir, kOutputDoc);
  Section m = s.sub("model");
  m.number("h_dim", c.h_dim, 8, 4096, "", "hidden width");
  m.number("z_dim", c.z_dim, 1, 512, "", "latent size");
  m.finish();
  Section l = s.sub("loss");
  l.number("weight_kld", c.weight_kld, 0, 1e3, "", "KL divergence term");
  l.finish();
  readOptim(s.sub("optim"), c.optim);
  s.finish();
  requireOutput(s, c.output_dir);
}

}  // namespace

TrainPredictorConfig loadTrainPredictorConfig(const std::string& path) {
  return readYaml<TrainPredictorConfig>(loadYamlFile(path), path, describeTrainPredictor);
}
TrainPredictorConfig loadTrainPredictorConfigText(const std::string& text,
                                                  const std::string& origin) {
  return readYaml<TrainPredictorConfig>(parseYamlText(text, origin), origin,
                                        describeTrainPredictor);
}
std::string toYaml(const TrainPredictorConfig& c) {
  return emitYaml(c, describeTrainPredictor);
}

TrainRegressorConfig loadTrainRegressorConfig(const std::string& path) {
  return readYaml<TrainRegressorConfig>(loadYamlFile(path), path, describeTrainRegressor);
}
TrainRegressorConfig loadTrainRegressorConfigText(const std::string& text,
                                                  const std::string& origin) {
  return readYaml<TrainRegressorConfig>(parseYamlText(text, origin), origin,
                                        describeTrainRegressor);
}
std::string toYaml(const TrainRegressorConfig& c) {
  return emitYaml(c, describeTrainRegressor);
}

TrainPosePriorConfig loadTrainPosePriorConfig(const std::string& path) {
  return readYaml<TrainPosePriorConfig>(loadYamlFile(path), path, describeTrainPosePrior);
}
TrainPosePriorConfig loadTrainPosePriorConfigText(const std::string& text,
                                                  const std::string& origin) {
  return readYaml<TrainPosePriorConfig>(parseYamlText(text, origin), origin,
                                        describeTrainPosePrior);
}
std::string toYaml(const TrainPosePriorConfig& c) {
  return emitYaml(c, describeTrainPosePrior);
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
