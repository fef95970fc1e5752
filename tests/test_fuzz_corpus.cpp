// Replays the fuzz corpus (tests/fuzz/corpus/TARGET/) through the fuzz targets in the
// default build, so that CI catches a parser regression without clang or libFuzzer: every
// seed (seed-*, written by tests/fuzz/make-seeds.sh) is a valid input and is accepted,
// every other input (one that once crashed, hung or leaked a foreign exception) ends in
// one of the project's own errors or is accepted; nothing else escapes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include "fuzz/targets.h"

namespace gm {
namespace {

namespace fs = std::filesystem;

std::vector<uint8_t> bytesOf(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
}

TEST(FuzzCorpus, EveryTargetHasSeedsAndEveryFolderATarget) {
  const fs::path root = fs::path(GAMMA_SOURCE_DIR) / "tests/fuzz/corpus";
  std::set<std::string> folders;
  for (const auto& e : fs::directory_iterator(root)) folders.insert(e.path().filename().string());
  for (const auto& t : fuzz::targets()) {
    EXPECT_TRUE(folders.count(t.name)) << "no corpus for target " << t.name;
    folders.erase(t.name);
  }
  EXPECT_TRUE(folders.empty()) << "corpus folder without a target: " << *folders.begin();
}

TEST(FuzzCorpus, SeedsAreAcceptedAndNoInputEscapesTheProjectsErrors) {
  const fs::path root = fs::path(GAMMA_SOURCE_DIR) / "tests/fuzz/corpus";
  for (const auto& t : fuzz::targets()) {
    int seeds = 0;
    for (const auto& e : fs::directory_iterator(root / t.name)) {
      const auto bytes = bytesOf(e.path());
      const fuzz::Outcome o = fuzz::runInput(t, bytes.data(), bytes.size());
      const std::string name = e.path().filename().string();
      if (name.rfind("seed-", 0) == 0) {
        ++seeds;
        EXPECT_EQ(o.kind, fuzz::Outcome::Accepted) << t.name << "/" << name << ": " << o.message;
      } else {
        EXPECT_NE(o.kind, fuzz::Outcome::Escaped) << t.name << "/" << name << ": " << o.message;
      }
    }
    EXPECT_GT(seeds, 0) << t.name;
  }
}

}  // namespace
}  // namespace gm
