#include "models/load.h"

#include <torch/types.h>

#include "core/config.h"
#include "core/error.h"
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

MarkerPredictorOptions predictorOptionsFor(const TrainPredictorConfig& c, int64_t K,
                                           int64_t frames) {
  MarkerPredictorOptions o;
  o.in_dim(K * 3).h_dim(c.h_dim).z_dim(c.z_dim).t_his(c.t_his).t_pred(frames - c.t_his);
  o.residual(c.residual);
  if (c.goal_cond) o.goal_dim(K * 3);
  return o;
}

BodyRegressorOptions regressorOptionsFor(const TrainRegressorConfig& c, int64_t K) {
  BodyRegressorOptions o;
  o.in_dim(K * 3).num_betas(c.body.num_betas).h_dim(c.h_dim).n_blocks(c.n_blocks);
  o.n_recur(c.n_recur).gender(c.gender);
  return o;
}

PosePriorOptions posePriorOptionsFor(const TrainPosePriorConfig& c) {
  PosePriorOptions o;
  o.h_dim(c.h_dim).z_dim(c.z_dim);
  return o;
}

GammaPolicyOptions policyOptionsFor(const TrainPolicyConfig& c, int64_t K, int64_t z_dim) {
  GammaPolicyOptions o;
  o.state_dim(2 * K * 3).h_dim(c.h_dim).z_dim(z_dim).n_blocks(c.n_blocks);
  o.min_logvar(c.min_logvar).max_logvar(c.max_logvar);
  o.map_cells(c.map_cells).map_extent(c.map_extent);
  return o;
}

namespace {

// GAMMA's primitives are 10 frames at 40 fps; older predictor files imply it.
constexpr int64_t kPrimitiveFrames = 10;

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
  const auto o = storedOptions<MarkerPredictorOptions>(info, path, [&](const std::string& t) {
    return predictorOptionsFor(loadTrainPredictorConfigText(t, path), K, kPrimitiveFrames);
  });
  expectSize(o.in_dim(), K * 3, path, "in_dim", "the marker set (3 per marker)");
  return forInference(MarkerPredictor(o), path, "predictor");
}

BodyRegressor loadBodyRegressor(const std::string& path, int64_t K, std::string* gender) {
  const CheckpointInfo info = readCheckpointInfo(path, "regressor");
  const auto o = storedOptions<BodyRegressorOptions>(info, path, [&](const std::string& t) {
    return regressorOptionsFor(loadTrainRegressorConfigText(t, path), K);
  });
  expectSize(o.in_dim(), K * 3, path, "in_dim", "the marker set (3 per marker)");
  if (gender) *gender = o.gender();
  return forInference(BodyRegressor(o), path, "regressor");
}

PosePrior loadPosePrior(const std::string& path) {
  const CheckpointInfo info = readCheckpointInfo(path, "poseprior");
  const auto o = storedOptions<PosePriorOptions>(info, path, [&](const std::string& t) {
    return posePriorOptionsFor(loadTrainPosePriorConfigText(t, path));
  });
  return forInference(PosePrior(o), path, "poseprior");
}

GammaPolicy loadGammaPolicy(const std::string& path, int64_t K, int64_t z_dim) {
  const CheckpointInfo info = readCheckpointInfo(path, "policy");
  const auto o = storedOptions<GammaPolicyOptions>(info, path, [&](const std::string& t) {
    return policyOptionsFor(loadTrainPolicyConfigText(t, path), K, z_dim);
  });
  expectSize(o.state_dim(), 2 * K * 3, path, "state_dim", "the marker set (6 per marker)");
  expectSize(o.z_dim(), z_dim, path, "z_dim", "the marker predictor's latent");
  return forInference(GammaPolicy(o), path, "policy");
}

}  // namespace gm
