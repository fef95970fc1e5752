#include "core/config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>
#include <vector>

#include "core/error.h"

namespace fs = std::filesystem;

namespace gm {
namespace {

// A YAML mapping being read: remembers which keys were consumed so that unknown
// keys can be reported, and formats every error with file and full key path.
class Section {
 public:
  Section(YAML::Node node, std::string file, std::string prefix)
      : node_(std::move(node)), file_(std::move(file)), prefix_(std::move(prefix)) {
    if (node_ && !node_.IsNull() && !node_.IsMap())
      fail(prefix_.empty() ? "(top level)" : prefix_, "a mapping of keys");
  }

  [[noreturn]] void fail(const std::string& key, const std::string& expected) const {
    throw ConfigError(file_ + ": key '" + key + "': expected " + expected);
  }
  std::string full(const std::string& key) const {
    return prefix_.empty() ? key : prefix_ + "." + key;
  }

  YAML::Node take(const std::string& key) {
    used_.insert(key);
    return node_ ? node_[key] : YAML::Node();
  }

  template <typename T>
  void number(const std::string& key, T& out, double lo, double hi, const std::string& unit) {
    YAML::Node v = take(key);
    if (!v) return;
    const std::string expect = std::string(std::is_integral<T>::value ? "an integer" : "a number") +
                               " in [" + fmt(lo) + ", " + fmt(hi) + "]" +
                               (unit.empty() ? "" : " (" + unit + ")");
    if (!v.IsScalar()) fail(full(key), expect);
    T x;
    try {
      x = v.as<T>();
    } catch (const YAML::Exception&) {
      fail(full(key), expect + ", got '" + v.Scalar() + "'");
    }
    if (static_cast<double>(x) < lo || static_cast<double>(x) > hi)
      fail(full(key), expect + ", got " + v.Scalar());
    out = x;
  }

  void boolean(const std::string& key, bool& out) {
    YAML::Node v = take(key);
    if (!v) return;
    try {
      out = v.as<bool>();
    } catch (const YAML::Exception&) {
      fail(full(key), "true or false, got '" + (v.IsScalar() ? v.Scalar() : "?") + "'");
    }
  }

  void string(const std::string& key, std::string& out) {
    YAML::Node v = take(key);
    if (!v) return;
    if (!v.IsScalar()) fail(full(key), "a string");
    out = v.Scalar();
  }

  void choice(const std::string& key, std::string& out, const std::vector<std::string>& options) {
    std::string v = out;
    string(key, v);
    for (const auto& o : options)
      if (o == v) {
        out = v;
        return;
      }
    std::string list;
    for (const auto& o : options) list += (list.empty() ? "" : ", ") + o;
    fail(full(key), "one of " + list + ", got '" + v + "'");
  }

  void path(const std::string& key, std::string& out) {
    std::string v;
    string(key, v);
    if (!v.empty()) out = resolveConfigPath(v, file_, full(key));
  }

  // A missing section reads as an empty one, so its keys keep their defaults.
  Section sub(const std::string& key) {
    YAML::Node v = take(key);
    return Section(v ? v : YAML::Node(YAML::NodeType::Map), file_, full(key));
  }

  // A mapping NAME -> integer count.
  void counts(const std::string& key, std::vector<std::pair<std::string, int>>& out, int lo,
              int hi) {
    YAML::Node v = take(key);
    if (!v) return;
    const std::string expect =
        "a mapping of names to integers in [" + fmt(lo) + ", " + fmt(hi) + "]";
    if (!v.IsMap()) fail(full(key), expect);
    out.clear();
    for (const auto& kv : v) {
      int n = 0;
      try {
        n = kv.second.as<int>();
      } catch (const YAML::Exception&) {
        fail(full(key) + "." + kv.first.as<std::string>(), expect);
      }
      if (n < lo || n > hi) fail(full(key) + "." + kv.first.as<std::string>(), expect);
      out.emplace_back(kv.first.as<std::string>(), n);
    }
  }

  // A mapping NAME -> list of strings.
  void lists(const std::string& key,
             std::vector<std::pair<std::string, std::vector<std::string>>>& out) {
    YAML::Node v = take(key);
    if (!v) return;
    const std::string expect = "a mapping of split names to lists of subset folder names";
    if (!v.IsMap()) fail(full(key), expect);
    out.clear();
    for (const auto& kv : v) {
      if (!kv.second.IsSequence()) fail(full(key) + "." + kv.first.as<std::string>(), expect);
      std::vector<std::string> items;
      for (const auto& it : kv.second) {
        if (!it.IsScalar()) fail(full(key) + "." + kv.first.as<std::string>(), expect);
        items.push_back(it.Scalar());
      }
      out.emplace_back(kv.first.as<std::string>(), items);
    }
  }

  // Call after reading every known key.
  void finish() const {
    if (!node_ || node_.IsNull()) return;
    for (const auto& kv : node_) {
      const std::string k = kv.first.as<std::string>();
      if (!used_.count(k))
        throw ConfigError(file_ + ": unknown key '" + full(k) + "'" +
                          (prefix_.empty() ? "" : " in section '" + prefix_ + "'"));
    }
  }

 private:
  static std::string fmt(double v) {
    std::ostringstream os;
    os << v;
    return os.str();
  }
  YAML::Node node_;
  std::string file_, prefix_;
  std::set<std::string> used_;
};

YAML::Node loadYamlFile(const std::string& path) {
  if (!fs::exists(path)) throw ConfigError(path + ": config file not found");
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": invalid YAML: " + e.what());
  }
}

void readBodyModel(Section s, BodyModelConfig& c) {
  s.path("model_dir", c.model_dir);
  s.number("num_betas", c.num_betas, 1, 300, "count");
  s.number("num_pca_comps", c.num_pca_comps, 1, 45, "count per hand");
  s.boolean("flat_hand_mean", c.flat_hand_mean);
  s.finish();
  if (c.model_dir.empty()) s.fail(s.full("model_dir"), "a path to a folder of SMPLX_*.npz files");
}

}  // namespace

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

void readTrainData(Section s, TrainDataConfig& d) {
  s.path("train", d.train);
  s.path("val", d.val);
  s.finish();
  if (d.train.empty()) s.fail(s.full("train"), "a path to a prepared .h5 file");
  if (d.val.empty()) s.fail(s.full("val"), "a path to a prepared .h5 file");
}

void requireOutput(Section& s, const std::string& out) {
  if (out.empty()) s.fail("output_dir", "a folder for checkpoints and logs");
}

}  // namespace

TrainPredictorConfig loadTrainPredictorConfig(const std::string& path) {
  TrainPredictorConfig c;
  Section s(loadYamlFile(path), path, "");
  readTrainData(s.sub("data"), c.data);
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
  readOptim(s.sub("optim"), c.optim);
  s.finish();
  requireOutput(s, c.output_dir);
  return c;
}

TrainRegressorConfig loadTrainRegressorConfig(const std::string& path) {
  TrainRegressorConfig c;
  Section s(loadYamlFile(path), path, "");
  readTrainData(s.sub("data"), c.data);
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

TrainPosePriorConfig loadTrainPosePriorConfig(const std::string& path) {
  TrainPosePriorConfig c;
  Section s(loadYamlFile(path), path, "");
  readTrainData(s.sub("data"), c.data);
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

namespace {
void emitBody(YAML::Emitter& e, const BodyModelConfig& b) {
  e << YAML::Key << "body" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "model_dir" << YAML::Value << b.model_dir;
  e << YAML::Key << "num_betas" << YAML::Value << b.num_betas;
  e << YAML::Key << "num_pca_comps" << YAML::Value << b.num_pca_comps;
  e << YAML::Key << "flat_hand_mean" << YAML::Value << b.flat_hand_mean;
  e << YAML::EndMap;
}
}  // namespace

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
  e << YAML::EndMap;
}
template <typename T>
void kv(YAML::Emitter& e, const char* k, const T& v) {
  e << YAML::Key << k << YAML::Value << v;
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
