#include "models/forward.h"

#include <torch/types.h>
#include <torch/utils.h>

#include "core/error.h"
#include "core/tensor_io.h"
#include "models/checkpoint.h"
#include "models/load.h"

namespace gm {
namespace {

class Inputs {
 public:
  Inputs(const std::map<std::string, NpyArray>& in, std::string name)
      : in_(in), name_(std::move(name)) {}
  bool has(const std::string& k) const { return in_.count(k) > 0; }
  // The array as float32, with `rank` dimensions (any of `ranks`).
  torch::Tensor get(const std::string& k, std::initializer_list<int> ranks) const {
    auto it = in_.find(k);
    if (it == in_.end()) throw IoError(name_ + ": key '" + k + "' is missing");
    const NpyArray& a = it->second;
    if (a.dtype == DType::Unicode || a.dtype == DType::Bytes)
      throw IoError(name_ + ": key '" + k + "' holds strings, not numbers");
    bool ok = false;
    for (int r : ranks) ok = ok || a.ndim() == r;
    if (!ok || a.numel() == 0)
      throw IoError(name_ + ": key '" + k + "' has the wrong rank or is empty");
    return npyToTensor(a, at::kFloat);
  }
  void expect(bool ok, const std::string& k, const std::string& what) const {
    if (!ok) throw IoError(name_ + ": key '" + k + "' " + what);
  }

 private:
  const std::map<std::string, NpyArray>& in_;
  std::string name_;
};

}  // namespace

ForwardResult runForward(const std::string& ckpt, const std::map<std::string, NpyArray>& in,
                         const std::string& input_name) {
  const Inputs x(in, input_name);
  const CheckpointInfo info = readCheckpointInfo(ckpt);
  torch::NoGradGuard no_grad;
  ForwardResult r;
  r.kind = info.kind;
  if (info.kind == "predictor") {
    auto seed = x.get("x", {3});
    auto z = x.get("z", {2});
    auto net = loadMarkerPredictor(ckpt, seed.size(2) / 3);
    const auto& o = net->options;
    x.expect(seed.size(2) == o.in_dim() && seed.size(1) == o.t_his(), "x",
             "must be [B," + std::to_string(o.t_his()) + "," + std::to_string(o.in_dim()) + "]");
    x.expect(z.size(1) == o.z_dim() && z.size(0) % seed.size(0) == 0, "z",
             "must be [B," + std::to_string(o.z_dim()) + "] (B as in x, or a multiple)");
    torch::Tensor goal;
    if (o.goal_dim() > 0) goal = x.get("goal", {3});
    r.outputs["y"] = tensorToNpy(net->decode(seed, z, goal));
    if (x.has("y_future")) {
      auto y = x.get("y_future", {3});
      x.expect(y.size(0) == seed.size(0) && y.size(1) == o.t_pred() && y.size(2) == o.in_dim(),
               "y_future",
               "must be [B," + std::to_string(o.t_pred()) + "," + std::to_string(o.in_dim()) + "]");
      auto out = net->forward(seed, y, goal);  // mu and logvar do not depend on the noise
      r.outputs["mu"] = tensorToNpy(out.mu);
      r.outputs["logvar"] = tensorToNpy(out.logvar);
    }
  } else if (info.kind == "regressor") {
    auto m = x.get("markers", {2, 3});
    if (m.dim() == 3) m = m.reshape({m.size(0), -1});
    auto betas = x.get("betas", {2});
    auto net = loadBodyRegressor(ckpt, m.size(1) / 3);
    x.expect(m.size(1) == net->options.in_dim(), "markers",
             "must have " + std::to_string(net->options.in_dim()) + " numbers per row");
    x.expect(betas.size(0) == m.size(0) && betas.size(1) == net->options.num_betas(), "betas",
             "must be [N," + std::to_string(net->options.num_betas()) + "], N as in markers");
    r.outputs["params"] = tensorToNpy(net->forward(m, betas));
  } else if (info.kind == "policy") {
    auto s = x.get("states", {3});
    int64_t z_dim = 128;  // GAMMA's latent size, for files without their options
    if (!info.network_yaml.empty()) {
      GammaPolicyOptions o;
      OptionsYaml y(info.network_yaml, ckpt);
      visitOptions(y, o);
      z_dim = o.z_dim();
    }
    auto net = loadGammaPolicy(ckpt, s.size(2) / 6, z_dim);
    x.expect(s.size(2) == net->options.inputDim(), "states",
             "must have " + std::to_string(net->options.inputDim()) + " numbers per frame");
    auto out = net->forward(s);
    r.outputs["mu"] = tensorToNpy(out.mu);
    r.outputs["logvar"] = tensorToNpy(out.logvar_raw);
    r.outputs["logvar_clamped"] = tensorToNpy(out.logvar);
    r.outputs["value"] = tensorToNpy(out.value);
  } else {
    throw IoError(ckpt + ": a " + info.kind +
                  " checkpoint; models forward runs a predictor, a regressor or a policy");
  }
  return r;
}

}  // namespace gm
