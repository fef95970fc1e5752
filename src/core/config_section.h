#pragma once
// Internal to the config loaders (config.cpp, config_infer.cpp): the YAML section
// reader that records consumed keys and formats errors with file and key path.
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/error.h"

namespace gm::config_detail {

// Reference mode: while a recorder is set (docs/configs.md is generated this way, by
// `gamma config reference`), every key a reader asks for is recorded with what it expects
// (the same text its errors give) and its default (the member's value before reading), so
// the reference comes from the very calls that parse.
struct FieldRecord {
  std::string key, expect, default_value;
};
inline std::vector<FieldRecord>*& fieldRecorder() {
  static thread_local std::vector<FieldRecord>* r = nullptr;
  return r;
}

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

  // The reference entry of a key read by hand (lists of sections, point lists).
  void note(const std::string& key, const std::string& expect) const { record(key, expect, "[]"); }

  YAML::Node take(const std::string& key) {
    used_.insert(key);
    return node_ ? node_[key] : YAML::Node();
  }

  template <typename T>
  void number(const std::string& key, T& out, double lo, double hi, const std::string& unit) {
    YAML::Node v = take(key);
    const std::string expect = std::string(std::is_integral<T>::value ? "an integer" : "a number") +
                               " in [" + fmt(lo) + ", " + fmt(hi) + "]" +
                               (unit.empty() ? "" : " (" + unit + ")");
    record(key, expect, fmt(static_cast<double>(out)));
    if (!v) return;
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
    record(key, "true or false", out ? "true" : "false");
    if (!v) return;
    try {
      out = v.as<bool>();
    } catch (const YAML::Exception&) {
      fail(full(key), "true or false, got '" + (v.IsScalar() ? v.Scalar() : "?") + "'");
    }
  }

  void string(const std::string& key, std::string& out) {
    record(key, "a string", out);
    readString(key, out);
  }

  void choice(const std::string& key, std::string& out, const std::vector<std::string>& options) {
    std::string all;
    for (const auto& o : options) all += (all.empty() ? "" : ", ") + o;
    record(key, "one of " + all, out);
    std::string v = out;
    readString(key, v);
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
    record(key, "a path (relative to this file, or under $GAMMA_DATA)", out);
    std::string v;
    readString(key, v);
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
    const std::string expect =
        "a mapping of names to integers in [" + fmt(lo) + ", " + fmt(hi) + "]";
    record(key, expect, out.empty() ? "{}" : "(see the shipped configs)");
    if (!v) return;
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
    const std::string expect = "a mapping of split names to lists of subset folder names";
    record(key, expect, out.empty() ? "{}" : "(see the shipped configs)");
    if (!v) return;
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
  void readString(const std::string& key, std::string& out) {
    YAML::Node v = take(key);
    if (!v) return;
    if (!v.IsScalar()) fail(full(key), "a string");
    out = v.Scalar();
  }
  void record(const std::string& key, const std::string& expect, const std::string& dflt) const {
    if (auto* r = fieldRecorder()) r->push_back({full(key), expect, dflt});
  }
  static std::string fmt(double v) {
    std::ostringstream os;
    os << v;
    return os.str();
  }
  YAML::Node node_;
  std::string file_, prefix_;
  std::set<std::string> used_;
};

inline YAML::Node loadYamlFile(const std::string& path) {
  if (!std::filesystem::exists(path)) throw ConfigError(path + ": config file not found");
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": invalid YAML: " + e.what());
  }
}

inline void readBodyModel(Section s, BodyModelConfig& c) {
  s.path("model_dir", c.model_dir);
  s.number("num_betas", c.num_betas, 1, 300, "count");
  s.number("num_pca_comps", c.num_pca_comps, 1, 45, "count per hand");
  s.boolean("flat_hand_mean", c.flat_hand_mean);
  s.finish();
  if (c.model_dir.empty()) s.fail(s.full("model_dir"), "a path to a folder of SMPLX_*.npz files");
}

inline YAML::Node parseYamlText(const std::string& text, const std::string& origin) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ": invalid YAML: " + e.what());
  }
}

inline void emitBody(YAML::Emitter& e, const BodyModelConfig& b) {
  e << YAML::Key << "body" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "model_dir" << YAML::Value << b.model_dir;
  e << YAML::Key << "num_betas" << YAML::Value << b.num_betas;
  e << YAML::Key << "num_pca_comps" << YAML::Value << b.num_pca_comps;
  e << YAML::Key << "flat_hand_mean" << YAML::Value << b.flat_hand_mean;
  e << YAML::EndMap;
}

template <typename T>
inline void kv(YAML::Emitter& e, const char* k, const T& v) {
  e << YAML::Key << k << YAML::Value << v;
}

}  // namespace gm::config_detail
