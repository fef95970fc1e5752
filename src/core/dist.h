#pragma once
// Data-parallel training on PyTorch's own distributed engine: one c10d ProcessGroupGloo per
// process, rendezvous through a c10d TCPStore, configured by torchrun's environment
// convention (MASTER_ADDR, MASTER_PORT, WORLD_SIZE, RANK, LOCAL_RANK). Without WORLD_SIZE
// (or WORLD_SIZE=1) nothing is initialised and every call below is a cheap no-op, so the
// single-process path stays exactly what it was. c10d's headers stay in dist.cpp.
//
// How a trainer uses it (docs/training.md, "Data-parallel training"): every rank draws the
// same global batch from the seeded sampler and takes its contiguous shard (shardOf); while
// a ShardScope is alive, every batch-mean loss term becomes this rank's share of the global
// batch's term (shardShare: no communication; shardMean + asShare for a term nonlinear in
// a batch mean, such as the robust KLD), and shardRandn()/shardRand() give this rank's rows
// of the noise one process would draw for the whole batch; after backward the gradients and
// the terms' shares are summed over ranks in one flat buffer (one collective per step). The
// result equals the one-process step up to the order of float additions, for any number
// of ranks.
#include <ATen/core/Tensor.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace gm::dist {

struct Env {
  int rank = 0, world = 1, local_rank = 0;
  std::string master_addr = "127.0.0.1";
  int master_port = 29500;
  double timeout_s = 300;  // a peer that does not answer within this ends the job
};

// The torchrun variables of this process; world 1 when WORLD_SIZE is unset. ConfigError
// naming the variable when one is malformed or out of range.
Env envFromEnvironment();

// Joins the process group (world > 1; a no-op for world 1). Rank 0 hosts the TCPStore on
// master_port. Errors: the port in use, or a peer missing after timeout_s, name the
// address and port. Call once per process.
void init(const Env& env);
bool active();  // joined a group of world > 1
int rank();     // 0 when not active
int world();    // 1 when not active
// A TCP port on 127.0.0.1 that the kernel reports free now (for MASTER_PORT of a job on
// one machine); CheckError when no socket can be bound.
int freeLoopbackPort();

// Sum over ranks, in place. The list form flattens the tensors into one buffer per dtype
// (one collective call, not one per tensor) and copies the sums back.
void allreduceSum(at::Tensor& t);
void allreduceSum(std::vector<at::Tensor>& ts);
void allreduceMax(at::Tensor& t);  // element-wise maximum over ranks, in place
// An all-reduce (sum, in place) in flight, for overlapping communication with compute:
// wait() returns when the sums are in the tensor (which must stay alive and untouched
// until then) and throws as allreduceSum does. Every rank must start the same
// collectives in the same order. Stats count the bytes at the start and, as seconds, the
// time blocked in wait() (the communication not hidden behind compute).
class Pending {
 public:
  Pending();
  ~Pending();
  Pending(Pending&&) noexcept;
  Pending& operator=(Pending&&) noexcept;
  void wait();

 private:
  friend Pending allreduceSumAsync(const at::Tensor& t);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};
Pending allreduceSumAsync(const at::Tensor& t);  // contiguous; a no-op when not active
// Rank `root`'s values to every rank, in place (weights at start; one buffer for the list).
void broadcast(std::vector<at::Tensor>& ts, int root = 0);
// Rank `root`'s tensor (any shape, dtype, or undefined) on every rank; the others pass
// anything (its value is ignored).
at::Tensor shareFrom(const at::Tensor& t, int root);
void barrier();

// The inference commands' split of work (generate, evaluate control, populate): items
// [0, n) in batches of `batch`; batch b belongs to rank b % world, so that every rank makes
// exactly the batches one process would, with the same seeds. fn(b, first, count) runs for
// this rank's batches, in order.
template <typename F>
void forOwnedBatches(int64_t n, int64_t batch, F&& fn) {
  const int64_t r = rank(), w = world();
  for (int64_t first = 0, b = 0; first < n; first += batch, ++b)
    if (b % w == r) fn(b, first, std::min(batch, n - first));
}
// The rank that owns item j's batch.
inline int ownerOf(int64_t j, int64_t batch) {
  return static_cast<int>((j / batch) % world());
}

// Collective traffic of this process since the last reset.
struct Stats {
  int64_t calls = 0, bytes = 0;
  double seconds = 0;
};
Stats stats();
void resetStats();

// This rank's contiguous part [begin, begin + size) of `total` items (sizes differ by at
// most one; the first ranks get the larger parts).
struct Shard {
  int64_t begin = 0, size = 0, total = 0;
};
Shard shardOf(int64_t total);

// While alive, the current step works on `shard` of a global batch (not nested).
class ShardScope {
 public:
  explicit ShardScope(const Shard& shard);
  ~ShardScope();
  ShardScope(const ShardScope&) = delete;
  ShardScope& operator=(const ShardScope&) = delete;
};

// A batch-mean term computed over this rank's shard -> its value over the global batch
// (an all-reduce of one number), with gradient size/total times the local one, so that the
// gradients summed over ranks are those of the global mean. Identity outside a ShardScope
// or with one rank. Terms that are nonlinear in a batch mean (the robust KLD) must take
// the mean through this first.
at::Tensor shardMean(const at::Tensor& local_mean);
// The same without communication: local_mean * size/total (value and gradient), this
// rank's share; the shares summed over ranks are the global mean.
at::Tensor shardShare(const at::Tensor& local_mean);
// A global value (e.g. robust(shardMean(k))) as this rank's share of it: value times
// size/total, gradient unchanged (shardMean already gave it this rank's part).
at::Tensor asShare(const at::Tensor& global_value);
// Noise: this rank's rows of randn / rand of shape {total * r, sizes[1:]...}, where sizes[0]
// = shard size * r (r rows per item, item-major); plain randn / rand outside a ShardScope.
at::Tensor shardRandn(std::vector<int64_t> sizes);
at::Tensor shardRand(std::vector<int64_t> sizes);

}  // namespace gm::dist
