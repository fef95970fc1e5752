#pragma once
// The fuzz targets: one per format gamma reads from outside, each calling the project's own
// entry point for that format exactly as the commands do (by path: the input is written to
// a scratch file first). libFuzzer drives them in the -DGAMMA_FUZZ=ON build
// (tests/fuzz/fuzz_main.cpp); the default build's test_fuzz_corpus.cpp replays the
// committed corpus (tests/fuzz/corpus/TARGET/) through the same functions.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace gm::fuzz {

struct Target {
  const char* name;  // also the corpus folder and the fuzzer binary's suffix
  const char* ext;   // the scratch file's extension (some loaders dispatch on it)
  void (*run)(const std::string& file);
};

const std::vector<Target>& targets();
const Target* findTarget(const std::string& name);  // nullptr when unknown

// How one input ended: accepted, refused with one of the project's own errors (IoError,
// ConfigError, CheckError: a correct answer to bad input), or anything else (a finding:
// an exception of another type escaped, so the user would not get a clear error).
struct Outcome {
  enum Kind { Accepted, Refused, Escaped } kind = Accepted;
  std::string message;
};
Outcome runInput(const Target& t, const uint8_t* data, size_t size);

}  // namespace gm::fuzz
