#pragma once
// Internal to the config loaders (the *_config.cpp of each folder): the section through
// which each config field is described once, and read, emitted and documented from it.
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/error.h"

namespace gm::config_detail {

// Reference mode: while a recorder is set (docs/configs.md is generated this way, by
// `gamma config reference`), every key a reader asks for is recorded with what it expects
// (the same text its errors give), its meaning and its default (the member's value before
// reading), so the reference comes from the very calls that parse.
struct FieldRecord {
  std::string key, expect, default_value, doc;
};
inline std::vector<FieldRecord>*& fieldRecorder() {
  static thread_local std::vector<FieldRecord>* r = nullptr;
  return r;
}

// The emitter shared by the sections of one config being written, and how deep the
// innermost open section is (a section used while a sub-section is open is a bug).
struct EmitState {
  YAML::Emitter e;
  int depth = 0;
};

// How a list of sections is written: each item on one line (flow), and whether an empty
// list is written at all.
struct ItemStyle {
  bool flow = false;
  bool emit_empty = true;
};

// One config section, described once by the calls of a reader function: each call
// names a key, the member it fills, its range or choices, unit and meaning. The same
// calls read (a YAML mapping: consumed keys are remembered so that unknown keys can be
// reported, every error names file and full key path) or emit (the members' values are
// written in call order: the resolved config next to every output). Checks of a value
// against others use require(), which emission skips, so an incomplete config can still be
// written out.
class Section {
 public:
  // Reads `node` (a mapping, or missing: every key keeps its default).
  Section(YAML::Node node, std::string file, std::string prefix)
      : node_(std::move(node)), file_(std::move(file)), prefix_(std::move(prefix)) {
    if (node_ && !node_.IsNull() && !node_.IsMap())
      fail(prefix_.empty() ? "(top level)" : prefix_, "a mapping of keys");
  }
  // Emits the top-level mapping into `st` (call finish() to close it).
  explicit Section(EmitState& st) : st_(&st), depth_(st.depth) {
    st_->e << YAML::BeginMap;
    ++st_->depth;
    ++depth_;
  }

  bool reading() const { return st_ == nullptr; }

  [[noreturn]] void fail(const std::string& key, const std::string& expected) const {
    throw ConfigError(file_ + ": key '" + key + "': expected " + expected);
  }
  // A check across fields (after they are read); `key` is the full key path.
  void require(bool ok, const std::string& key, const std::string& expected) const {
    if (!ok && reading()) fail(key, expected);
  }
  std::string full(const std::string& key) const {
    return prefix_.empty() ? key : prefix_ + "." + key;
  }

  template <typename T>
  void number(const std::string& key, T& out, double lo, double hi, const std::string& unit,
              const std::string& doc) {
    const std::string expect = std::string(std::is_integral<T>::value ? "an integer" : "a number") +
                               " in [" + fmt(lo) + ", " + fmt(hi) + "]" +
                               (unit.empty() ? "" : " (" + unit + ")");
    record(key, expect, fmt(static_cast<double>(out)), doc);
    if (emitted(key, out)) return;
    YAML::Node v = take(key);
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

  void boolean(const std::string& key, bool& out, const std::string& doc) {
    record(key, "true or false", out ? "true" : "false", doc);
    if (emitted(key, out)) return;
    YAML::Node v = take(key);
    if (!v) return;
    try {
      out = v.as<bool>();
    } catch (const YAML::Exception&) {
      fail(full(key), "true or false, got '" + (v.IsScalar() ? v.Scalar() : "?") + "'");
    }
  }

  void string(const std::string& key, std::string& out, const std::string& doc) {
    record(key, "a string", out, doc);
    if (emitted(key, out)) return;
    readString(key, out);
  }

  void choice(const std::string& key, std::string& out, const std::vector<std::string>& options,
              const std::string& doc) {
    std::string all;
    for (const auto& o : options) all += (all.empty() ? "" : ", ") + o;
    record(key, "one of " + all, out, doc);
    if (emitted(key, out)) return;
    std::string v = out;
    readString(key, v);
    for (const auto& o : options)
      if (o == v) {
        out = v;
        return;
      }
    fail(full(key), "one of " + all + ", got '" + v + "'");
  }

  // Read relative to this file (or $GAMMA_DATA); emitted resolved.
  void path(const std::string& key, std::string& out, const std::string& doc) {
    record(key, "a path (relative to this file, or under $GAMMA_DATA)", out, doc);
    if (emitted(key, out)) return;
    std::string v;
    readString(key, v);
    if (!v.empty()) out = resolveConfigPath(v, file_, full(key));
  }

  // A missing section reads as an empty one, so its keys keep their defaults.
  Section sub(const std::string& key) {
    if (emitKey(key)) {
      st_->e << YAML::BeginMap;
      return Section(*st_, ++st_->depth, full(key));
    }
    YAML::Node v = take(key);
    return Section(v ? v : YAML::Node(YAML::NodeType::Map), file_, full(key));
  }

  // A list of sections, each read or emitted by `item(section, value)` (which finishes
  // the section); items read start as `proto`. Returns whether the file has the key.
  template <typename T, typename Item>
  bool items(const std::string& key, std::vector<T>& out, const T& proto, ItemStyle style,
             const std::string& expect, const std::string& doc, Item item) {
    record(key, expect, "[]", doc);
    if (reading()) {
      YAML::Node v = take(key);
      if (!v) return false;
      if (!v.IsSequence()) fail(full(key), expect);
      for (size_t i = 0; i < v.size(); ++i) {
        Section s(v[i], file_, full(key) + "[" + std::to_string(i) + "]");
        T x = proto;
        item(s, x);
        out.push_back(std::move(x));
      }
      return true;
    }
    if (out.empty() && !style.emit_empty) return false;
    emitKey(key);
    st_->e << YAML::BeginSeq;
    for (size_t i = 0; i < out.size(); ++i) {
      if (style.flow) st_->e << YAML::Flow;
      st_->e << YAML::BeginMap;
      Section s(*st_, ++st_->depth, full(key) + "[" + std::to_string(i) + "]");
      T x = out[i];
      item(s, x);
    }
    st_->e << YAML::EndSeq;
    return true;
  }

  // A list of [x, y] points in metres (omitted when empty).
  void points(const std::string& key, std::vector<std::vector<double>>& out,
              const std::string& doc) {
    const std::string expect = "a list of [x, y] points in metres";
    record(key, expect, "[]", doc);
    if (!reading()) {
      if (out.empty()) return;
      emitKey(key);
      st_->e << YAML::BeginSeq;
      for (const auto& p : out)
        st_->e << YAML::Flow << YAML::BeginSeq << p[0] << p[1] << YAML::EndSeq;
      st_->e << YAML::EndSeq;
      return;
    }
    YAML::Node n = take(key);
    if (!n) return;
    if (!n.IsSequence()) fail(full(key), expect);
    for (const auto& p : n) {
      if (!p.IsSequence() || p.size() != 2) fail(full(key), expect);
      try {
        out.push_back({p[0].as<double>(), p[1].as<double>()});
      } catch (const YAML::Exception&) {
        fail(full(key), expect);
      }
    }
  }

  // A list of integers in [lo, hi] (omitted when empty).
  template <typename T>
  void integers(const std::string& key, std::vector<T>& out, double lo, double hi,
                const std::string& doc) {
    const std::string expect = "a list of integers in [" + fmt(lo) + ", " + fmt(hi) + "]";
    record(key, expect, "[]", doc);
    if (!reading()) {
      if (out.empty()) return;
      emitKey(key);
      st_->e << YAML::Flow << YAML::BeginSeq;
      for (const auto& x : out) st_->e << x;
      st_->e << YAML::EndSeq;
      return;
    }
    YAML::Node n = take(key);
    if (!n) return;
    if (!n.IsSequence() || n.size() == 0) fail(full(key), expect);
    out.clear();
    for (const auto& x : n) {
      T v{};
      try {
        v = x.as<T>();
      } catch (const YAML::Exception&) {
        fail(full(key), expect + ", got '" + (x.IsScalar() ? x.Scalar() : "?") + "'");
      }
      if (static_cast<double>(v) < lo || static_cast<double>(v) > hi)
        fail(full(key), expect + ", got " + x.Scalar());
      out.push_back(v);
    }
  }

  // A list of paths, each read relative to this file (or $GAMMA_DATA); emitted resolved.
  void pathList(const std::string& key, std::vector<std::string>& out, const std::string& doc) {
    const std::string expect = "a list of paths (relative to this file, or under $GAMMA_DATA)";
    record(key, expect, "[]", doc);
    if (emitKey(key)) {
      st_->e << YAML::BeginSeq;
      for (const auto& p : out) st_->e << p;
      st_->e << YAML::EndSeq;
      return;
    }
    YAML::Node v = take(key);
    if (!v) return;
    if (!v.IsSequence()) fail(full(key), expect);
    out.clear();
    for (size_t i = 0; i < v.size(); ++i) {
      const std::string k = full(key) + "[" + std::to_string(i) + "]";
      if (!v[i].IsScalar() || v[i].Scalar().empty()) fail(k, "a path");
      out.push_back(resolveConfigPath(v[i].Scalar(), file_, k));
    }
  }

  // A mapping NAME -> string, in file order.
  void pairs(const std::string& key, std::vector<std::pair<std::string, std::string>>& out,
             const std::string& expect, const std::string& doc) {
    record(key, expect, out.empty() ? "{}" : "(see the shipped configs)", doc);
    if (emitKey(key)) return emitMap(out);
    YAML::Node v = take(key);
    if (!v) return;
    if (!v.IsMap()) fail(full(key), expect);
    out.clear();
    for (const auto& kv : v) {
      if (!kv.second.IsScalar()) fail(full(key) + "." + kv.first.as<std::string>(), expect);
      out.emplace_back(kv.first.as<std::string>(), kv.second.Scalar());
    }
  }

  // A mapping NAME -> integer count.
  void counts(const std::string& key, std::vector<std::pair<std::string, int>>& out, int lo, int hi,
              const std::string& doc) {
    const std::string expect =
        "a mapping of names to integers in [" + fmt(lo) + ", " + fmt(hi) + "]";
    record(key, expect, out.empty() ? "{}" : "(see the shipped configs)", doc);
    if (emitKey(key)) return emitMap(out);
    YAML::Node v = take(key);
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
             std::vector<std::pair<std::string, std::vector<std::string>>>& out,
             const std::string& doc) {
    const std::string expect = "a mapping of split names to lists of subset folder names";
    record(key, expect, out.empty() ? "{}" : "(see the shipped configs)", doc);
    if (emitKey(key)) {
      st_->e << YAML::BeginMap;
      for (const auto& [k, v] : out) {
        st_->e << YAML::Key << k << YAML::Value << YAML::Flow << YAML::BeginSeq;
        for (const auto& x : v) st_->e << x;
        st_->e << YAML::EndSeq;
      }
      st_->e << YAML::EndMap;
      return;
    }
    YAML::Node v = take(key);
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

  // Call after the last key: reading, unknown keys are an error; emitting, closes the map.
  void finish() const {
    if (!reading()) {
      checkDepth("the end of the section");
      st_->e << YAML::EndMap;
      --st_->depth;
      return;
    }
    if (!node_ || node_.IsNull()) return;
    for (const auto& kv : node_) {
      const std::string k = kv.first.as<std::string>();
      if (!used_.count(k))
        throw ConfigError(file_ + ": unknown key '" + full(k) + "'" +
                          (prefix_.empty() ? "" : " in section '" + prefix_ + "'"));
    }
  }

 private:
  Section(EmitState& st, int depth, std::string prefix)
      : prefix_(std::move(prefix)), st_(&st), depth_(depth) {}

  YAML::Node take(const std::string& key) {
    used_.insert(key);
    return node_ ? node_[key] : YAML::Node();
  }
  template <typename Pairs>
  void emitMap(const Pairs& out) {
    st_->e << YAML::BeginMap;
    for (const auto& [k, v] : out) st_->e << YAML::Key << k << YAML::Value << v;
    st_->e << YAML::EndMap;
  }
  // Emitting: writes `key: v` and returns true; reading: false.
  template <typename T>
  bool emitted(const std::string& key, const T& v) {
    if (!emitKey(key)) return false;
    st_->e << v;
    return true;
  }
  // Emitting: writes `key:` and returns true; reading: false.
  bool emitKey(const std::string& key) const {
    if (reading()) return false;
    checkDepth("key '" + full(key) + "'");
    st_->e << YAML::Key << key << YAML::Value;
    return true;
  }
  void checkDepth(const std::string& what) const {
    if (st_->depth != depth_)
      throw std::logic_error("config emitter: " + what + " written while a sub-section of '" +
                             (prefix_.empty() ? "(top level)" : prefix_) + "' is open");
  }
  void readString(const std::string& key, std::string& out) {
    YAML::Node v = take(key);
    if (!v) return;
    if (!v.IsScalar()) fail(full(key), "a string");
    out = v.Scalar();
  }
  void record(const std::string& key, const std::string& expect, const std::string& dflt,
              const std::string& doc) const {
    if (auto* r = fieldRecorder()) r->push_back({full(key), expect, dflt, doc});
  }
  static std::string fmt(double v) {
    std::ostringstream os;
    os << v;
    return os.str();
  }
  YAML::Node node_;
  std::string file_, prefix_;
  std::set<std::string> used_;
  EmitState* st_ = nullptr;  // set: emitting
  int depth_ = 0;
};

// A config read from `root` (a file's or a text's YAML; `origin` names it in errors and
// anchors relative paths) through `describe`, starting from `c` (a command's own
// defaults) or from the struct's.
template <typename Config, typename Describe>
Config readYaml(const YAML::Node& root, const std::string& origin, Describe describe, Config c) {
  Section s(root, origin, "");
  describe(s, c);
  return c;
}
template <typename Config, typename Describe>
Config readYaml(const YAML::Node& root, const std::string& origin, Describe describe) {
  Config c;
  Section s(root, origin, "");
  describe(s, c);
  return c;
}

// The resolved config of `describe(section, copy of c)` as YAML text.
template <typename Config, typename Describe>
std::string emitYaml(const Config& c, Describe describe) {
  EmitState st;
  Config copy = c;  // readers fill defaults into the struct they are given
  Section s(st);
  describe(s, copy);
  if (st.depth != 0) throw std::logic_error("config emitter: a section was left open");
  return std::string(st.e.c_str()) + "\n";
}

inline YAML::Node loadYamlFile(const std::string& path) {
  if (!std::filesystem::exists(path)) throw ConfigError(path + ": config file not found");
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": invalid YAML: " + e.what());
  }
}

inline YAML::Node parseYamlText(const std::string& text, const std::string& origin) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ": invalid YAML: " + e.what());
  }
}

}  // namespace gm::config_detail
