#include "core/config.h"

#include <yaml-cpp/yaml.h>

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

  Section sub(const std::string& key) { return Section(take(key), file_, full(key)); }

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

}  // namespace gm
