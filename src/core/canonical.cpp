#include "core/canonical.h"

#include <ATen/ATen.h>

#include "core/error.h"
#include "core/layout.h"
#include "core/rotation.h"

namespace gm {

RigidTransform RigidTransform::identity(int64_t batch, const at::TensorOptions& opts) {
  return {at::eye(3, opts).expand({batch, 3, 3}).clone(), at::zeros({batch, 1, 3}, opts)};
}

at::Tensor RigidTransform::toWorld(const at::Tensor& local) const {
  return at::matmul(local, R.transpose(1, 2)) + t;
}

at::Tensor RigidTransform::toLocal(const at::Tensor& world) const {
  return at::matmul(world - t, R);
}

RigidTransform RigidTransform::compose(const RigidTransform& c) const {
  return {at::matmul(R, c.R), at::matmul(c.t, R.transpose(1, 2)) + t};
}

RigidTransform RigidTransform::inverse() const {
  auto Rt = R.transpose(1, 2).contiguous();
  return {Rt, -at::matmul(t, R)};
}

RigidTransform canonicalFrame(const at::Tensor& joints) {
  GAMMA_CHECK(joints.dim() == 3 && joints.size(1) >= 3 && joints.size(2) == 3,
              "canonicalFrame: expected joints [B,J>=3,3], got ", joints.sizes());
  auto x = joints.select(1, 2) - joints.select(1, 1);  // left hip -> right hip
  x = at::stack({x.select(1, 0), x.select(1, 1), at::zeros_like(x.select(1, 0))}, -1);
  x = x / x.norm(2, -1, true).clamp_min(1e-9);
  auto z = at::zeros_like(x);
  z.select(1, 2).fill_(1.0);
  auto y = at::cross(z, x, -1);
  y = y / y.norm(2, -1, true);
  return {at::stack({x, y, z}, -1), joints.narrow(1, 0, 1).clone()};
}

at::Tensor reexpressParams(const at::Tensor& p, const RigidTransform& f,
                           const at::Tensor& pelvis_offset) {
  GAMMA_CHECK(p.size(-1) == kBodyParams, "reexpressParams: expected 93 numbers per frame, got ",
              p.size(-1));
  const int64_t B = p.size(0);
  auto flat = p.reshape({B, -1, kBodyParams});
  auto transl = flat.narrow(-1, 0, 3);
  auto orient = flat.narrow(-1, 3, 3);
  auto rest = flat.narrow(-1, 6, 87);
  auto d = pelvis_offset.reshape({B, 1, 3});
  auto Rt = f.R.transpose(1, 2);  // [B,3,3]
  auto new_transl = at::matmul(transl + d - f.t, f.R) - d;
  auto Rg = rot::aaToMatrix(orient);  // [B,F,3,3]
  auto new_R = at::matmul(Rt.unsqueeze(1), Rg);
  auto new_orient = rot::matrixToAa(new_R);
  return at::cat({new_transl, new_orient, rest}, -1).reshape(p.sizes());
}

}  // namespace gm
