// Process-wide settings of the runtime under LibTorch: OpenBLAS and glibc malloc.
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

// Keep freed tensor memory in the heap: glibc's default hands blocks over its (adaptive)
// mmap threshold back to the kernel and faults them in afresh on the next allocation,
// and those page-table changes make threads wait for each other (synthesis workers
// would gain nothing from a second thread). Call it first in main.
void keepFreedMemory();

}  // namespace gm
