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

BodyDemoConfig loadBodyDemoConfig(const std::string& path) {
  BodyDemoConfig c;
  Section s(loadYamlFile(path), path, "");
  readBodyModel(s.sub("body"), c.body);
  s.path("markers", c.markers);
  s.number("num_bodies", c.num_bodies, 1, 100, "count");
  s.number("seed", c.seed, 0, 1.8e19, "");
  s.choice("gender", c.gender, {"random", "male", "female", "neutral"});
  s.number("betas_std", c.betas_std, 0, 3, "standard deviations");
  s.number("pose_std", c.pose_std, 0, 1, "radians");
  s.number("spacing", c.spacing, 0.1, 10, "metres");
  s.path("output", c.output);
  s.finish();
  if (c.output.empty()) s.fail("output", "a path for the OBJ file to write");
  if (c.markers.empty()) c.markers = (fs::path(c.body.model_dir) / "markers_ssm2_67.json").string();
  return c;
}

DataSynthConfig loadDataSynthConfig(const std::string& path) {
  DataSynthConfig c;
  Section s(loadYamlFile(path), path, "");
  readBodyModel(s.sub("body"), c.body);
  s.path("markers", c.markers);
  s.path("output_dir", c.output_dir);
  s.counts("subsets", c.subsets, 1, 100000);
  s.number("duration", c.duration, 2, 600, "seconds");
  s.number("fps", c.fps, 10, 500, "Hz");
  s.number("seed", c.seed, 0, 1.8e19, "");
  s.choice("gender", c.gender, {"random", "male", "female", "neutral"});
  s.number("betas_std", c.betas_std, 0, 3, "standard deviations");
  s.number("speed_min", c.speed_min, 0.1, 3, "m/s");
  s.number("speed_max", c.speed_max, 0.1, 3, "m/s");
  s.number("workers", c.workers, 1, 64, "threads");
  s.finish();
  if (c.output_dir.empty()) s.fail("output_dir", "a folder to write the sequences to");
  if (c.subsets.empty()) s.fail("subsets", "at least one subset, e.g. {SynthTrain: 100}");
  if (c.speed_max < c.speed_min) s.fail("speed_max", "a value >= speed_min");
  if (c.markers.empty()) c.markers = (fs::path(c.body.model_dir) / "markers_ssm2_67.json").string();
  return c;
}

DataPrepareConfig loadDataPrepareConfig(const std::string& path) {
  DataPrepareConfig c;
  Section s(loadYamlFile(path), path, "");
  readBodyModel(s.sub("body"), c.body);
  s.path("markers", c.markers);
  s.path("input_dir", c.input_dir);
  s.path("output_dir", c.output_dir);
  s.lists("splits", c.splits);
  s.number("fps", c.fps, 1, 500, "Hz");
  s.number("primitive_frames", c.primitive_frames, 2, 100, "frames");
  s.number("clip_primitives", c.clip_primitives, 1, 100, "count");
  s.number("max_sequences", c.max_sequences, 0, 1e9, "count per split");
  s.number("workers", c.workers, 1, 64, "threads");
  s.finish();
  if (c.input_dir.empty()) s.fail("input_dir", "a folder whose sub-folders are subsets");
  if (c.output_dir.empty()) s.fail("output_dir", "a folder for the <split>.h5 files");
  if (c.splits.empty()) s.fail("splits", "at least one split, e.g. {train: [CMU]}");
  // Test subsets must never appear in training.
  for (const auto& [name, subsets] : c.splits)
    for (const auto& sub : subsets)
      for (const auto& [other, osubs] : c.splits)
        if (other != name && std::find(osubs.begin(), osubs.end(), sub) != osubs.end())
          s.fail("splits." + name,
                 "disjoint splits, but subset '" + sub + "' is also in '" + other + "'");
  if (c.markers.empty()) c.markers = (fs::path(c.body.model_dir) / "markers_ssm2_67.json").string();
  return c;
}

namespace {

void readOptim(Section s, OptimConfig& o) {
  s.number("learning_rate", o.learning_rate, 1e-7, 1, "Adam step size");
  s.number("batch_size", o.batch_size, 1, 65536, "windows");
  s.number("num_epochs", o.num_epochs, 1, 100000, "epochs");
  s.number("num_epochs_fix", o.num_epochs_fix, 0, 100000, "epochs");
  s.number("grad_clip", o.grad_clip, 0, 1e6, "L2 norm, 0 = off");
  s.number("save_every", o.save_every, 1, 100000, "epochs");
  s.number("seed", o.seed, 0, 1.8e19, "");
  s.finish();
  if (o.num_epochs_fix > o.num_epochs) s.fail(s.full("num_epochs_fix"), "a value <= num_epochs");
}

void readTrainData(Section s, TrainDataConfig& d, const std::string& file) {
  s.path("train", d.train);
  s.path("val", d.val);
  s.note("mix", "a list of {file: PATH, weight: W} mixed into each epoch");
  YAML::Node mix = s.take("mix");
  if (mix) {
    if (!mix.IsSequence()) s.fail(s.full("mix"), "a list of {file, weight} mappings");
    for (size_t i = 0; i < mix.size(); ++i) {
      Section m(mix[i], file, s.full("mix[" + std::to_string(i) + "]"));
      TrainDataConfig::Mix x;
      m.path("file", x.file);
      m.number("weight", x.weight, 0.001, 100, "draws per row and epoch");
      m.finish();
      if (x.file.empty()) m.fail(m.full("file"), "a path to a prepared .h5 file");
      d.mix.push_back(x);
    }
  }
  s.finish();
  if (d.train.empty()) s.fail(s.full("train"), "a path to a prepared .h5 file");
  if (d.val.empty()) s.fail(s.full("val"), "a path to a prepared .h5 file");
}

void requireOutput(Section& s, const std::string& out) {
  if (out.empty()) s.fail("output_dir", "a folder for checkpoints and logs");
}

}  // namespace

namespace {
TrainPredictorConfig parseTrainPredictor(const YAML::Node& root, const std::string& path) {
  TrainPredictorConfig c;
  Section s(root, path, "");
  readTrainData(s.sub("data"), c.data, path);
  s.path("output_dir", c.output_dir);
  Section m = s.sub("model");
  m.number("t_his", c.t_his, 1, 2, "seed frames");
  m.number("h_dim", c.h_dim, 8, 4096, "");
  m.number("z_dim", c.z_dim, 1, 1024, "");
  m.boolean("residual", c.residual);
  m.finish();
  Section l = s.sub("loss");
  l.number("weight_rec", c.weight_rec, 0, 1e3, "");
  l.number("weight_td", c.weight_td, 0, 1e3, "");
  l.number("weight_kld", c.weight_kld, 0, 1e3, "");
  l.boolean("robust_kld", c.robust_kld);
  l.finish();
  Section r = s.sub("rollout");
  r.boolean("enabled", c.rollout);
  r.number("max_rollout", c.max_rollout, 1, 100, "primitives");
  r.finish();
  Section g = s.sub("goal");
  g.boolean("enabled", c.goal_cond);
  g.number("max_distance", c.goal_max_distance, 0, 100, "m");
  g.finish();
  readOptim(s.sub("optim"), c.optim);
  s.finish();
  requireOutput(s, c.output_dir);
  if (c.goal_cond && c.rollout)
    s.fail("goal.enabled", "false with rollout.enabled (the g-CVAE trains on single primitives)");
  return c;
}
}  // namespace

TrainPredictorConfig loadTrainPredictorConfig(const std::string& path) {
  return parseTrainPredictor(loadYamlFile(path), path);
}

TrainPredictorConfig loadTrainPredictorConfigText(const std::string& text,
                                                  const std::string& origin) {
  return parseTrainPredictor(parseYamlText(text, origin), origin);
}

namespace {
TrainRegressorConfig parseTrainRegressor(const YAML::Node& root, const std::string& path) {
  TrainRegressorConfig c;
  Section s(root, path, "");
  readTrainData(s.sub("data"), c.data, path);
  readBodyModel(s.sub("body"), c.body);
  s.choice("gender", c.gender, {"male", "female", "neutral"});
  s.path("output_dir", c.output_dir);
  Section m = s.sub("model");
  m.number("h_dim", c.h_dim, 8, 4096, "");
  m.number("n_blocks", c.n_blocks, 1, 100, "count");
  m.number("n_recur", c.n_recur, 1, 20, "count");
  m.finish();
  Section l = s.sub("loss");
  l.number("weight_rec", c.weight_rec, 0, 1e3, "");
  l.number("weight_hand", c.weight_hand, 0, 1e3, "");
  l.finish();
  readOptim(s.sub("optim"), c.optim);
  s.finish();
  requireOutput(s, c.output_dir);
  return c;
}
}  // namespace

TrainRegressorConfig loadTrainRegressorConfig(const std::string& path) {
  return parseTrainRegressor(loadYamlFile(path), path);
}

TrainRegressorConfig loadTrainRegressorConfigText(const std::string& text,
                                                  const std::string& origin) {
  return parseTrainRegressor(parseYamlText(text, origin), origin);
}

namespace {
TrainPosePriorConfig parseTrainPosePrior(const YAML::Node& root, const std::string& path) {
  TrainPosePriorConfig c;
  Section s(root, path, "");
  readTrainData(s.sub("data"), c.data, path);
  s.path("output_dir", c.output_dir);
  Section m = s.sub("model");
  m.number("h_dim", c.h_dim, 8, 4096, "");
  m.number("z_dim", c.z_dim, 1, 512, "");
  m.finish();
  Section l = s.sub("loss");
  l.number("weight_kld", c.weight_kld, 0, 1e3, "");
  l.finish();
  readOptim(s.sub("optim"), c.optim);
  s.finish();
  requireOutput(s, c.output_dir);
  return c;
}
}  // namespace

TrainPosePriorConfig loadTrainPosePriorConfig(const std::string& path) {
  return parseTrainPosePrior(loadYamlFile(path), path);
}

TrainPosePriorConfig loadTrainPosePriorConfigText(const std::string& text,
                                                  const std::string& origin) {
  return parseTrainPosePrior(parseYamlText(text, origin), origin);
}

namespace {}  // namespace

std::string toYaml(const DataSynthConfig& c) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  emitBody(e, c.body);
  e << YAML::Key << "markers" << YAML::Value << c.markers;
  e << YAML::Key << "output_dir" << YAML::Value << c.output_dir;
  e << YAML::Key << "subsets" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : c.subsets) e << YAML::Key << k << YAML::Value << v;
  e << YAML::EndMap;
  e << YAML::Key << "duration" << YAML::Value << c.duration;
  e << YAML::Key << "fps" << YAML::Value << c.fps;
  e << YAML::Key << "seed" << YAML::Value << c.seed;
  e << YAML::Key << "gender" << YAML::Value << c.gender;
  e << YAML::Key << "betas_std" << YAML::Value << c.betas_std;
  e << YAML::Key << "speed_min" << YAML::Value << c.speed_min;
  e << YAML::Key << "speed_max" << YAML::Value << c.speed_max;
  e << YAML::Key << "workers" << YAML::Value << c.workers;
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

std::string toYaml(const DataPrepareConfig& c) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  emitBody(e, c.body);
  e << YAML::Key << "markers" << YAML::Value << c.markers;
  e << YAML::Key << "input_dir" << YAML::Value << c.input_dir;
  e << YAML::Key << "output_dir" << YAML::Value << c.output_dir;
  e << YAML::Key << "splits" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : c.splits) {
    e << YAML::Key << k << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const auto& x : v) e << x;
    e << YAML::EndSeq;
  }
  e << YAML::EndMap;
  e << YAML::Key << "fps" << YAML::Value << c.fps;
  e << YAML::Key << "primitive_frames" << YAML::Value << c.primitive_frames;
  e << YAML::Key << "clip_primitives" << YAML::Value << c.clip_primitives;
  e << YAML::Key << "max_sequences" << YAML::Value << c.max_sequences;
  e << YAML::Key << "workers" << YAML::Value << c.workers;
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

namespace {
SkeletonMapConfig readSkeletonMap(const YAML::Node& root, const std::string& origin) {
  SkeletonMapConfig c;
  Section s(root, origin, "");
  s.string("name", c.name);
  s.number("unit", c.unit, 1e-4, 100, "m per file unit");
  s.choice("up_axis", c.up_axis, {"y", "z"});
  s.number("skip_frames", c.skip_frames, 0, 1e6, "frames");
  s.note("joints", "a mapping of SMPL-X body joint names to BVH joint names");
  YAML::Node j = s.take("joints");
  const std::string expect = "a mapping of SMPL-X body joint names to BVH joint names";
  if (!j || !j.IsMap()) s.fail("joints", expect);
  for (const auto& kv : j) {
    if (!kv.second.IsScalar()) s.fail("joints." + kv.first.as<std::string>(), expect);
    c.joints.emplace_back(kv.first.as<std::string>(), kv.second.Scalar());
  }
  s.finish();
  return c;
}
}  // namespace

SkeletonMapConfig loadSkeletonMapConfig(const std::string& path) {
  return readSkeletonMap(loadYamlFile(path), path);
}

SkeletonMapConfig loadSkeletonMapConfigText(const std::string& text, const std::string& origin) {
  return readSkeletonMap(parseYamlText(text, origin), origin);
}

std::string toYaml(const SkeletonMapConfig& c) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  kv(e, "name", c.name);
  kv(e, "unit", c.unit);
  kv(e, "up_axis", c.up_axis);
  kv(e, "skip_frames", c.skip_frames);
  e << YAML::Key << "joints" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : c.joints) kv(e, k.c_str(), v);
  e << YAML::EndMap << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

std::string toYaml(const BodyDemoConfig& c) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "body" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "model_dir" << YAML::Value << c.body.model_dir;
  e << YAML::Key << "num_betas" << YAML::Value << c.body.num_betas;
  e << YAML::Key << "num_pca_comps" << YAML::Value << c.body.num_pca_comps;
  e << YAML::Key << "flat_hand_mean" << YAML::Value << c.body.flat_hand_mean;
  e << YAML::EndMap;
  e << YAML::Key << "markers" << YAML::Value << c.markers;
  e << YAML::Key << "num_bodies" << YAML::Value << c.num_bodies;
  e << YAML::Key << "seed" << YAML::Value << c.seed;
  e << YAML::Key << "gender" << YAML::Value << c.gender;
  e << YAML::Key << "betas_std" << YAML::Value << c.betas_std;
  e << YAML::Key << "pose_std" << YAML::Value << c.pose_std;
  e << YAML::Key << "spacing" << YAML::Value << c.spacing;
  e << YAML::Key << "output" << YAML::Value << c.output;
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

namespace {
void emitOptim(YAML::Emitter& e, const OptimConfig& o) {
  e << YAML::Key << "optim" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "learning_rate" << YAML::Value << o.learning_rate;
  e << YAML::Key << "batch_size" << YAML::Value << o.batch_size;
  e << YAML::Key << "num_epochs" << YAML::Value << o.num_epochs;
  e << YAML::Key << "num_epochs_fix" << YAML::Value << o.num_epochs_fix;
  e << YAML::Key << "grad_clip" << YAML::Value << o.grad_clip;
  e << YAML::Key << "save_every" << YAML::Value << o.save_every;
  e << YAML::Key << "seed" << YAML::Value << o.seed;
  e << YAML::EndMap;
}
void emitData(YAML::Emitter& e, const TrainDataConfig& d) {
  e << YAML::Key << "data" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "train" << YAML::Value << d.train;
  e << YAML::Key << "val" << YAML::Value << d.val;
  if (!d.mix.empty()) {
    e << YAML::Key << "mix" << YAML::Value << YAML::BeginSeq;
    for (const auto& m : d.mix)
      e << YAML::Flow << YAML::BeginMap << YAML::Key << "file" << YAML::Value << m.file << YAML::Key
        << "weight" << YAML::Value << m.weight << YAML::EndMap;
    e << YAML::EndSeq;
  }
  e << YAML::EndMap;
}
}  // namespace

std::string toYaml(const TrainPredictorConfig& c) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  emitData(e, c.data);
  kv(e, "output_dir", c.output_dir);
  e << YAML::Key << "model" << YAML::Value << YAML::BeginMap;
  kv(e, "t_his", c.t_his);
  kv(e, "h_dim", c.h_dim);
  kv(e, "z_dim", c.z_dim);
  kv(e, "residual", c.residual);
  e << YAML::EndMap << YAML::Key << "loss" << YAML::Value << YAML::BeginMap;
  kv(e, "weight_rec", c.weight_rec);
  kv(e, "weight_td", c.weight_td);
  kv(e, "weight_kld", c.weight_kld);
  kv(e, "robust_kld", c.robust_kld);
  e << YAML::EndMap << YAML::Key << "rollout" << YAML::Value << YAML::BeginMap;
  kv(e, "enabled", c.rollout);
  kv(e, "max_rollout", c.max_rollout);
  e << YAML::EndMap << YAML::Key << "goal" << YAML::Value << YAML::BeginMap;
  kv(e, "enabled", c.goal_cond);
  kv(e, "max_distance", c.goal_max_distance);
  e << YAML::EndMap;
  emitOptim(e, c.optim);
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

std::string toYaml(const TrainRegressorConfig& c) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  emitData(e, c.data);
  emitBody(e, c.body);
  kv(e, "gender", c.gender);
  kv(e, "output_dir", c.output_dir);
  e << YAML::Key << "model" << YAML::Value << YAML::BeginMap;
  kv(e, "h_dim", c.h_dim);
  kv(e, "n_blocks", c.n_blocks);
  kv(e, "n_recur", c.n_recur);
  e << YAML::EndMap << YAML::Key << "loss" << YAML::Value << YAML::BeginMap;
  kv(e, "weight_rec", c.weight_rec);
  kv(e, "weight_hand", c.weight_hand);
  e << YAML::EndMap;
  emitOptim(e, c.optim);
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

std::string toYaml(const TrainPosePriorConfig& c) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  emitData(e, c.data);
  kv(e, "output_dir", c.output_dir);
  e << YAML::Key << "model" << YAML::Value << YAML::BeginMap;
  kv(e, "h_dim", c.h_dim);
  kv(e, "z_dim", c.z_dim);
  e << YAML::EndMap << YAML::Key << "loss" << YAML::Value << YAML::BeginMap;
  kv(e, "weight_kld", c.weight_kld);
  e << YAML::EndMap;
  emitOptim(e, c.optim);
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace gm
