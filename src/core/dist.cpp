#include "core/dist.h"

#include <ATen/ATen.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <map>
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>

#include "core/error.h"

namespace gm::dist {

namespace {

struct State {
  Env env;
  c10::intrusive_ptr<c10d::Store> store;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> pg;
  Stats stats;
};
State& state() {
  static State s;
  return s;
}

struct ScopeState {
  bool on = false;
  Shard shard;
};
thread_local ScopeState g_scope;

// Buffers of at most this many bytes per collective call (one for every model here).
constexpr int64_t kBucketBytes = 64ll << 20;

int envInt(const char* name, int fallback, int lo, int hi) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  char* end = nullptr;
  const long x = std::strtol(v, &end, 10);
  if (*end != '\0' || x < lo || x > hi)
    throw ConfigError(std::string("environment variable ") + name + "='" + v +
                      "': expected an integer in [" + std::to_string(lo) + ", " +
                      std::to_string(hi) + "]");
  return static_cast<int>(x);
}

// c10's errors carry a C++ backtrace in what(); the user gets the message alone.
std::string brief(const std::exception& e) {
  if (const auto* c = dynamic_cast<const c10::Error*>(&e)) return c->what_without_backtrace();
  return e.what();
}

std::string where(const Env& e) {
  return e.master_addr + ":" + std::to_string(e.master_port);
}

[[noreturn]] void fail(const char* what, const std::exception& e) {
  const State& s = state();
  throw CheckError(std::string("distributed ") + what + " failed on rank " +
                   std::to_string(s.env.rank) + " of " + std::to_string(s.env.world) +
                   " (a rank died or did not answer within " +
                   std::to_string(static_cast<int>(s.env.timeout_s)) + " s): " + brief(e));
}

// Starts a collective, counted in the stats; rethrows Gloo's errors with context.
c10::intrusive_ptr<c10d::Work> launch(const char* what,
                                      const std::function<c10::intrusive_ptr<c10d::Work>()>& start,
                                      int64_t bytes) {
  c10::intrusive_ptr<c10d::Work> work;
  try {
    work = start();
  } catch (const std::exception& e) {
    fail(what, e);
  }
  state().stats.calls++;
  state().stats.bytes += bytes;
  return work;
}

// Waits (at most the timeout) for a started collective; the time goes to the stats.
void await(const char* what, const c10::intrusive_ptr<c10d::Work>& work) {
  State& s = state();
  const auto t0 = std::chrono::steady_clock::now();
  try {
    work->wait(std::chrono::milliseconds(static_cast<int64_t>(s.env.timeout_s * 1000)));
  } catch (const std::exception& e) {
    fail(what, e);
  }
  s.stats.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// One collective, timed; rethrows Gloo's errors (a peer gone, a timeout) with context.
void run(const char* what, const std::function<c10::intrusive_ptr<c10d::Work>()>& start,
         int64_t bytes) {
  await(what, launch(what, start, bytes));
}

// Flattens same-dtype tensors into buckets, applies `op` to each bucket, copies back.
void bucketed(std::vector<at::Tensor>& ts,
              const std::function<void(at::Tensor&, int64_t bytes)>& op) {
  std::map<at::ScalarType, std::vector<size_t>> by_type;
  for (size_t i = 0; i < ts.size(); ++i)
    if (ts[i].defined() && ts[i].numel() > 0) by_type[ts[i].scalar_type()].push_back(i);
  for (auto& [type, idx] : by_type) {
    size_t a = 0;
    while (a < idx.size()) {
      size_t b = a;
      int64_t bytes = 0;
      while (b < idx.size() && (b == a || bytes + ts[idx[b]].nbytes() <= kBucketBytes))
        bytes += ts[idx[b++]].nbytes();
      std::vector<at::Tensor> flat;
      for (size_t k = a; k < b; ++k) flat.push_back(ts[idx[k]].reshape({-1}));
      at::Tensor buf = at::cat(flat);
      op(buf, bytes);
      int64_t off = 0;
      for (size_t k = a; k < b; ++k) {
        at::Tensor& t = ts[idx[k]];
        t.copy_(buf.narrow(0, off, t.numel()).view(t.sizes()));
        off += t.numel();
      }
      a = b;
    }
  }
}

}  // namespace

Env envFromEnvironment() {
  Env e;
  e.world = envInt("WORLD_SIZE", 1, 1, 65536);
  if (e.world == 1) return e;
  if (!std::getenv("RANK"))
    throw ConfigError("environment variable RANK is unset (WORLD_SIZE=" + std::to_string(e.world) +
                      " needs RANK in [0, WORLD_SIZE))");
  e.rank = envInt("RANK", 0, 0, e.world - 1);
  e.local_rank = envInt("LOCAL_RANK", e.rank, 0, 65535);
  if (const char* a = std::getenv("MASTER_ADDR"); a && *a) e.master_addr = a;
  e.master_port = envInt("MASTER_PORT", 29500, 1, 65535);
  e.timeout_s = envInt("GAMMA_DIST_TIMEOUT", 300, 1, 86400);
  return e;
}

void init(const Env& env) {
  State& s = state();
  GAMMA_CHECK(!s.pg, "dist::init called twice");
  s.env = env;
  if (env.world <= 1) return;
  const auto timeout = std::chrono::milliseconds(static_cast<int64_t>(env.timeout_s * 1000));
  c10d::TCPStoreOptions so;
  so.port = static_cast<uint16_t>(env.master_port);
  so.isServer = env.rank == 0;
  so.numWorkers = env.world;
  so.waitWorkers = false;  // the group's own rendezvous below waits (with the timeout)
  so.timeout = timeout;
  try {
    s.store = c10::make_intrusive<c10d::TCPStore>(env.master_addr, so);
  } catch (const std::exception& e) {
    throw CheckError("rank " + std::to_string(env.rank) + ": cannot " +
                     (env.rank == 0 ? "listen on " + where(env) + " (port in use? set MASTER_PORT)"
                                    : "reach rank 0's store at " + where(env) + " within " +
                                          std::to_string(static_cast<int>(env.timeout_s)) + " s") +
                     ": " + brief(e));
  }
  auto opts = c10d::ProcessGroupGloo::Options::create();
  opts->timeout = timeout;
  try {
    // Rank 0 listens on the address its peers use; the others on their own host, except
    // in a job on one machine (MASTER_ADDR on loopback, as --nproc sets it), where all use
    // loopback: a container's hostname need not resolve to a usable address.
    const bool local = env.master_addr == "127.0.0.1" || env.master_addr == "localhost";
    opts->devices.push_back(env.rank == 0 || local
                                ? c10d::ProcessGroupGloo::createDeviceForHostname(env.master_addr)
                                : c10d::ProcessGroupGloo::createDefaultDevice());
    s.pg = c10::make_intrusive<c10d::ProcessGroupGloo>(s.store, env.rank, env.world, opts);
  } catch (const std::exception& e) {
    throw CheckError("rank " + std::to_string(env.rank) + " of " + std::to_string(env.world) +
                     ": the process group did not form within " +
                     std::to_string(static_cast<int>(env.timeout_s)) + " s (store " + where(env) +
                     "; every rank started?): " + brief(e));
  }
}

bool active() {
  return static_cast<bool>(state().pg);
}
int rank() {
  return active() ? state().env.rank : 0;
}
int world() {
  return active() ? state().env.world : 1;
}
int freeLoopbackPort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw CheckError("cannot open a socket to find a free port (set MASTER_PORT)");
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof(a);
  const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) == 0 &&
                  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0;
  ::close(fd);
  if (!ok) throw CheckError("cannot find a free port on 127.0.0.1 (set MASTER_PORT)");
  return ntohs(a.sin_port);
}

void allreduceSum(at::Tensor& t) {
  if (!active()) return;
  GAMMA_CHECK(t.is_contiguous(), "dist::allreduceSum: a contiguous tensor");
  std::vector<at::Tensor> v{t};
  run(
      "all-reduce", [&] { return state().pg->allreduce(v); }, t.nbytes());
}

struct Pending::Impl {
  c10::intrusive_ptr<c10d::Work> work;
};
Pending::Pending() = default;
Pending::~Pending() = default;
Pending::Pending(Pending&&) noexcept = default;
Pending& Pending::operator=(Pending&&) noexcept = default;

Pending allreduceSumAsync(const at::Tensor& t) {
  Pending p;
  if (!active()) return p;
  GAMMA_CHECK(t.is_contiguous(), "dist::allreduceSumAsync: a contiguous tensor");
  std::vector<at::Tensor> v{t};
  p.impl_ = std::make_unique<Pending::Impl>();
  p.impl_->work = launch(
      "all-reduce", [&] { return state().pg->allreduce(v); }, t.nbytes());
  return p;
}

void Pending::wait() {
  if (!impl_) return;
  const std::unique_ptr<Impl> done = std::move(impl_);
  await("all-reduce", done->work);
}

void allreduceMax(at::Tensor& t) {
  if (!active()) return;
  GAMMA_CHECK(t.is_contiguous(), "dist::allreduceMax: a contiguous tensor");
  std::vector<at::Tensor> v{t};
  c10d::AllreduceOptions o;
  o.reduceOp = c10d::ReduceOp::MAX;
  run(
      "all-reduce (max)", [&] { return state().pg->allreduce(v, o); }, t.nbytes());
}

void allreduceSum(std::vector<at::Tensor>& ts) {
  if (!active()) return;
  bucketed(ts, [](at::Tensor& buf, int64_t bytes) {
    std::vector<at::Tensor> v{buf};
    run(
        "all-reduce", [&] { return state().pg->allreduce(v); }, bytes);
  });
}

void broadcast(std::vector<at::Tensor>& ts, int root) {
  if (!active()) return;
  bucketed(ts, [root](at::Tensor& buf, int64_t bytes) {
    std::vector<at::Tensor> v{buf};
    c10d::BroadcastOptions o;
    o.rootRank = root;
    run(
        "broadcast", [&] { return state().pg->broadcast(v, o); }, bytes);
  });
}

at::Tensor shareFrom(const at::Tensor& t, int root) {
  if (!active()) return t;
  // Shape first: [defined, dtype, ndim, sizes (at most 8)].
  auto meta = at::zeros({11}, at::kLong);
  if (rank() == root && t.defined()) {
    GAMMA_CHECK(t.dim() <= 8, "dist::shareFrom: at most 8 dimensions");
    meta[0] = 1;
    meta[1] = static_cast<int64_t>(t.scalar_type());
    meta[2] = t.dim();
    for (int64_t d = 0; d < t.dim(); ++d) meta[3 + d] = t.size(d);
  }
  std::vector<at::Tensor> m{meta};
  broadcast(m, root);
  if (meta[0].item<int64_t>() == 0) return at::Tensor();
  std::vector<int64_t> sizes;
  for (int64_t d = 0; d < meta[2].item<int64_t>(); ++d)
    sizes.push_back(meta[3 + d].item<int64_t>());
  const auto type = static_cast<at::ScalarType>(meta[1].item<int64_t>());
  std::vector<at::Tensor> v{rank() == root ? t.contiguous().clone()
                                           : at::zeros(sizes, at::TensorOptions().dtype(type))};
  if (v[0].numel() > 0) broadcast(v, root);
  return v[0];
}

void barrier() {
  if (!active()) return;
  run(
      "barrier", [] { return state().pg->barrier(); }, 0);
}

Stats stats() {
  return state().stats;
}
void resetStats() {
  state().stats = {};
}

Shard shardOf(int64_t total) {
  const int64_t W = world(), r = rank();
  Shard s;
  s.total = total;
  const int64_t base = total / W, extra = total % W;
  s.size = base + (r < extra ? 1 : 0);
  s.begin = r * base + std::min<int64_t>(r, extra);
  return s;
}

ShardScope::ShardScope(const Shard& shard) {
  GAMMA_CHECK(!g_scope.on, "dist::ShardScope: scopes do not nest");
  g_scope.on = true;
  g_scope.shard = shard;
}
ShardScope::~ShardScope() {
  g_scope.on = false;
}

at::Tensor shardMean(const at::Tensor& m) {
  if (!g_scope.on || !active()) return m;
  const double f = static_cast<double>(g_scope.shard.size) / g_scope.shard.total;
  at::Tensor v = (m.detach().to(at::kDouble) * f).reshape({-1}).contiguous();
  allreduceSum(v);
  const at::Tensor global = v.to(m.scalar_type()).view(m.sizes());
  const at::Tensor local = m * f;
  return local + (global - local.detach());
}

at::Tensor shardShare(const at::Tensor& m) {
  if (!g_scope.on || g_scope.shard.size == g_scope.shard.total) return m;
  return m * (static_cast<double>(g_scope.shard.size) / g_scope.shard.total);
}

at::Tensor asShare(const at::Tensor& v) {
  if (!g_scope.on || g_scope.shard.size == g_scope.shard.total) return v;
  const double f = static_cast<double>(g_scope.shard.size) / g_scope.shard.total;
  return v + (f - 1.0) * v.detach();
}

namespace {
at::Tensor shardNoise(std::vector<int64_t> sizes, bool normal) {
  if (!g_scope.on || g_scope.shard.size == g_scope.shard.total)
    return normal ? at::randn(sizes) : at::rand(sizes);
  // Rows come item-major, the same number per item (e.g. one per frame of a primitive).
  GAMMA_CHECK(!sizes.empty() && sizes[0] % g_scope.shard.size == 0,
              "dist::shardRandn: the first size must be a multiple of the shard's batch");
  const int64_t per = sizes[0] / g_scope.shard.size;
  sizes[0] = g_scope.shard.total * per;
  at::Tensor full = normal ? at::randn(sizes) : at::rand(sizes);
  return full.narrow(0, g_scope.shard.begin * per, g_scope.shard.size * per);
}
}  // namespace

at::Tensor shardRandn(std::vector<int64_t> sizes) {
  return shardNoise(std::move(sizes), true);
}
at::Tensor shardRand(std::vector<int64_t> sizes) {
  return shardNoise(std::move(sizes), false);
}

}  // namespace gm::dist
