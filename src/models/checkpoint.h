#pragma once
// The checkpoint file format, owned by the models layer: trainers write it, inference,
// evaluation and population read it through here and the network loaders of
// models/load.h, none of them through src/train.
// A LibTorch archive holding
//   format     "gamma-checkpoint-1"
//   kind       predictor | regressor | poseprior | policy
//   network    the network's own options as YAML (e.g. "h_dim: 256"); files written
//              before it have none, and their loaders take the options from `config`
//   model      the weights; precision "half" when `gamma models half` wrote the file
//   optimizer  the trainer's Adam state (absent in shipped copies), epoch, seed
//   config     the resolved training config: provenance; read to build a network only
//              from files without `network`
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace torch::nn {
class Module;
}
namespace torch::optim {
class Optimizer;
}

namespace gm {

struct CheckpointInfo {
  std::string kind;
  std::string network_yaml;  // the network's options; "" in files from before the key
  std::string config_yaml;   // the training config (provenance)
  int epoch = 0;             // epochs completed
  uint64_t seed = 0;
};

// Atomic: written to a temporary name, then renamed. `optimizer` may be null;
// `network_yaml`: the network's options (optionsYaml() in models/load.h).
void saveCheckpoint(const std::string& path, const std::string& kind, torch::nn::Module& module,
                    torch::optim::Optimizer* optimizer, int epoch, uint64_t seed,
                    const std::string& config_yaml, const std::string& network_yaml = "");
// The metadata only; IoError naming the file when it is missing, not ours, or of another
// kind than `expect_kind` (when given).
CheckpointInfo readCheckpointInfo(const std::string& path, const std::string& expect_kind = "");
// Loads weights (and optimizer state when given) into a network built with the right
// options; IoError naming the file otherwise.
CheckpointInfo loadCheckpoint(const std::string& path, torch::nn::Module& module,
                              torch::optim::Optimizer* optimizer = nullptr,
                              const std::string& expect_kind = "");
// Copies a checkpoint without its optimizer state, floating-point weights in half
// precision (shipping size); loaders turn them back to float. Atomic. Returns bytes.
int64_t writeHalfCheckpoint(const std::string& in, const std::string& out);

// A network's options as YAML and back: one `key: value` line per option, in the order
// the network's visitor names them. Reading names `origin` (the checkpoint) and the key on
// any error, and rejects keys no visitor asked for.
class OptionsYaml {
 public:
  OptionsYaml() = default;                                          // writing
  OptionsYaml(const std::string& text, const std::string& origin);  // reading

  // Writing: appends `key: v`. Reading: sets `v` from its key (required).
  void field(const char* key, int64_t& v);
  void field(const char* key, double& v);
  void field(const char* key, bool& v);
  void field(const char* key, std::string& v);
  void field(const char* key, std::vector<int64_t>& v);
  // A key that files written before it existed lack: reading, whether the text has it
  // (call field() only then, else the option keeps its default); writing, always true.
  bool has(const char* key) const { return !reading_ || in_.count(key) > 0; }
  // Reading: throws if the text had keys no field() asked for.
  void finish() const;
  const std::string& text() const { return out_; }

 private:
  const std::string& raw(const char* key);
  bool reading_ = false;
  std::string origin_, out_;
  std::map<std::string, std::string> in_;
  std::set<std::string> used_;
};

}  // namespace gm
