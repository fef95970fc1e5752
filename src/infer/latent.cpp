#include "infer/latent.h"

#include <ATen/CPUGeneratorImpl.h>
#include <ATen/ops/randn.h>

#include <vector>

namespace gm {

GaussianLatent::GaussianLatent(uint64_t seed, double std)
    : gen_(at::make_generator<at::CPUGeneratorImpl>(seed)), std_(std) {}

at::Tensor firstOfRuns(const at::Tensor& a, int64_t k) {
  if (k == 1) return a;
  std::vector<int64_t> shape{a.size(0) / k, k};
  shape.insert(shape.end(), a.sizes().begin() + 1, a.sizes().end());
  return a.reshape(shape).select(1, 0);
}

at::Tensor GaussianLatent::sample(const LatentRequest& r) {
  auto z = at::randn({r.seed.size(0), r.z_dim}, gen_, r.seed.options());
  return std_ == 1.0 ? z : z.mul(std_);
}

}  // namespace gm
