#include "models/load.h"

#include <torch/types.h>
#include <yaml-cpp/yaml.h>

#include <optional>

#include "core/error.h"
#include "core/layout.h"
#include "models/checkpoint.h"

namespace gm {

void visitOptions(OptionsYaml& y, MarkerPredictorOptions& o) {
  y.field("in_dim", o.in_dim());
  y.field("h_dim", o.h_dim());
  y.field("z_dim", o.z_dim());
  y.field("t_his", o.t_his());
  y.field("t_pred", o.t_pred());
  y.field("hdims_mlp", o.hdims_mlp());
  y.field("residual", o.residual());
  y.field("goal_dim", o.goal_dim());
}

void visitOptions(OptionsYaml& y, BodyRegressorOptions& o) {
  y.field("in_dim", o.in_dim());
  y.field("num_betas", o.num_betas());
  y.field("h_dim", o.h_dim());
  y.field("n_blocks", o.n_blocks());
  y.field("n_recur", o.n_recur());
  y.field("gender", o.gender());
}

void visitOptions(OptionsYaml& y, PosePriorOptions& o) {
  y.field("pose_dim", o.pose_dim());
  y.field("h_dim", o.h_dim());
  y.field("z_dim", o.z_dim());
}

void visitOptions(OptionsYaml& y, GammaPolicyOptions& o) {
  y.field("state_dim", o.state_dim());
  y.field("h_dim", o.h_dim());
  y.field("z_dim", o.z_dim());
  y.field("n_blocks", o.n_blocks());
  y.field("min_logvar", o.min_logvar());
  y.field("max_logvar", o.max_logvar());
  if (y.has("map_cells")) y.field("map_cells", o.map_cells());
  if (y.has("map_extent")) y.field("map_extent", o.map_extent());
  if (y.has("map_margin")) y.field("map_margin", o.map_margin());
}

template <typename Options>
std::string optionsYaml(Options o) {
  OptionsYaml y;
  visitOptions(y, o);
  return y.text();
}
template std::string optionsYaml(MarkerPredictorOptions);
template std::string optionsYaml(BodyRegressorOptions);
template std::string optionsYaml(PosePriorOptions);
template std::string optionsYaml(GammaPolicyOptions);

namespace {

// Files written before the `network` key: the options from the resolved training config
// stored beside the weights (`config`), read as the trainers built them from it. Those
// configs are emitted whole, so every key is there (the policy's map keys came later).
class StoredConfig {
 public:
  StoredConfig(const std::string& text, const std::string& path) : path_(path) {
    try {
      root_ = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      throw IoError(path + ": the stored training config is not valid YAML: " + e.what());
    }
  }
  // `key` with a dot: "model.h_dim"; `absent` when given and the key is missing.
  template <typename T>
  T get(const std::string& key, std::optional<T> absent = std::nullopt) const {
    const size_t dot = key.find('.');
    const YAML::Node v =
        dot == std::string::npos ? root_[key] : root_[key.substr(0, dot)][key.substr(dot + 1)];
    if (!v && absent) return *absent;
    if (!v) throw IoError(path_ + ": no key 'network', and its config has no '" + key + "'");
    try {
      return v.as<T>();
    } catch (const YAML::Exception&) {
      throw IoError(path_ + ": key 'config." + key + "' has the wrong type");
    }
  }

 private:
  std::string path_;
  YAML::Node root_;
};

MarkerPredictorOptions legacyPredictor(const StoredConfig& c, int64_t K) {
  const auto t_his = c.get<int64_t>("model.t_his");
  MarkerPredictorOptions o;
  o.in_dim(K * 3).h_dim(c.get<int64_t>("model.h_dim")).z_dim(c.get<int64_t>("model.z_dim"));
  o.t_his(t_his).t_pred(kPrimitiveFrames - t_his).residual(c.get<bool>("model.residual"));
  if (c.get<bool>("goal.enabled")) o.goal_dim(K * 3);
  return o;
}

BodyRegressorOptions legacyRegressor(const StoredConfig& c, int64_t K) {
  BodyRegressorOptions o;
  o.in_dim(K * 3).num_betas(c.get<int64_t>("body.num_betas"));
  o.h_dim(c.get<int64_t>("model.h_dim")).n_blocks(c.get<int64_t>("model.n_blocks"));
  o.n_recur(c.get<int64_t>("model.n_recur")).gender(c.get<std::string>("gender"));
  return o;
}

PosePriorOptions legacyPosePrior(const StoredConfig& c) {
  PosePriorOptions o;
  o.h_dim(c.get<int64_t>("model.h_dim")).z_dim(c.get<int64_t>("model.z_dim"));
  return o;
}

GammaPolicyOptions legacyPolicy(const StoredConfig& c, int64_t K, int64_t z_dim) {
  GammaPolicyOptions o;
  o.state_dim(2 * K * 3).h_dim(c.get<int64_t>("model.h_dim")).z_dim(z_dim);
  o.n_blocks(c.get<int64_t>("model.n_blocks"));
  o.min_logvar(c.get<double>("model.min_logvar")).max_logvar(c.get<double>("model.max_logvar"));
  o.map_cells(c.get<int64_t>("model.map_cells", 0))
      .map_extent(c.get<double>("model.map_extent", 1.6))
      .map_margin(c.get<double>("model.map_margin", 0));
  return o;
}

// The options stored in the file, or `legacy()` of its training config.
template <typename Options, typename Legacy>
Options storedOptions(const CheckpointInfo& info, const std::string& path, Legacy&& legacy) {
  if (info.network_yaml.empty()) return legacy(info.config_yaml);
  Options o;
  OptionsYaml y(info.network_yaml, path);
  visitOptions(y, o);
  y.finish();
  return o;
}

template <typename M>
M forInference(M m, const std::string& path, const char* kind) {
  loadCheckpoint(path, *m, nullptr, kind);
  m->to(at::kFloat);  // shipped checkpoints hold half-precision weights
  m->eval();
  for (auto& p : m->parameters()) p.set_requires_grad(false);
  return m;
}

void expectSize(int64_t got, int64_t want, const std::string& path, const char* key,
                const char* what) {
  if (got != want)
    throw ConfigError(path + ": key 'network." + key + "' is " + std::to_string(got) + ", but " +
                      what + " needs " + std::to_string(want));
}

}  // namespace

MarkerPredictor loadMarkerPredictor(const std::string& path, int64_t K) {
  const CheckpointInfo info = readCheckpointInfo(path, "predictor");
  const auto o = storedOptions<MarkerPredictorOptions>(
      info, path, [&](const std::string& t) { return legacyPredictor(StoredConfig(t, path), K); });
  expectSize(o.in_dim(), K * 3, path, "in_dim", "the marker set (3 per marker)");
  return forInference(MarkerPredictor(o), path, "predictor");
}

BodyRegressor loadBodyRegressor(const std::string& path, int64_t K, std::string* gender) {
  const CheckpointInfo info = readCheckpointInfo(path, "regressor");
  const auto o = storedOptions<BodyRegressorOptions>(
      info, path, [&](const std::string& t) { return legacyRegressor(StoredConfig(t, path), K); });
  expectSize(o.in_dim(), K * 3, path, "in_dim", "the marker set (3 per marker)");
  if (gender) *gender = o.gender();
  return forInference(BodyRegressor(o), path, "regressor");
}

PosePrior loadPosePrior(const std::string& path) {
  const CheckpointInfo info = readCheckpointInfo(path, "poseprior");
  const auto o = storedOptions<PosePriorOptions>(
      info, path, [&](const std::string& t) { return legacyPosePrior(StoredConfig(t, path)); });
  return forInference(PosePrior(o), path, "poseprior");
}

GammaPolicy loadGammaPolicy(const std::string& path, int64_t K, int64_t z_dim) {
  const CheckpointInfo info = readCheckpointInfo(path, "policy");
  const auto o = storedOptions<GammaPolicyOptions>(info, path, [&](const std::string& t) {
    return legacyPolicy(StoredConfig(t, path), K, z_dim);
  });
  expectSize(o.state_dim(), 2 * K * 3, path, "state_dim", "the marker set (6 per marker)");
  expectSize(o.z_dim(), z_dim, path, "z_dim", "the marker predictor's latent");
  return forInference(GammaPolicy(o), path, "policy");
}

}  // namespace gm
