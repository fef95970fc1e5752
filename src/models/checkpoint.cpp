#include "models/checkpoint.h"

#include <torch/nn/module.h>
#include <torch/optim/optimizer.h>
#include <torch/serialize/archive.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>

#include "core/error.h"
#include "core/fs.h"
#include "core/npy.h"

namespace fs = std::filesystem;

namespace gm {

namespace {

constexpr const char* kFormat = "gamma-checkpoint-1";
// The metadata keys every checkpoint has, in the order they are copied; "network" is
// optional (files from before it).
constexpr const char* kMetaKeys[] = {"kind", "epoch", "seed", "config", "format"};

// Reads the metadata of an open archive; IoError naming the file when it is not ours.
CheckpointInfo readInfo(torch::serialize::InputArchive& ar, const std::string& path,
                        const std::string& expect_kind) {
  CheckpointInfo info;
  c10::IValue v;
  if (!ar.try_read("format", v)) throw IoError(path + ": not a gamma checkpoint");
  ar.read("kind", v);
  info.kind = v.toStringRef();
  if (!expect_kind.empty() && info.kind != expect_kind)
    throw IoError(path + ": checkpoint holds a " + info.kind + ", expected a " + expect_kind);
  ar.read("epoch", v);
  info.epoch = static_cast<int>(v.toInt());
  ar.read("seed", v);
  info.seed = static_cast<uint64_t>(v.toInt());
  ar.read("config", v);
  info.config_yaml = v.toStringRef();
  if (ar.try_read("network", v)) info.network_yaml = v.toStringRef();
  return info;
}

template <typename F>
CheckpointInfo withArchive(const std::string& path, const std::string& expect_kind, F&& body) {
  if (!fs::exists(path)) throw IoError(path + ": checkpoint not found");
  // LibTorch's reader trusts the archive (a damaged one can crash it): every member's
  // CRC-32 is checked first, so accidental damage is a clear error.
  checkZipIntegrity(path);
  try {
    torch::serialize::InputArchive ar;
    ar.load_from(path);
    CheckpointInfo info = readInfo(ar, path, expect_kind);
    body(ar);
    return info;
  } catch (const IoError&) {
    throw;
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    std::string what = e.what();
    throw IoError(path + ": cannot load checkpoint (" + what.substr(0, what.find('\n')) + ")");
  }
}

void copyHalf(torch::serialize::InputArchive& in, torch::serialize::OutputArchive& out) {
  for (const auto& k : in.keys()) {
    torch::Tensor t;
    torch::serialize::InputArchive sub;
    if (in.try_read(k, t)) {
      out.write(k, t.is_floating_point() ? t.to(torch::kHalf) : t);
    } else if (in.try_read(k, sub)) {
      torch::serialize::OutputArchive o;
      copyHalf(sub, o);
      out.write(k, o);
    }
  }
}

void saveArchive(torch::serialize::OutputArchive& ar, const std::string& path) {
  const std::string dir = fs::path(path).parent_path().string();
  ensureDirectory(dir.empty() ? "." : dir);
  const std::string tmp = temporaryNameFor(path);
  ar.save_to(tmp);
  commitTemporary(tmp, path);
}

}  // namespace

void saveCheckpoint(const std::string& path, const std::string& kind, torch::nn::Module& module,
                    torch::optim::Optimizer* optimizer, int epoch, uint64_t seed,
                    const std::string& config_yaml, const std::string& network_yaml) {
  torch::serialize::OutputArchive ar, m;
  module.save(m);
  ar.write("model", m);
  if (optimizer) {
    torch::serialize::OutputArchive o;
    optimizer->save(o);
    ar.write("optimizer", o);
  }
  ar.write("kind", c10::IValue(kind));
  ar.write("epoch", c10::IValue(static_cast<int64_t>(epoch)));
  ar.write("seed", c10::IValue(static_cast<int64_t>(seed)));
  ar.write("config", c10::IValue(config_yaml));
  if (!network_yaml.empty()) ar.write("network", c10::IValue(network_yaml));
  ar.write("format", c10::IValue(std::string(kFormat)));
  saveArchive(ar, path);
}

int64_t writeHalfCheckpoint(const std::string& in, const std::string& out) {
  torch::serialize::OutputArchive ar, m;
  withArchive(in, "", [&](torch::serialize::InputArchive& a) {
    torch::serialize::InputArchive model;
    a.read("model", model);
    copyHalf(model, m);
    for (const char* k : kMetaKeys) {
      c10::IValue v;
      a.read(k, v);
      ar.write(k, v);
    }
    c10::IValue v;
    if (a.try_read("network", v)) ar.write("network", v);
  });
  ar.write("model", m);
  ar.write("precision", c10::IValue(std::string("half")));
  saveArchive(ar, out);
  return static_cast<int64_t>(fs::file_size(out));
}

CheckpointInfo readCheckpointInfo(const std::string& path, const std::string& expect_kind) {
  return withArchive(path, expect_kind, [](torch::serialize::InputArchive&) {});
}

CheckpointInfo loadCheckpoint(const std::string& path, torch::nn::Module& module,
                              torch::optim::Optimizer* optimizer, const std::string& expect_kind) {
  return withArchive(path, expect_kind, [&](torch::serialize::InputArchive& ar) {
    torch::serialize::InputArchive m;
    ar.read("model", m);
    // Half-precision copies (writeHalfCheckpoint) load into a half module, then float.
    c10::IValue precision;
    const bool half = ar.try_read("precision", precision) && precision.toStringRef() == "half";
    if (half) module.to(torch::kHalf);
    module.load(m);
    if (half) module.to(torch::kFloat);
    if (optimizer) {
      torch::serialize::InputArchive o;
      ar.read("optimizer", o);
      optimizer->load(o);
    }
  });
}

// ---- options as YAML ----------------------------------------------------------

OptionsYaml::OptionsYaml(const std::string& text, const std::string& origin)
    : reading_(true), origin_(origin) {
  YAML::Node n;
  try {
    n = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw IoError(origin + ": key 'network': not YAML (" + e.what() + ")");
  }
  if (!n.IsMap()) throw IoError(origin + ": key 'network': expected a map of network options");
  for (const auto& kv : n) {
    YAML::Emitter e;
    e << YAML::Flow << kv.second;
    in_[kv.first.as<std::string>()] = e.c_str();
  }
}

const std::string& OptionsYaml::raw(const char* key) {
  auto it = in_.find(key);
  if (it == in_.end())
    throw IoError(origin_ + ": key 'network." + std::string(key) + "' is missing");
  used_.insert(key);
  return it->second;
}

namespace {
template <typename T>
T parseAs(const std::string& raw, const std::string& origin, const char* key, const char* what) {
  try {
    return YAML::Load(raw).as<T>();
  } catch (const YAML::Exception&) {
    throw IoError(origin + ": key 'network." + key + "': expected " + what + ", got '" + raw + "'");
  }
}
}  // namespace

void OptionsYaml::field(const char* key, int64_t& v) {
  if (reading_)
    v = parseAs<int64_t>(raw(key), origin_, key, "an integer");
  else
    out_ += std::string(key) + ": " + std::to_string(v) + "\n";
}

void OptionsYaml::field(const char* key, double& v) {
  if (reading_) {
    v = parseAs<double>(raw(key), origin_, key, "a number");
  } else {
    YAML::Emitter e;
    e << v;  // 17 significant digits: reads back the same double
    out_ += std::string(key) + ": " + e.c_str() + "\n";
  }
}

void OptionsYaml::field(const char* key, bool& v) {
  if (reading_)
    v = parseAs<bool>(raw(key), origin_, key, "true or false");
  else
    out_ += std::string(key) + ": " + (v ? "true" : "false") + "\n";
}

void OptionsYaml::field(const char* key, std::string& v) {
  if (reading_) {
    v = parseAs<std::string>(raw(key), origin_, key, "a string");
  } else {
    YAML::Emitter e;
    e << v;
    out_ += std::string(key) + ": " + e.c_str() + "\n";
  }
}

void OptionsYaml::field(const char* key, std::vector<int64_t>& v) {
  if (reading_) {
    v = parseAs<std::vector<int64_t>>(raw(key), origin_, key, "a list of integers");
  } else {
    std::string s = "[";
    for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
    out_ += std::string(key) + ": " + s + "]\n";
  }
}

void OptionsYaml::finish() const {
  for (const auto& kv : in_)
    if (!used_.count(kv.first))
      throw IoError(origin_ + ": key 'network." + kv.first + "' is not an option of this network");
}

}  // namespace gm
