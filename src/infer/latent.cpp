#include "infer/latent.h"

#include <ATen/CPUGeneratorImpl.h>
#include <ATen/ops/randn.h>

namespace gm {

GaussianLatent::GaussianLatent(uint64_t seed)
    : gen_(at::make_generator<at::CPUGeneratorImpl>(seed)) {}

at::Tensor GaussianLatent::sample(const LatentRequest& r) {
  return at::randn({r.seed.size(0), r.z_dim}, gen_, r.seed.options());
}

}  // namespace gm
