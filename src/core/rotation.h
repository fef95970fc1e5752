#pragma once
// Batched, differentiable rotation utilities on ATen tensors. Leading dimensions
// are arbitrary; the last one (or two) hold the rotation. Quaternions are (w, x, y, z).
// All functions are smooth at the identity, so double-precision gradient checks pass.
#include <ATen/core/Tensor.h>

namespace gm::rot {

at::Tensor aaToMatrix(const at::Tensor& aa);   // [...,3]   -> [...,3,3] (Rodrigues)
at::Tensor matrixToAa(const at::Tensor& R);    // [...,3,3] -> [...,3], angle in [0, pi]
at::Tensor matrixToQuat(const at::Tensor& R);  // [...,3,3] -> [...,4], w >= 0
at::Tensor quatToMatrix(const at::Tensor& q);  // [...,4]   -> [...,3,3] (q need not be unit)
at::Tensor aaToQuat(const at::Tensor& aa);     // [...,3]   -> [...,4]
at::Tensor quatToAa(const at::Tensor& q);      // [...,4]   -> [...,3]
at::Tensor quatMul(const at::Tensor& a, const at::Tensor& b);  // Hamilton product
// The 6D representation of Zhou et al.: the first two columns of R, read as a 3x2
// matrix in row-major order (as GAMMA's regressor does); back via Gram-Schmidt.
at::Tensor matrixToCont6d(const at::Tensor& R);  // [...,3,3] -> [...,6]
at::Tensor cont6dToMatrix(const at::Tensor& x);  // [...,6]   -> [...,3,3]
// Spherical interpolation along the shorter arc; t broadcasts against q0[..., :1].
at::Tensor slerp(const at::Tensor& q0, const at::Tensor& q1, const at::Tensor& t);

}  // namespace gm::rot
