#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "test_util.h"

namespace gm {
namespace {

const std::string kCli = GAMMA_CLI_PATH;

TEST(Cli, HelpListsCommands) {
  std::string out;
  EXPECT_EQ(test::runCommand(kCli + " --help", &out), 0);
  EXPECT_NE(out.find("body synth"), std::string::npos);
  EXPECT_NE(out.find("body demo"), std::string::npos);
  EXPECT_EQ(test::runCommand(kCli + " body synth --help", &out), 0);
  EXPECT_NE(out.find("--vertices"), std::string::npos);
}

TEST(Cli, UserErrorsExitNonZeroWithOneLine) {
  std::string out;
  EXPECT_NE(test::runCommand(kCli + " frobnicate", &out), 0);
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  EXPECT_NE(test::runCommand(kCli + " body synth", &out), 0);
  EXPECT_NE(out.find("--out"), std::string::npos);
  EXPECT_NE(test::runCommand(kCli + " body demo --config /nonexistent.yaml", &out), 0);
  EXPECT_NE(out.find("/nonexistent.yaml"), std::string::npos);
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  EXPECT_NE(test::runCommand(kCli + " body synth --out /tmp/x --vertices abc", &out), 0);
}

TEST(Cli, SynthThenDemoWritesBodies) {
  const std::string dir = test::scratchDir("cli_demo");
  std::string out;
  ASSERT_EQ(test::runCommand(kCli + " body synth --out " + dir + "/model --vertices 900", &out), 0)
      << out;
  std::ofstream(dir + "/demo.yaml") << "body:\n  model_dir: model\nnum_bodies: 3\nseed: 2\n"
                                       "output: out/bodies.obj\n";
  ASSERT_EQ(test::runCommand(kCli + " body demo --config " + dir + "/demo.yaml", &out), 0) << out;
  EXPECT_NE(out.find("body 2:"), std::string::npos) << out;
  std::ifstream obj(dir + "/out/bodies.obj");
  std::string line;
  int objects = 0, faces = 0;
  while (std::getline(obj, line)) {
    objects += line.rfind("o ", 0) == 0;
    faces += line.rfind("f ", 0) == 0;
  }
  EXPECT_EQ(objects, 3);
  EXPECT_GT(faces, 3 * 1000);
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/bodies_markers.obj"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/bodies.config.yaml"));
  // No temporary files are left behind.
  for (const auto& e : std::filesystem::directory_iterator(dir + "/out"))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos);
  // Missing model folder: a clear message naming the file.
  std::ofstream(dir + "/bad.yaml") << "body:\n  model_dir: nowhere\noutput: o.obj\n";
  EXPECT_NE(test::runCommand(kCli + " body demo --config " + dir + "/bad.yaml", &out), 0);
  EXPECT_NE(out.find("SMPLX_"), std::string::npos) << out;
}

}  // namespace
}  // namespace gm
