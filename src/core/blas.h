// Which BLAS kernels this process multiplies with (OpenBLAS, through LibTorch).
#pragma once

#include <string>

namespace gm {

// OpenBLAS's name of the kernel set it chose when it loaded ("Haswell", "SkylakeX", ...;
// set by OPENBLAS_CORETYPE where that is given), "" without OpenBLAS. Benchmarks report
// it: the kernel set alone changes the matrix-product rates (docs/benchmarks.md).
std::string blasCoreName();

// Sets OpenBLAS's own thread count (no-op without OpenBLAS): 1 where the caller runs its
// own threads side by side, whose products would otherwise contend for one pool.
void setBlasThreads(int threads);

}  // namespace gm
