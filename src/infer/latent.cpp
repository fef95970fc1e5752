#include "infer/latent.h"

#include <ATen/CPUGeneratorImpl.h>
#include <ATen/ops/arange.h>
#include <ATen/ops/randn.h>
#include <ATen/ops/where.h>

#include <algorithm>
#include <cmath>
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

MixedLatent::MixedLatent(LatentSource& a, LatentSource& b, double share)
    : a_(a), b_(b), share_(share) {}

at::Tensor MixedLatent::sample(const LatentRequest& r) {
  auto za = a_.sample(r);
  auto zb = b_.sample(r);
  const int64_t k = std::max<int64_t>(1, r.repeat), n = za.size(0);
  const auto nb = static_cast<int64_t>(std::lround(share_ * static_cast<double>(k)));
  if (nb <= 0) return za;
  if (nb >= k) return zb;
  // Row i is from b when its place in its run is at least k - nb.
  auto place = at::arange(n, at::TensorOptions().dtype(at::kLong)).remainder(k);
  return at::where(place.ge(k - nb).unsqueeze(1), zb, za);
}

}  // namespace gm
