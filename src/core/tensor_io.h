#pragma once
// Conversions between NpyArray (plain bytes) and ATen tensors.
#include <ATen/core/Tensor.h>

#include "core/npy.h"

namespace gm {

// Numeric arrays only; the result has dtype `type` (a copy, C-contiguous).
at::Tensor npyToTensor(const NpyArray& a, at::ScalarType type);
// float32/float64/int32/int64/uint8/bool tensors; written in the tensor's dtype.
NpyArray tensorToNpy(const at::Tensor& t);

}  // namespace gm
