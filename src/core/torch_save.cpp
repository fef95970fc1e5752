#include "core/torch_save.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <unordered_map>

#include "core/error.h"

namespace gm {

int PickleTree::get(int dict, const std::string& key) const {
  if (dict < 0 || node(dict).kind != Kind::Dict) return -1;
  for (const auto& [k, v] : node(dict).entries)
    if (node(k).kind == Kind::String && node(k).s == key) return v;
  return -1;
}

std::string PickleTree::describe(int i) const {
  const Node& n = node(i);
  switch (n.kind) {
    case Kind::None:
      return "None";
    case Kind::Bool:
      return "a bool";
    case Kind::Int:
      return "an int";
    case Kind::Float:
      return "a float";
    case Kind::String:
      return "a string";
    case Kind::Bytes:
      return "bytes";
    case Kind::List:
      return "a list";
    case Kind::Tuple:
      return "a tuple";
    case Kind::Dict:
      return "a dict";
    case Kind::Tensor:
      return "a tensor";
    case Kind::Global:
      return "the global " + n.s;
    case Kind::Object:
      return "a " + n.s + " object";
  }
  return "?";
}

// The element types of torch storages, and how each is held once read. (Not in the
// anonymous namespace: TorchSaveReader, a friend of PickleTree, holds pointers to them.)
struct TorchStorageType {
  const char* name;
  size_t bytes;
  DType dtype;
};
constexpr TorchStorageType kStorageTypes[] = {
    {"FloatStorage", 4, DType::Float32}, {"DoubleStorage", 8, DType::Float64},
    {"HalfStorage", 2, DType::Float32},  {"BFloat16Storage", 2, DType::Float32},
    {"LongStorage", 8, DType::Int64},    {"IntStorage", 4, DType::Int32},
    {"ShortStorage", 2, DType::Int32},   {"CharStorage", 1, DType::Int32},
    {"ByteStorage", 1, DType::UInt8},    {"BoolStorage", 1, DType::Bool},
};

namespace {

using Kind = PickleTree::Kind;

float halfToFloat(uint16_t h) {
  const uint32_t sign = (h >> 15) & 1, exp = (h >> 10) & 0x1f, man = h & 0x3ff;
  float v;
  if (exp == 0)
    v = std::ldexp(static_cast<float>(man), -24);
  else if (exp == 31)
    v = man ? std::numeric_limits<float>::quiet_NaN() : std::numeric_limits<float>::infinity();
  else
    v = std::ldexp(static_cast<float>(man | 0x400), static_cast<int>(exp) - 25);
  return sign ? -v : v;
}

float bfloat16ToFloat(uint16_t b) {
  const uint32_t bits = static_cast<uint32_t>(b) << 16;
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

}  // namespace

class TorchSaveReader {
 public:
  TorchSaveReader(std::string path, std::string prefix, std::vector<uint8_t> pkl)
      : path_(std::move(path)), prefix_(std::move(prefix)), p_(std::move(pkl)) {}

  PickleTree run() {
    while (true) {
      const size_t at = pos_;
      const uint8_t op = byte();
      if (op == '.') break;
      step(op, at);
    }
    if (stack_.size() != 1)
      fail(pos_, "the pickle ends with " + std::to_string(stack_.size()) +
                     " values on its stack instead of one");
    t_.root_ = stack_.back();
    return std::move(t_);
  }

 private:
  struct Storage {
    const TorchStorageType* type;
    std::string key;
    int64_t numel;
  };

  [[noreturn]] void fail(size_t at, const std::string& why) const {
    throw IoError(path_ + ": " + prefix_ + "data.pkl, byte " + std::to_string(at) + ": " + why);
  }

  // --- reading the byte stream ------------------------------------------------
  uint8_t byte() {
    if (pos_ >= p_.size()) fail(pos_, "the pickle ends without its STOP opcode");
    return p_[pos_++];
  }
  const uint8_t* take(uint64_t n) {
    if (n > p_.size() - pos_) fail(pos_, "a value runs past the end of the pickle");
    const uint8_t* q = p_.data() + pos_;
    pos_ += n;
    return q;
  }
  uint64_t uintLE(int n) {
    const uint8_t* q = take(static_cast<uint64_t>(n));
    uint64_t v = 0;
    for (int k = n - 1; k >= 0; --k) v = (v << 8) | q[k];
    return v;
  }
  std::string line() {
    const size_t start = pos_;
    while (byte() != '\n') {
    }
    return std::string(p_.begin() + static_cast<long>(start),
                       p_.begin() + static_cast<long>(pos_ - 1));
  }

  // --- the value table and the stack -------------------------------------------
  int add(PickleTree::Node n) {
    if (t_.nodes_.size() >= (1u << 24)) fail(pos_, "more than 16 million objects");
    t_.nodes_.push_back(std::move(n));
    return static_cast<int>(t_.nodes_.size() - 1);
  }
  int addScalar(Kind k, int64_t i = 0, double f = 0) {
    PickleTree::Node n;
    n.kind = k;
    n.i = i;
    n.b = i != 0;
    n.f = f;
    return add(std::move(n));
  }
  int addString(Kind k, const uint8_t* q, uint64_t len) {
    PickleTree::Node n;
    n.kind = k;
    n.s.assign(reinterpret_cast<const char*>(q), len);
    return add(std::move(n));
  }
  int pop(size_t at) {
    if (stack_.empty() || (!marks_.empty() && stack_.size() <= marks_.back()))
      fail(at, "an opcode needs a value, but the stack is empty");
    const int v = stack_.back();
    stack_.pop_back();
    return v;
  }
  int top(size_t at) {
    if (stack_.empty()) fail(at, "an opcode needs a value, but the stack is empty");
    return stack_.back();
  }
  std::vector<int> popToMark(size_t at) {
    if (marks_.empty()) fail(at, "an opcode needs a MARK, but there is none");
    const size_t m = marks_.back();
    marks_.pop_back();
    std::vector<int> v(stack_.begin() + static_cast<long>(m), stack_.end());
    stack_.resize(m);
    return v;
  }
  PickleTree::Node& mut(int i) { return t_.nodes_[static_cast<size_t>(i)]; }
  int makeSeq(Kind k, std::vector<int> items) {
    PickleTree::Node n;
    n.kind = k;
    n.items = std::move(items);
    return add(std::move(n));
  }
  void setItems(int dict, const std::vector<int>& kv, size_t at) {
    if (t_.node(dict).kind != Kind::Dict) fail(at, "SETITEM(S) on " + t_.describe(dict));
    if (kv.size() % 2) fail(at, "SETITEMS with an odd number of values");
    auto& e = mut(dict).entries;
    for (size_t k = 0; k < kv.size(); k += 2) {
      const auto& key = t_.node(kv[k]);
      auto same = std::find_if(e.begin(), e.end(), [&](const std::pair<int, int>& p) {
        const auto& o = t_.node(p.first);
        return o.kind == key.kind && (key.kind == Kind::String ? o.s == key.s : o.i == key.i) &&
               (key.kind == Kind::String || key.kind == Kind::Int);
      });
      if (same != e.end())
        same->second = kv[k + 1];
      else
        e.emplace_back(kv[k], kv[k + 1]);
    }
  }
  void appendItems(int list, const std::vector<int>& items, size_t at) {
    if (t_.node(list).kind != Kind::List) fail(at, "APPEND(S) on " + t_.describe(list));
    auto& v = mut(list).items;
    v.insert(v.end(), items.begin(), items.end());
  }
  int memoGet(uint64_t key, size_t at) {
    auto it = memo_.find(key);
    if (it == memo_.end()) fail(at, "memo entry " + std::to_string(key) + " was never stored");
    return it->second;
  }

  // --- torch's callables ---------------------------------------------------------
  int64_t intArg(int i, size_t at, const char* what) const {
    const auto& n = t_.node(i);
    if (n.kind != Kind::Int && n.kind != Kind::Bool)
      fail(at, std::string(what) + " must be an int, not " + t_.describe(i));
    return n.i;
  }
  std::vector<int64_t> intTuple(int i, size_t at, const char* what) const {
    const auto& n = t_.node(i);
    if (n.kind != Kind::Tuple && n.kind != Kind::List)
      fail(at, std::string(what) + " must be a tuple of ints, not " + t_.describe(i));
    std::vector<int64_t> v;
    for (int e : n.items) v.push_back(intArg(e, at, what));
    return v;
  }

  int persistentLoad(int pid, size_t at) {
    const auto& n = t_.node(pid);
    if (n.kind != Kind::Tuple || n.items.size() != 5 || t_.node(n.items[0]).s != "storage")
      fail(at, "a persistent id that is not ('storage', type, key, location, numel)");
    const auto& type = t_.node(n.items[1]);
    const std::string tname = type.s.substr(type.s.rfind('.') + 1);
    const TorchStorageType* st = nullptr;
    for (const auto& s : kStorageTypes)
      if (tname == s.name) st = &s;
    if (type.kind != Kind::Global || !st) fail(at, "unsupported storage type " + type.s);
    const auto& key = t_.node(n.items[2]);
    if (key.kind != Kind::String || key.s.empty() || key.s.find('/') != std::string::npos)
      fail(at, "a storage key that is not a plain name");
    const int64_t numel = intArg(n.items[4], at, "a storage's size");
    if (numel < 0) fail(at, "a storage of negative size");
    PickleTree::Node obj;
    obj.kind = Kind::Object;
    obj.s = "torch storage " + key.s;
    const int i = add(std::move(obj));
    storages_[i] = Storage{st, key.s, numel};
    return i;
  }

  const std::vector<uint8_t>& storageBytes(const Storage& s, size_t at) {
    auto it = bytes_.find(s.key);
    if (it != bytes_.end()) return it->second;
    const std::string member = prefix_ + "data/" + s.key;
    auto data = readZipMember(path_, member);
    if (data.size() != static_cast<uint64_t>(s.numel) * s.type->bytes)
      fail(at, "storage " + member + " holds " + std::to_string(data.size()) + " bytes, not the " +
                   std::to_string(s.numel) + " x " + std::to_string(s.type->bytes) + " stated");
    return bytes_.emplace(s.key, std::move(data)).first->second;
  }

  // torch._utils._rebuild_tensor_v2(storage, offset, size, stride, requires_grad, hooks[, meta])
  int rebuildTensor(const std::vector<int>& args, size_t at) {
    if (args.size() < 4) fail(at, "_rebuild_tensor_v2 with fewer than 4 arguments");
    auto sit = storages_.find(args[0]);
    if (sit == storages_.end()) fail(at, "_rebuild_tensor_v2 of " + t_.describe(args[0]));
    const Storage& s = sit->second;
    // First: the storage's real size bounds every product below (no overflow).
    const auto& raw = storageBytes(s, at);
    const int64_t offset = intArg(args[1], at, "a tensor's storage offset");
    const auto size = intTuple(args[2], at, "a tensor's size");
    const auto stride = intTuple(args[3], at, "a tensor's stride");
    if (size.size() != stride.size() || size.size() > 16)
      fail(at, "a tensor's size and stride differ in length (or exceed 16 dimensions)");
    int64_t numel = 1, last = offset;
    for (size_t d = 0; d < size.size(); ++d) {
      if (size[d] < 0 || stride[d] < 0) fail(at, "a tensor with a negative size or stride");
      if (size[d] == 0) numel = 0;
      if (numel && size[d] > s.numel) fail(at, "a tensor larger than its storage");
      if (numel && __builtin_mul_overflow(numel, size[d], &numel))
        fail(at, "a tensor larger than its storage");
      if (numel > s.numel) fail(at, "a tensor larger than its storage");
      if (size[d] > 0 && stride[d] > s.numel) fail(at, "a tensor stride beyond its storage");
    }
    for (size_t d = 0; d < size.size() && numel > 0; ++d) {
      int64_t reach = 0;
      if (__builtin_mul_overflow(size[d] - 1, stride[d], &reach) ||
          __builtin_add_overflow(last, reach, &last))
        fail(at, "a tensor reaches past the end of its storage " + s.key);
    }
    if (offset < 0 || (numel > 0 && last >= s.numel))
      fail(at, "a tensor reaches past the end of its storage " + s.key);
    NpyArray a;
    a.dtype = s.type->dtype;
    a.shape = size;
    a.itemsize = a.dtype == DType::Float64 || a.dtype == DType::Int64   ? 8
                 : a.dtype == DType::Float32 || a.dtype == DType::Int32 ? 4
                                                                        : 1;
    a.data.resize(static_cast<size_t>(numel) * a.itemsize);
    std::vector<int64_t> idx(size.size(), 0);
    for (int64_t e = 0; e < numel; ++e) {
      int64_t src = offset;
      for (size_t d = 0; d < size.size(); ++d) src += idx[d] * stride[d];
      convert(raw.data() + src * s.type->bytes, a.data.data() + e * a.itemsize, *s.type);
      for (int d = static_cast<int>(size.size()) - 1; d >= 0; --d) {
        if (++idx[static_cast<size_t>(d)] < size[static_cast<size_t>(d)]) break;
        idx[static_cast<size_t>(d)] = 0;
      }
    }
    PickleTree::Node n;
    n.kind = Kind::Tensor;
    n.tensor = std::move(a);
    return add(std::move(n));
  }

  static void convert(const uint8_t* in, uint8_t* out, const TorchStorageType& t) {
    const std::string name = t.name;
    if (name == "HalfStorage" || name == "BFloat16Storage") {
      uint16_t h;
      std::memcpy(&h, in, 2);
      const float f = name == "HalfStorage" ? halfToFloat(h) : bfloat16ToFloat(h);
      std::memcpy(out, &f, 4);
    } else if (name == "ShortStorage" || name == "CharStorage") {
      int16_t s16 = 0;
      int8_t s8 = 0;
      if (name == "ShortStorage")
        std::memcpy(&s16, in, 2);
      else
        std::memcpy(&s8, in, 1);
      const int32_t v = name == "ShortStorage" ? s16 : s8;
      std::memcpy(out, &v, 4);
    } else {
      std::memcpy(out, in, t.bytes);
    }
  }

  // _codecs.encode(text, 'latin1'): protocol 2 pickles bytes as the text whose code points
  // are the bytes (held here as UTF-8).
  int latin1Bytes(const std::vector<int>& args, size_t at) {
    if (args.size() != 2 || t_.node(args[0]).kind != Kind::String ||
        t_.node(args[1]).kind != Kind::String || t_.node(args[1]).s != "latin1")
      fail(at, "_codecs.encode other than (text, 'latin1')");
    const std::string& u = t_.node(args[0]).s;
    std::string b;
    for (size_t k = 0; k < u.size(); ++k) {
      const auto c = static_cast<uint8_t>(u[k]);
      if (c < 0x80) {
        b += static_cast<char>(c);
      } else if ((c & 0xfe) == 0xc2 && k + 1 < u.size() &&
                 (static_cast<uint8_t>(u[k + 1]) & 0xc0) == 0x80) {
        b += static_cast<char>(((c & 0x03) << 6) | (static_cast<uint8_t>(u[++k]) & 0x3f));
      } else {
        fail(at, "_codecs.encode of text that is not latin-1");
      }
    }
    return addString(Kind::Bytes, reinterpret_cast<const uint8_t*>(b.data()), b.size());
  }

  int reduce(int callable, int args, size_t at) {
    const auto& c = t_.node(callable);
    const auto& a = t_.node(args);
    if (a.kind != Kind::Tuple) fail(at, "REDUCE with arguments that are " + t_.describe(args));
    if (c.kind == Kind::Global && c.s == "collections.OrderedDict") {
      PickleTree::Node d;
      d.kind = Kind::Dict;
      const int i = add(std::move(d));
      if (!a.items.empty()) {  // OrderedDict([(key, value), ...])
        const auto& pairs = t_.node(a.items[0]);
        if (pairs.kind != Kind::List && pairs.kind != Kind::Tuple)
          fail(at, "OrderedDict of " + t_.describe(a.items[0]));
        std::vector<int> kv;
        for (int p : pairs.items) {
          const auto& pair = t_.node(p);
          if (pair.kind != Kind::Tuple || pair.items.size() != 2)
            fail(at, "OrderedDict item that is not a (key, value) pair");
          kv.push_back(pair.items[0]);
          kv.push_back(pair.items[1]);
        }
        setItems(i, kv, at);
      }
      return i;
    }
    if (c.kind == Kind::Global && c.s == "torch._utils._rebuild_tensor_v2")
      return rebuildTensor(a.items, at);
    if (c.kind == Kind::Global && (c.s == "torch._utils._rebuild_parameter" ||
                                   c.s == "torch._utils._rebuild_parameter_with_state")) {
      if (a.items.empty() || t_.node(a.items[0]).kind != Kind::Tensor)
        fail(at, c.s + " of something that is not a tensor");
      return a.items[0];
    }
    if (c.kind == Kind::Global && c.s == "_codecs.encode")  // protocol 2's bytes
      return latin1Bytes(a.items, at);
    PickleTree::Node o;  // kept, never called
    o.kind = Kind::Object;
    o.s = c.kind == Kind::Global ? c.s : "unknown";
    o.items = a.items;
    return add(std::move(o));
  }

  void step(uint8_t op, size_t at) {
    switch (op) {
      case 0x80:
        byte();
        break;  // PROTO
      case 0x95:
        uintLE(8);
        break;  // FRAME: a hint only
      case '(':
        marks_.push_back(stack_.size());
        break;
      case '0':
        pop(at);
        break;
      case '1':
        popToMark(at);
        break;
      case '2':
        stack_.push_back(top(at));
        break;
      case 'N':
        stack_.push_back(addScalar(Kind::None));
        break;
      case 0x88:
        stack_.push_back(addScalar(Kind::Bool, 1));
        break;
      case 0x89:
        stack_.push_back(addScalar(Kind::Bool, 0));
        break;
      case 'J':
        stack_.push_back(addScalar(Kind::Int, static_cast<int32_t>(uintLE(4))));
        break;
      case 'K':
        stack_.push_back(addScalar(Kind::Int, byte()));
        break;
      case 'M':
        stack_.push_back(addScalar(Kind::Int, static_cast<int64_t>(uintLE(2))));
        break;
      case 0x8a:    // LONG1
      case 0x8b: {  // LONG4
        const uint64_t n = op == 0x8a ? byte() : uintLE(4);
        if (n > 8) fail(at, "an integer wider than 64 bits");
        const uint8_t* q = take(n);
        uint64_t v = 0;
        for (int k = static_cast<int>(n) - 1; k >= 0; --k) v = (v << 8) | q[k];
        if (n > 0 && n < 8 && (q[n - 1] & 0x80)) v |= ~uint64_t{0} << (8 * n);  // sign
        stack_.push_back(addScalar(Kind::Int, static_cast<int64_t>(v)));
        break;
      }
      case 'G': {  // BINFLOAT, big-endian
        const uint8_t* q = take(8);
        uint64_t bits = 0;
        for (int k = 0; k < 8; ++k) bits = (bits << 8) | q[k];
        double d;
        std::memcpy(&d, &bits, 8);
        stack_.push_back(addScalar(Kind::Float, 0, d));
        break;
      }
      case 'X':
      case 0x8c:
      case 0x8d:
      case 'B':
      case 'C':
      case 0x8e:
      case 'U':
      case 'T': {
        const bool text = op == 'X' || op == 0x8c || op == 0x8d || op == 'U' || op == 'T';
        const int w = op == 0x8c || op == 'C' || op == 'U' ? 1 : op == 0x8d || op == 0x8e ? 8 : 4;
        const uint64_t n = uintLE(w);
        stack_.push_back(addString(text ? Kind::String : Kind::Bytes, take(n), n));
        break;
      }
      case ']':
        stack_.push_back(makeSeq(Kind::List, {}));
        break;
      case ')':
        stack_.push_back(makeSeq(Kind::Tuple, {}));
        break;
      case '}': {
        PickleTree::Node d;
        d.kind = Kind::Dict;
        stack_.push_back(add(std::move(d)));
        break;
      }
      case 'l':
        stack_.push_back(makeSeq(Kind::List, popToMark(at)));
        break;
      case 't':
        stack_.push_back(makeSeq(Kind::Tuple, popToMark(at)));
        break;
      case 0x85:
      case 0x86:
      case 0x87: {
        std::vector<int> v(static_cast<size_t>(op - 0x84));
        for (size_t k = v.size(); k-- > 0;) v[k] = pop(at);
        stack_.push_back(makeSeq(Kind::Tuple, std::move(v)));
        break;
      }
      case 'd': {
        auto kv = popToMark(at);
        PickleTree::Node d;
        d.kind = Kind::Dict;
        const int i = add(std::move(d));
        setItems(i, kv, at);
        stack_.push_back(i);
        break;
      }
      case 'a': {
        const int v = pop(at);
        appendItems(top(at), {v}, at);
        break;
      }
      case 'e': {
        auto v = popToMark(at);
        appendItems(top(at), v, at);
        break;
      }
      case 's': {
        const int v = pop(at), k = pop(at);
        setItems(top(at), {k, v}, at);
        break;
      }
      case 'u': {
        auto kv = popToMark(at);
        setItems(top(at), kv, at);
        break;
      }
      case 'c': {
        const std::string module = line(), name = line();
        PickleTree::Node g;
        g.kind = Kind::Global;
        g.s = module + "." + name;
        stack_.push_back(add(std::move(g)));
        break;
      }
      case 0x93: {  // STACK_GLOBAL
        const int name = pop(at), module = pop(at);
        if (t_.node(name).kind != Kind::String || t_.node(module).kind != Kind::String)
          fail(at, "STACK_GLOBAL of non-strings");
        PickleTree::Node g;
        g.kind = Kind::Global;
        g.s = t_.node(module).s + "." + t_.node(name).s;
        stack_.push_back(add(std::move(g)));
        break;
      }
      case 'R': {
        const int args = pop(at), callable = pop(at);
        stack_.push_back(reduce(callable, args, at));
        break;
      }
      case 0x81: {  // NEWOBJ
        const int args = pop(at), cls = pop(at);
        PickleTree::Node o;
        o.kind = Kind::Object;
        o.s = t_.node(cls).kind == Kind::Global ? t_.node(cls).s : "unknown";
        if (t_.node(args).kind == Kind::Tuple) o.items = t_.node(args).items;
        stack_.push_back(add(std::move(o)));
        break;
      }
      case 'b': {  // BUILD: object state (e.g. _metadata) is not kept
        pop(at);
        top(at);
        break;
      }
      case 'Q':
        stack_.push_back(persistentLoad(pop(at), at));
        break;
      case 'q':
        memo_[byte()] = top(at);
        break;
      case 'r':
        memo_[uintLE(4)] = top(at);
        break;
      case 0x94:
        memo_[memo_.size()] = top(at);
        break;
      case 'h':
        stack_.push_back(memoGet(byte(), at));
        break;
      case 'j':
        stack_.push_back(memoGet(uintLE(4), at));
        break;
      default: {
        char hex[8];
        std::snprintf(hex, sizeof(hex), "0x%02x", op);
        fail(at, std::string("unsupported pickle opcode ") + hex);
      }
    }
  }

  std::string path_, prefix_;
  std::vector<uint8_t> p_;
  size_t pos_ = 0;
  PickleTree t_;
  std::vector<int> stack_;
  std::vector<size_t> marks_;
  std::unordered_map<uint64_t, int> memo_;
  std::map<int, Storage> storages_;
  std::map<std::string, std::vector<uint8_t>> bytes_;
};

PickleTree readTorchSave(const std::string& path) {
  std::vector<std::string> names;
  try {
    names = zipMemberNames(path);
  } catch (const IoError&) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw IoError(path + ": cannot open");
    // The legacy format starts with a pickled magic number (LONG1 0x1950a86a20f9469cfc6c).
    const uint8_t magic[] = {0x80, 0x02, 0x8a, 0x0a, 0x6c, 0xfc, 0x9c, 0x46, 0xf9, 0x20, 0x6a};
    uint8_t head[sizeof(magic)] = {0};
    f.read(reinterpret_cast<char*>(head), sizeof(head));
    if (std::memcmp(head, magic, sizeof(magic)) == 0)
      throw IoError(path +
                    ": a torch.save file of the legacy format (before PyTorch 1.6); save it again "
                    "with a newer PyTorch: torch.save(torch.load(OLD), NEW)");
    throw IoError(path + ": not a torch.save file (neither a zip archive nor the legacy format)");
  }
  std::string pkl;
  for (const auto& n : names) {
    const size_t slash = n.find('/');
    if (slash != std::string::npos && n.substr(slash + 1) == "constants.pkl")
      throw IoError(path +
                    ": a LibTorch (TorchScript) archive such as gamma's own checkpoints, "
                    "not a torch.save file");
    if (slash != std::string::npos && n.substr(slash + 1) == "data.pkl") pkl = n;
  }
  if (pkl.empty())
    throw IoError(path + ": a zip archive without <name>/data.pkl: not a torch.save file");
  const std::string prefix = pkl.substr(0, pkl.size() - std::string("data.pkl").size());
  if (std::find(names.begin(), names.end(), prefix + "byteorder") != names.end()) {
    const auto order = readZipMember(path, prefix + "byteorder");
    if (std::string(order.begin(), order.end()) != "little")
      throw IoError(path + ": tensors in big-endian byte order are not supported");
  }
  return TorchSaveReader(path, prefix, readZipMember(path, pkl)).run();
}

}  // namespace gm
