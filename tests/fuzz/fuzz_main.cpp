// libFuzzer entry point. The environment variable GAMMA_FUZZ_TARGET names the format
// (targets.cpp); an exception that is not one of the project's errors aborts, so libFuzzer
// keeps the input as a crash.
//   GAMMA_FUZZ_TARGET=bvh build-fuzz/gamma_fuzz -max_total_time=600 out/fuzz/bvh
//   tests/fuzz/corpus/bvh
#include <cstdio>
#include <cstdlib>
#include <string>

#include "targets.h"

namespace {
const gm::fuzz::Target* target = nullptr;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* name = std::getenv("GAMMA_FUZZ_TARGET");
  target = name ? gm::fuzz::findTarget(name) : nullptr;
  if (!target) {
    std::string known;
    for (const auto& t : gm::fuzz::targets()) known += std::string(" ") + t.name;
    std::fprintf(stderr, "gamma_fuzz: set GAMMA_FUZZ_TARGET to one of:%s (got %s)\n", known.c_str(),
                 name ? name : "nothing");
    std::exit(2);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const gm::fuzz::Outcome o = gm::fuzz::runInput(*target, data, size);
  if (o.kind == gm::fuzz::Outcome::Escaped) {
    std::fprintf(stderr, "gamma_fuzz %s: escaped: %s\n", target->name, o.message.c_str());
    std::abort();
  }
  return 0;
}
