#include "core/contact.h"

#include <ATen/ATen.h>

#include "core/error.h"

namespace gm {

at::Tensor contactScore(const at::Tensor& w, double floor, const ContactOptions& o) {
  GAMMA_CHECK(w.dim() == 4 && w.size(1) >= 3 && w.size(3) == 3,
              "contactScore: expected windows [P,F>=3,K,3], got ", w.sizes());
  const int64_t P = w.size(0), F = w.size(1);
  // The height of the lowest marker (paper Eq. 11; the search cost and the official
  // contact terms use the same |min z|): a body sunk into the floor scores below 1.
  auto h = (w.select(-1, 2).reshape({P, -1}).amin(1) - floor).abs();
  auto v = (w.narrow(1, 2, F - 2) - w.narrow(1, 0, F - 2)).norm(2, -1) * (o.fps / 2);
  auto vmin = v.reshape({P, -1}).amin(1);
  return at::exp(-(h - o.height).clamp_min(0)) * at::exp(-(vmin - o.speed).clamp_min(0));
}

}  // namespace gm
