#include "core/runtime.h"

#include <dlfcn.h>
#include <malloc.h>

namespace gm {

std::string blasCoreName() {
  // Looked up, not linked: LibTorch brings OpenBLAS in (Debian), another build may not.
  auto corename = reinterpret_cast<char* (*)()>(dlsym(RTLD_DEFAULT, "openblas_get_corename"));
  const char* n = corename ? corename() : nullptr;
  return n ? n : "";
}

void setBlasThreads(int threads) {
  auto set = reinterpret_cast<void (*)(int)>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  if (set) set(threads);
}

void keepFreedMemory() {
  mallopt(M_MMAP_THRESHOLD, 256 << 20);  // larger blocks still come from mmap
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

}  // namespace gm
