#include "train/grad_reducer.h"

#include <ATen/ATen.h>
#include <torch/csrc/autograd/utils/lambda_post_hook.h>
#include <torch/csrc/autograd/variable.h>
#include <torch/nn/module.h>

#include <algorithm>
#include <cstdlib>

#include "core/dist.h"
#include "core/error.h"

namespace gm {

struct GradientReducer::State {
  at::Tensor flat;  // every gradient, then the values
  struct Bucket {
    int64_t begin = 0, size = 0;
    int expected = 0, pending = 0;
  };
  std::vector<Bucket> buckets;
  std::vector<int> bucket_of;  // per parameter
  std::vector<bool> ready;     // per parameter, this step
  std::vector<dist::Pending> started;
  std::vector<std::shared_ptr<torch::autograd::Node>> accumulators;  // keep the hooks alive
  int64_t values_at = 0, values = 0;
  size_t next = 0;  // first bucket not started
  bool armed = false;
  int64_t early = 0;  // buckets started during the last backward

  void start(size_t b) {
    started.push_back(dist::allreduceSumAsync(flat.narrow(0, buckets[b].begin, buckets[b].size)));
  }
  void onReady(size_t param) {
    if (!armed || ready[param]) return;
    ready[param] = true;
    --buckets[bucket_of[param]].pending;
    while (next < buckets.size() && buckets[next].pending == 0) start(next++);
  }
};

int64_t GradientReducer::bucketBytes() {
  const char* v = std::getenv("GAMMA_DIST_BUCKET_KB");
  if (!v || !*v) return 4 << 20;
  char* end = nullptr;
  const long kb = std::strtol(v, &end, 10);
  if (*end != '\0' || kb < 1 || kb > (1 << 20))
    throw ConfigError(std::string("environment variable GAMMA_DIST_BUCKET_KB='") + v +
                      "': expected an integer in [1, 1048576] (KiB per all-reduce bucket)");
  return static_cast<int64_t>(kb) << 10;
}

GradientReducer::GradientReducer(torch::nn::Module& m, int64_t values, int64_t bucket_bytes)
    : s_(std::make_shared<State>()) {
  std::vector<at::Tensor> params;
  for (auto& p : m.parameters())
    if (p.requires_grad()) params.push_back(p);
  GAMMA_CHECK(!params.empty(), "GradientReducer: the module has no trainable parameters");
  std::reverse(params.begin(), params.end());
  const auto type = params.front().scalar_type();
  int64_t total = 0;
  for (auto& p : params) {
    GAMMA_CHECK(p.scalar_type() == type, "GradientReducer: parameters of one dtype expected");
    total += p.numel();
  }
  State& s = *s_;
  s.values_at = total;
  s.values = values;
  s.flat = at::zeros({total + values}, params.front().options().requires_grad(false));
  if (bucket_bytes <= 0) bucket_bytes = bucketBytes();
  const int64_t cap = std::max<int64_t>(1, bucket_bytes / s.flat.element_size());
  int64_t off = 0;
  for (size_t i = 0; i < params.size(); ++i) {
    at::Tensor& p = params[i];
    if (s.buckets.empty() || s.buckets.back().size + p.numel() > cap) {
      if (s.buckets.empty() || s.buckets.back().size > 0) s.buckets.push_back({off, 0, 0, 0});
    }
    s.buckets.back().size += p.numel();
    s.buckets.back().expected++;
    s.bucket_of.push_back(static_cast<int>(s.buckets.size() - 1));
    // The gradient shares the buffer's storage without being an autograd view (so that
    // optimizers may detach_() and zero_() it as any gradient); backward accumulates
    // into it in place.
    at::Tensor g = at::empty({0}, s.flat.options());
    g.set_(s.flat.storage(), s.flat.storage_offset() + off, p.sizes(), p.strides());
    p.mutable_grad() = g;
    off += p.numel();
    auto acc = torch::autograd::impl::grad_accumulator(p);
    std::weak_ptr<State> weak = s_;
    acc->add_post_hook(std::make_unique<torch::autograd::utils::LambdaPostHook>(
        [weak, i](const torch::autograd::variable_list& out,
                  const torch::autograd::variable_list&) {
          if (auto st = weak.lock()) st->onReady(i);
          return out;
        }));
    s.accumulators.push_back(acc);
  }
  s.buckets.back().size += values;  // the values travel last
  s.ready.assign(params.size(), false);
}

GradientReducer::~GradientReducer() = default;

int64_t GradientReducer::numBuckets() const {
  return static_cast<int64_t>(s_->buckets.size());
}

int64_t GradientReducer::startedDuringBackward() const {
  return s_->early;
}

void GradientReducer::begin(const std::vector<std::pair<std::string, double>>& values) {
  State& s = *s_;
  GAMMA_CHECK(static_cast<int64_t>(values.size()) <= s.values, "GradientReducer: ", values.size(),
              " values, room for ", s.values);
  s.flat.zero_();
  auto v = s.flat.narrow(0, s.values_at, s.values);
  for (size_t k = 0; k < values.size(); ++k) v[static_cast<int64_t>(k)] = values[k].second;
  for (auto& b : s.buckets) b.pending = b.expected;
  std::fill(s.ready.begin(), s.ready.end(), false);
  s.started.clear();
  s.next = 0;
  s.armed = true;
}

void GradientReducer::finish(std::vector<std::pair<std::string, double>>* values) {
  State& s = *s_;
  GAMMA_CHECK(s.armed, "GradientReducer::finish without begin");
  s.armed = false;
  s.early = static_cast<int64_t>(s.next);
  while (s.next < s.buckets.size()) s.start(s.next++);  // buckets with unused parameters
  for (auto& p : s.started) p.wait();
  s.started.clear();
  if (values) {
    auto v = s.flat.narrow(0, s.values_at, s.values).to(at::kDouble);
    for (size_t k = 0; k < values->size(); ++k)
      (*values)[k].second = v[static_cast<int64_t>(k)].item<double>();
  }
}

}  // namespace gm
