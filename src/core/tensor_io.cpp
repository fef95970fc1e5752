#include "core/tensor_io.h"

#include <ATen/ATen.h>

#include <cstring>

#include "core/error.h"

namespace gm {

at::Tensor npyToTensor(const NpyArray& a, at::ScalarType type) {
  at::ScalarType src;
  switch (a.dtype) {
    case DType::Float32:
      src = at::kFloat;
      break;
    case DType::Float64:
      src = at::kDouble;
      break;
    case DType::Int32:
      src = at::kInt;
      break;
    case DType::Int64:
      src = at::kLong;
      break;
    case DType::UInt8:
      src = at::kByte;
      break;
    case DType::Bool:
      src = at::kBool;
      break;
    default:
      throw CheckError(std::string("cannot make a tensor from a ") + dtypeName(a.dtype) + " array");
  }
  auto t = at::empty(a.shape, at::TensorOptions().dtype(src));
  if (!a.data.empty()) std::memcpy(t.data_ptr(), a.data.data(), a.data.size());
  return t.to(type);
}

NpyArray tensorToNpy(const at::Tensor& tin) {
  auto t = tin.detach().cpu().contiguous();
  NpyArray a;
  switch (t.scalar_type()) {
    case at::kFloat:
      a.dtype = DType::Float32;
      break;
    case at::kDouble:
      a.dtype = DType::Float64;
      break;
    case at::kInt:
      a.dtype = DType::Int32;
      break;
    case at::kLong:
      a.dtype = DType::Int64;
      break;
    case at::kByte:
      a.dtype = DType::UInt8;
      break;
    case at::kBool:
      a.dtype = DType::Bool;
      break;
    case at::kHalf:
      t = t.to(at::kFloat);
      a.dtype = DType::Float32;
      break;
    default:
      throw CheckError("tensorToNpy: unsupported tensor dtype");
  }
  a.shape = t.sizes().vec();
  a.itemsize = t.element_size();
  a.data.resize(t.numel() * a.itemsize);
  if (!a.data.empty()) std::memcpy(a.data.data(), t.data_ptr(), a.data.size());
  return a;
}

}  // namespace gm
