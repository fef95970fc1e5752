#include "models/official.h"

#include <torch/nn/module.h>
#include <torch/types.h>
#include <torch/utils.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>
#include <set>

#include "core/error.h"
#include "core/torch_save.h"
#include "models/checkpoint.h"
#include "models/load.h"

namespace fs = std::filesystem;

namespace gm {

const char* roleName(OfficialRole r) {
  switch (r) {
    case OfficialRole::Predictor1f:
      return "predictor_1f";
    case OfficialRole::Predictor2f:
      return "predictor_2f";
    case OfficialRole::RegressorMale:
      return "regressor_male";
    case OfficialRole::RegressorFemale:
      return "regressor_female";
    case OfficialRole::Policy:
      return "policy";
  }
  return "?";
}

const char* defaultCfgName(OfficialRole r) {
  switch (r) {
    case OfficialRole::Predictor1f:
      return "MPVAE_1frame_v4";
    case OfficialRole::Predictor2f:
      return "MPVAE_2frame_v4";
    case OfficialRole::RegressorMale:
      return "MoshRegressor_v3_male";
    case OfficialRole::RegressorFemale:
      return "MoshRegressor_v3_female";
    case OfficialRole::Policy:
      return "MPVAEPolicy_v0";
  }
  return "?";
}

namespace {

bool isPredictor(OfficialRole r) {
  return r == OfficialRole::Predictor1f || r == OfficialRole::Predictor2f;
}
bool isRegressor(OfficialRole r) {
  return r == OfficialRole::RegressorMale || r == OfficialRole::RegressorFemale;
}
const char* kindOf(OfficialRole r) {
  return isPredictor(r) ? "predictor" : isRegressor(r) ? "regressor" : "policy";
}

// The `modelconfig` of an official cfg YAML, read with errors naming the file and key.
class ModelCfg {
 public:
  explicit ModelCfg(const std::string& path) : path_(path) {
    if (!fs::exists(path)) throw ConfigError(path + ": official cfg not found");
    try {
      m_ = YAML::LoadFile(path)["modelconfig"];
    } catch (const YAML::Exception& e) {
      throw ConfigError(path + ": not valid YAML (" + e.what() + ")");
    }
    if (!m_ || !m_.IsMap()) throw ConfigError(path + ": key 'modelconfig' is missing or not a map");
  }
  template <typename T>
  T get(const char* key) const {
    if (!m_[key]) throw ConfigError(where(key) + " is missing");
    return as<T>(key);
  }
  template <typename T>
  T get(const char* key, T fallback) const {  // official config.get(key, fallback)
    return m_[key] ? as<T>(key) : fallback;
  }
  void expect(bool ok, const char* key, const std::string& what) const {
    if (!ok) throw ConfigError(where(key) + ": " + what);
  }
  const YAML::Node& node() const { return m_; }

 private:
  std::string where(const char* key) const { return path_ + ": key 'modelconfig." + key + "'"; }
  template <typename T>
  T as(const char* key) const {
    try {
      return m_[key].as<T>();
    } catch (const YAML::Exception&) {
      throw ConfigError(where(key) + " has the wrong type");
    }
  }
  std::string path_;
  YAML::Node m_;
};

constexpr int64_t kMarkerDim = 67 * 3;  // body_repr ssm2_67

struct Built {
  std::shared_ptr<torch::nn::Module> module;
  std::string network_yaml;
};

// Our network as the official cfg describes it (the official constructors' arithmetic).
Built buildFromCfg(OfficialRole role, const ModelCfg& c) {
  if (isPredictor(role)) {
    c.expect(c.get<std::string>("body_repr") == "ssm2_67", "body_repr",
             "only ssm2_67 (the marker predictor of GAMMA) is implemented");
    c.expect(c.get<bool>("use_drnn_mlp"), "use_drnn_mlp",
             "gamma's predictor always has the decoder's initial MLP (use_drnn_mlp: true)");
    const int64_t t_his = c.get<int64_t>("t_his"), want = role == OfficialRole::Predictor1f ? 1 : 2;
    c.expect(t_his == want, "t_his",
             "is " + std::to_string(t_his) + ", but " + roleName(role) + " needs " +
                 std::to_string(want));
    const int64_t t_pred = c.get<int64_t>("t_pred");
    // The official sample_prior always predicts 10 - t_his frames.
    c.expect(t_his + t_pred == 10, "t_pred", "t_his + t_pred must be 10 (one primitive)");
    MarkerPredictorOptions o;
    o.in_dim(kMarkerDim).h_dim(c.get<int64_t>("h_dim")).z_dim(c.get<int64_t>("z_dim"));
    o.t_his(t_his).t_pred(t_pred).hdims_mlp(c.get<std::vector<int64_t>>("hdims_mlp"));
    o.residual(c.get<bool>("residual"));
    c.expect(!o.hdims_mlp().empty(), "hdims_mlp", "must list at least one width");
    return {MarkerPredictor(o).ptr(), optionsYaml(o)};
  }
  if (isRegressor(role)) {
    c.expect(c.get<std::string>("body_repr") == "ssm2_67", "body_repr",
             "only ssm2_67 is implemented");
    c.expect(c.get<std::string>("actfun") == "relu", "actfun", "only relu is implemented");
    c.expect(c.get<bool>("use_cont", false), "use_cont",
             "gamma's regressor estimates rotations in 6D (use_cont: true)");
    const auto gender = c.get<std::string>("gender");
    const std::string want = role == OfficialRole::RegressorMale ? "male" : "female";
    c.expect(gender == want, "gender",
             "is " + gender + ", but " + roleName(role) + " needs " + want);
    BodyRegressorOptions o;
    o.in_dim(kMarkerDim).h_dim(c.get<int64_t>("h_dim")).n_blocks(c.get<int64_t>("n_blocks"));
    o.n_recur(c.get<int64_t>("n_recur")).gender(gender);
    return {BodyRegressor(o).ptr(), optionsYaml(o)};
  }
  c.expect(
      c.get<std::string>("body_repr") == "ssm2_67_condi_marker", "body_repr",
      "only ssm2_67_condi_marker (markers and unit vectors to the goal, Eq. 3) is implemented");
  c.expect(c.get<std::string>("actfun") == "lrelu", "actfun", "only lrelu is implemented");
  c.expect(c.get<bool>("is_stochastic", true), "is_stochastic",
           "only the stochastic policy is implemented");
  GammaPolicyOptions o;
  o.state_dim(2 * kMarkerDim).h_dim(c.get<int64_t>("h_dim")).z_dim(c.get<int64_t>("z_dim"));
  o.n_blocks(c.get<int64_t>("n_blocks"));
  o.min_logvar(c.get<double>("min_logvar", -1.0)).max_logvar(c.get<double>("max_logvar", 3.0));
  return {GammaPolicy(o).ptr(), optionsYaml(o)};
}

// "blocks.7.weight" -> {"blocks", 7, "weight"}; index -1 when the second part is no number.
struct NameParts {
  std::string head;
  int index = -1;
  std::string tail;
};
NameParts split(const std::string& name) {
  NameParts p;
  const size_t a = name.find('.');
  p.head = name.substr(0, a);
  p.tail = a == std::string::npos ? "" : name.substr(a + 1);
  const size_t b = p.tail.find('.');
  const std::string second = p.tail.substr(0, b);
  if (!second.empty() && second.find_first_not_of("0123456789") == std::string::npos) {
    p.index = std::stoi(second);
    p.tail = b == std::string::npos ? "" : p.tail.substr(b + 1);
  }
  return p;
}

// The official name of one of our parameters. Our MLPs are Sequential (Linear, Tanh, ...)
// or flat ModuleLists of Linear pairs; the official ones are MLP.layers lists nested in
// ResNetBlock / MLPBlock.
std::string officialName(OfficialRole role, const std::string& ours) {
  const NameParts p = split(ours);
  auto pairs = [&](const std::string& block) {  // flat Linear j -> block j/2, layer j%2
    return block + ".layers." + std::to_string(p.index / 2) + ".layers." +
           std::to_string(p.index % 2) + "." + p.tail;
  };
  if (isPredictor(role)) {
    if ((p.head == "e_mlp" || p.head == "drnn_mlp" || p.head == "d_mlp") && p.index >= 0)
      return p.head + ".layers." + std::to_string(p.index / 2) + "." + p.tail;  // skip Tanh
    return ours;
  }
  if (isRegressor(role)) {
    if (p.head == "fc_in") return "pnet.in_fc." + p.tail;
    if (p.head == "fc_out") return "pnet.out_fc." + p.tail;
    if (p.head == "blocks" && p.index >= 0) return pairs("pnet");
  } else {
    if (p.head == "gru") return "x_enc." + p.tail;
    if (p.head == "actor" && p.index >= 0) return pairs("pnet");
    if (p.head == "actor_out") return "pnet.out_fc." + p.tail;
    if (p.head == "critic" && p.index >= 0) return pairs("vnet");
    if (p.head == "critic_out") return "vnet.out_fc." + p.tail;
  }
  throw CheckError("no official name for parameter '" + ours + "'");  // a gamma bug
}

std::vector<ParameterRow> tableOf(OfficialRole role, torch::nn::Module& m) {
  std::vector<ParameterRow> rows;
  for (const auto& item : m.named_parameters(true))
    rows.push_back({officialName(role, item.key()), item.key(), item.value().sizes().vec()});
  return rows;
}

std::string shapeText(const std::vector<int64_t>& s) {
  std::string t = "[";
  for (size_t i = 0; i < s.size(); ++i) t += (i ? ", " : "") + std::to_string(s[i]);
  return t + "]";
}

}  // namespace

std::vector<ParameterRow> officialParameterTable(OfficialRole role, const std::string& cfg_path) {
  const Built b = buildFromCfg(role, ModelCfg(cfg_path));
  return tableOf(role, *b.module);
}

std::string officialParameterMarkdown(const std::string& cfg_dir) {
  std::string md;
  for (OfficialRole role :
       {OfficialRole::Predictor1f, OfficialRole::Predictor2f, OfficialRole::RegressorMale,
        OfficialRole::RegressorFemale, OfficialRole::Policy}) {
    const std::string cfg =
        (fs::path(cfg_dir) / (std::string(defaultCfgName(role)) + ".yml")).string();
    const auto rows = officialParameterTable(role, cfg);
    int64_t total = 0;
    std::string body;
    for (const ParameterRow& r : rows) {
      int64_t n = 1;
      for (int64_t s : r.shape) n *= s;
      total += n;
      body += "| `" + r.official + "` | `" + r.ours + "` | " + shapeText(r.shape) + " |\n";
    }
    md += "### " + std::string(roleName(role)) + " (" + defaultCfgName(role) + ".yml, " +
          std::to_string(rows.size()) + " tensors, " + std::to_string(total) + " parameters)\n\n" +
          "| official | gamma | shape |\n|---|---|---|\n" + body + "\n";
  }
  return md;
}

ImportedNetwork importOfficialCheckpoint(OfficialRole role, const std::string& ckp,
                                         const std::string& cfg_path, const std::string& out) {
  const ModelCfg cfg(cfg_path);
  const Built b = buildFromCfg(role, cfg);
  const PickleTree t = readTorchSave(ckp);
  const int sd = t.get(t.root(), "model_state_dict");
  if (sd < 0 || t.node(sd).kind != PickleTree::Kind::Dict)
    throw IoError(ckp + ": key 'model_state_dict' is " +
                  (sd < 0 ? std::string("missing") : t.describe(sd)) +
                  " (an official GAMMA checkpoint holds a dict with model_state_dict)");
  std::map<std::string, int> params;  // official name -> tensor node
  for (const auto& [k, v] : t.node(sd).entries) {
    if (t.node(k).kind != PickleTree::Kind::String)
      throw IoError(ckp + ": model_state_dict has a key that is " + t.describe(k));
    params[t.node(k).s] = v;
  }
  // A GAMMAPrimitiveCombo holds both networks: predictor.* and regressor.*.
  ImportedNetwork res{role, ckp, cfg_path, out};
  const bool combo = !params.empty() && std::all_of(params.begin(), params.end(), [](auto& p) {
    return p.first.rfind("predictor.", 0) == 0 || p.first.rfind("regressor.", 0) == 0;
  });
  if (combo) {
    if (role == OfficialRole::Policy)
      throw IoError(ckp +
                    ": a GAMMAPrimitiveCombo checkpoint (predictor.* / regressor.*), not a policy");
    const std::string prefix = isPredictor(role) ? "predictor." : "regressor.";
    std::map<std::string, int> part;
    for (const auto& [k, v] : params)
      if (k.rfind(prefix, 0) == 0) part[k.substr(prefix.size())] = v;
    params.swap(part);
    res.combo = true;
  }
  const std::string key_prefix = std::string("model_state_dict.") +
                                 (combo ? (isPredictor(role) ? "predictor." : "regressor.") : "");
  torch::NoGradGuard no_grad;
  auto named = b.module->named_parameters(true);
  std::set<std::string> used;
  for (const ParameterRow& row : tableOf(role, *b.module)) {
    const std::string key = "'" + key_prefix + row.official + "'";
    auto it = params.find(row.official);
    if (it == params.end())
      throw IoError(ckp + ": key " + key + " is missing (the cfg " + cfg_path + " builds it; is " +
                    "this a " + kindOf(role) + " checkpoint?)");
    const auto& n = t.node(it->second);
    if (n.kind != PickleTree::Kind::Tensor)
      throw IoError(ckp + ": key " + key + " is " + t.describe(it->second) + ", not a tensor");
    if (n.tensor.shape != row.shape)
      throw IoError(ckp + ": key " + key + " has shape " + shapeText(n.tensor.shape) +
                    ", but the cfg " + cfg_path + " gives " + shapeText(row.shape));
    if (n.tensor.dtype != DType::Float32 && n.tensor.dtype != DType::Float64)
      throw IoError(ckp + ": key " + key + " is not a floating-point tensor");
    std::vector<float> v = n.tensor.toFloats();
    named[row.ours].copy_(
        torch::from_blob(v.data(), {static_cast<int64_t>(v.size())}, torch::kFloat)
            .view(row.shape));
    res.parameters += static_cast<int64_t>(v.size());
    used.insert(row.official);
  }
  for (const auto& [k, v] : params)
    if (!used.count(k))
      throw IoError(ckp + ": key '" + key_prefix + k +
                    "' is not a parameter of the network the cfg " + cfg_path +
                    " builds (a checkpoint of another network or cfg?)");
  const int ep = t.get(t.root(), "epoch");
  if (ep >= 0 && t.node(ep).kind == PickleTree::Kind::Int)
    res.epoch = static_cast<int>(t.node(ep).i);
  YAML::Emitter prov;
  prov << YAML::BeginMap << YAML::Key << "imported_from" << YAML::Value
       << fs::absolute(ckp).string() << YAML::Key << "official_cfg" << YAML::Value
       << fs::absolute(cfg_path).string() << YAML::Key << "official_epoch" << YAML::Value
       << res.epoch << YAML::Key << "modelconfig" << YAML::Value << cfg.node() << YAML::EndMap;
  saveCheckpoint(out, kindOf(role), *b.module, nullptr, res.epoch, 0, prov.c_str(), b.network_yaml);
  return res;
}

}  // namespace gm
