#pragma once
// Reads files written by PyTorch's `torch.save` (its zip format, PyTorch >= 1.6) without
// Python or LibTorch: the pickled object tree with its tensors. For importing checkpoints
// of other implementations (the official GAMMA `.ckp` files, models/official.h).
//
// A restricted unpickler: the opcodes of pickle protocols 2-5 that torch.save writes, and
// only four callables are understood (collections.OrderedDict, torch._utils.
// _rebuild_tensor_v2, _rebuild_parameter and _codecs.encode, protocol 2's bytes); any other
// global becomes an opaque object that is never called. Values live in one table and refer to each
// other by index, so a damaged or hostile file can neither run code nor build cycles that leak.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/npy.h"

namespace gm {

class PickleTree {
 public:
  enum class Kind {
    None,
    Bool,
    Int,
    Float,
    String,
    Bytes,
    List,
    Tuple,
    Dict,
    Tensor,
    Global,
    Object
  };
  struct Node {
    Kind kind = Kind::None;
    bool b = false;
    int64_t i = 0;
    double f = 0;
    std::string s;                             // String, Bytes; Global and Object: "module.name"
    std::vector<int> items;                    // List, Tuple; Object: its arguments
    std::vector<std::pair<int, int>> entries;  // Dict, in insertion order
    NpyArray tensor;                           // Tensor, C order
  };

  int root() const { return root_; }
  const Node& node(int i) const { return nodes_.at(static_cast<size_t>(i)); }
  size_t size() const { return nodes_.size(); }
  // The value of a string key in a dict node, or -1 (also when `dict` is not a dict).
  int get(int dict, const std::string& key) const;
  // "dict", "tensor", "collections.Counter object", ... for error messages.
  std::string describe(int i) const;

 private:
  friend class TorchSaveReader;
  std::vector<Node> nodes_;
  int root_ = -1;
};

// The whole file. IoError naming `path` (and the opcode's byte offset or the member) when
// it is not a torch.save zip file, uses pickle features outside the subset above, or a
// tensor does not fit its storage. Files of the legacy format (before PyTorch 1.6) and
// LibTorch archives (TorchScript, e.g. gamma's own checkpoints) are named as such.
PickleTree readTorchSave(const std::string& path);

}  // namespace gm
