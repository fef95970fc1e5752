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

namespace gm {
namespace {

TEST(Cli, DataSynthPrepareInspect) {
  const std::string dir = test::scratchDir("cli_data");
  std::string out;
  std::ofstream(dir + "/synth.yaml") << "body:\n  model_dir: " << test::smallBodyDir()
                                     << "\noutput_dir: amass\nsubsets:\n  S1: 2\n  S2: 1\n"
                                        "duration: 4\nfps: 60\nseed: 9\n";
  ASSERT_EQ(test::runCommand(kCli + " data synth --config " + dir + "/synth.yaml", &out), 0) << out;
  EXPECT_NE(out.find("stance-foot marker speed"), std::string::npos) << out;
  EXPECT_TRUE(std::filesystem::exists(dir + "/amass/S1/seq_00001.npz"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/amass/synth_report.json"));
  std::ofstream(dir + "/prep.yaml") << "body:\n  model_dir: " << test::smallBodyDir()
                                    << "\ninput_dir: amass\noutput_dir: prepared\n"
                                       "splits:\n  train: [S1]\n  test: [S2]\n";
  ASSERT_EQ(test::runCommand(kCli + " data prepare --config " + dir + "/prep.yaml", &out), 0)
      << out;
  // 4 s at 60 fps -> 161 frames at 40 fps -> 16 primitives per sequence.
  EXPECT_NE(out.find("train: 2 sequences, 322 frames, 32 primitives, 2 clips"), std::string::npos)
      << out;
  ASSERT_EQ(test::runCommand(kCli + " data inspect " + dir + "/prepared/test.h5", &out), 0) << out;
  EXPECT_NE(out.find("primitives: 16 windows"), std::string::npos) << out;
  EXPECT_NE(test::runCommand(kCli + " data inspect " + dir + "/synth.yaml", &out), 0);
  EXPECT_NE(out.find("synth.yaml"), std::string::npos) << out;
}

}  // namespace
}  // namespace gm

namespace gm {
namespace {

TEST(Cli, ImportBvhChecksItsArguments) {
  std::string out;
  EXPECT_NE(
      test::runCommand(kCli + " data import-bvh --body " + test::smallBodyDir() + " x.bvh", &out),
      0);
  EXPECT_NE(out.find("--out"), std::string::npos) << out;
  EXPECT_NE(test::runCommand(kCli + " data import-bvh --body " + test::smallBodyDir() +
                                 " --out /tmp/gamma_cli_bvh --skeleton nosuch /nonexistent.bvh",
                             &out),
            0);
  EXPECT_NE(out.find("nosuch"), std::string::npos) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
}

}  // namespace
}  // namespace gm
