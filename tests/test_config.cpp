#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "core/config.h"
#include "core/config_reference.h"
#include "core/config_section.h"
#include "core/error.h"
#include "core/fs.h"
#include "test_util.h"

namespace gm {
namespace {

std::string writeConfig(const std::string& name, const std::string& text) {
  const std::string path = test::scratchDir("config_" + name) + "/demo.yaml";
  std::ofstream(path) << text;
  return path;
}

const char* kValid =
    "body:\n  model_dir: models/x\n  num_betas: 10\nnum_bodies: 3\nseed: 7\n"
    "gender: female\nspacing: 2.5\noutput: out/b.obj\n";

void expectError(const std::string& text, const std::vector<std::string>& needles) {
  const std::string path = writeConfig("bad", text);
  try {
    loadBodyDemoConfig(path);
    FAIL() << "expected a ConfigError for:\n" << text;
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    for (const auto& n : needles) EXPECT_NE(msg.find(n), std::string::npos) << msg;
  }
}

TEST(Config, ParsesValuesAndResolvesPathsRelativeToTheFile) {
  const std::string path = writeConfig("ok", kValid);
  auto c = loadBodyDemoConfig(path);
  const std::string base = path.substr(0, path.rfind('/'));
  EXPECT_EQ(c.body.model_dir, base + "/models/x");
  EXPECT_EQ(c.output, base + "/out/b.obj");
  EXPECT_EQ(c.markers, base + "/models/x/markers_ssm2_67.json");
  EXPECT_EQ(c.num_bodies, 3);
  EXPECT_EQ(c.seed, 7u);
  EXPECT_EQ(c.gender, "female");
  EXPECT_DOUBLE_EQ(c.spacing, 2.5);
  EXPECT_DOUBLE_EQ(c.betas_std, 1.0);  // default kept
  // The resolved config round-trips through YAML.
  const std::string again = writeConfig("again", toYaml(c));
  auto d = loadBodyDemoConfig(again);
  EXPECT_EQ(d.body.model_dir, c.body.model_dir);
  EXPECT_EQ(d.num_bodies, c.num_bodies);
}

TEST(Config, GammaDataEnvironmentVariable) {
  setenv("GAMMA_DATA", "/data/root", 1);
  EXPECT_EQ(resolveConfigPath("${GAMMA_DATA}/smplx", "/x/c.yaml", "k"), "/data/root/smplx");
  EXPECT_EQ(resolveConfigPath("$GAMMA_DATA/a/b", "/x/c.yaml", "k"), "/data/root/a/b");
  unsetenv("GAMMA_DATA");
  try {
    resolveConfigPath("${GAMMA_DATA}/smplx", "/x/c.yaml", "body.model_dir");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("body.model_dir"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("GAMMA_DATA"), std::string::npos);
  }
}

TEST(Config, UnknownKeysWrongTypesAndRangesAreErrors) {
  expectError(std::string(kValid) + "num_bodys: 3\n", {"unknown key 'num_bodys'"});
  expectError("body:\n  model_dir: m\n  colour: red\noutput: o.obj\n",
              {"unknown key 'body.colour'"});
  expectError("body:\n  model_dir: m\nnum_bodies: many\noutput: o.obj\n",
              {"'num_bodies'", "an integer in [1, 100]", "many"});
  expectError("body:\n  model_dir: m\nnum_bodies: 1000\noutput: o.obj\n",
              {"'num_bodies'", "[1, 100]", "1000"});
  expectError("body:\n  model_dir: m\nspacing: -1\noutput: o.obj\n", {"'spacing'", "metres"});
  expectError("body:\n  model_dir: m\ngender: robot\noutput: o.obj\n",
              {"'gender'", "one of random, male, female, neutral"});
  expectError("body:\n  model_dir: m\n  flat_hand_mean: maybe\noutput: o.obj\n",
              {"'body.flat_hand_mean'", "true or false"});
  expectError("body: [1, 2]\noutput: o.obj\n", {"'body'", "mapping"});
  expectError("output: o.obj\n", {"'body.model_dir'"});
  expectError("body:\n  model_dir: m\nbetas_std: {a: 1}\noutput: o.obj\n", {"'betas_std'"});
  expectError("body: {model_dir: m\n", {"invalid YAML"});
}

TEST(Config, MissingFileIsAnError) {
  EXPECT_THROW(loadBodyDemoConfig("/nonexistent/demo.yaml"), ConfigError);
}

}  // namespace
}  // namespace gm

namespace gm {
namespace {

// Every config the project ships must load (guards against drift between code and YAML).
TEST(Config, EveryShippedConfigLoads) {
  setenv("GAMMA_DATA", "/data", 1);
  int n = 0;
  for (const auto& e :
       std::filesystem::recursive_directory_iterator(std::string(GAMMA_SOURCE_DIR) + "/configs")) {
    if (e.path().extension() != ".yaml") continue;
    const std::string p = e.path().string(), name = e.path().filename().string();
    if (name[0] == '.') continue;  // scratch copies of scripts (scripts/ablate-ppo.sh)
    const std::string dir = e.path().parent_path().filename().string();
    SCOPED_TRACE(p);
    if (dir == "body")
      EXPECT_NO_THROW(loadBodyDemoConfig(p));
    else if (name.rfind("synth", 0) == 0)
      EXPECT_NO_THROW(loadDataSynthConfig(p));
    else if (name.rfind("prepare", 0) == 0)
      EXPECT_NO_THROW(loadDataPrepareConfig(p));
    else if (name.rfind("predictor", 0) == 0)
      EXPECT_NO_THROW(loadTrainPredictorConfig(p));
    else if (name.rfind("regressor", 0) == 0)
      EXPECT_NO_THROW(loadTrainRegressorConfig(p));
    else if (name.rfind("poseprior", 0) == 0)
      EXPECT_NO_THROW(loadTrainPosePriorConfig(p));
    else if (dir == "skeletons")
      EXPECT_NO_THROW(loadSkeletonMapConfig(p));
    else if (dir == "generate")
      EXPECT_NO_THROW(loadGenerateConfig(p));
    else if (dir == "policy")
      EXPECT_NO_THROW(loadTrainPolicyConfig(p));
    else if (dir == "populate")
      EXPECT_NO_THROW(loadPopulateConfig(p));
    else if (dir == "evaluate" && name.rfind("control", 0) == 0)
      EXPECT_NO_THROW(loadEvaluateControlConfig(p));
    else if (dir == "evaluate" && name.rfind("realism", 0) == 0)
      EXPECT_NO_THROW(loadEvaluateRealismConfig(p));
    else if (dir == "evaluate" && name.rfind("scene", 0) == 0)
      EXPECT_NO_THROW(loadEvaluateSceneConfig(p));
    else
      ADD_FAILURE() << "no loader for " << p;
    ++n;
  }
  unsetenv("GAMMA_DATA");
  EXPECT_GE(n, 18);
}

// Every generate, populate and evaluate config either names inputs that a fresh clone
// has (the shipped models, scenes, marker sets; the synthetic body that the README's
// first command writes with `gamma body synth`) or says in its first line that it needs
// the outputs of earlier commands (out/...).
TEST(Config, ShippedInferenceConfigsNameInputsAFreshCloneHasOrSaySo) {
  const std::string src = GAMMA_SOURCE_DIR;
  int checked = 0;
  for (const char* dir : {"generate", "populate", "evaluate"}) {
    for (const auto& e : std::filesystem::directory_iterator(src + "/configs/" + dir)) {
      const std::string p = e.path().string(), name = e.path().filename().string();
      if (e.path().extension() != ".yaml" || name[0] == '.') continue;  // scratch copies
      SCOPED_TRACE(p);
      std::vector<std::string> inputs;
      auto models = [&](const ModelsConfig& m) {
        for (const auto* s : {&m.predictor_1f, &m.predictor_2f, &m.regressor_male,
                              &m.regressor_female, &m.regressor_neutral, &m.pose_prior})
          inputs.push_back(*s);
      };
      std::string body_dir;
      if (std::string(dir) == "generate") {
        const GenerateConfig c = loadGenerateConfig(p);
        models(c.models);
        body_dir = c.body.model_dir;
        if (c.start.source == "dataset") inputs.push_back(c.start.dataset);
      } else if (std::string(dir) == "populate" || name.rfind("scene", 0) == 0) {
        const PopulateConfig c = std::string(dir) == "populate" ? loadPopulateConfig(p)
                                                                : loadEvaluateSceneConfig(p).base;
        models(c.models);
        inputs.push_back(c.policy);
        inputs.push_back(c.scene.mesh);
        body_dir = c.body.model_dir;
      } else if (name.rfind("realism", 0) == 0) {
        const EvaluateRealismConfig c = loadEvaluateRealismConfig(p);
        models(c.models);
        inputs.push_back(c.real_data);
        for (const auto& v : c.variants)
          inputs.insert(inputs.end(), {v.predictor_1f, v.predictor_2f});
        body_dir = c.body.model_dir;
      } else if (name.rfind("control", 0) == 0) {
        const EvaluateControlConfig c = loadEvaluateControlConfig(p);
        models(c.models);
        for (const auto& r : c.rows)
          inputs.insert(inputs.end(), {r.policy, r.predictor_1f, r.predictor_2f});
        body_dir = c.body.model_dir;
      } else {
        ADD_FAILURE() << "unknown kind of config";
        continue;
      }
      std::ifstream f(p);
      std::string first;
      std::getline(f, first);
      const bool says = first.rfind("# Needs outputs of earlier commands", 0) == 0;
      bool needs = false;
      EXPECT_TRUE(body_dir == src + "/models/synthetic" || std::filesystem::exists(body_dir))
          << body_dir;
      for (const auto& in : inputs) {
        if (in.empty()) continue;
        if (in.rfind(src + "/out/", 0) == 0) {
          needs = true;
          EXPECT_TRUE(says) << in << " is a training output, but the first line does not say so";
        } else {
          EXPECT_TRUE(std::filesystem::exists(in)) << in << " is not in the source tree";
        }
      }
      if (!needs) {
        EXPECT_FALSE(says) << "says it needs outputs but names none";
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, 9);
}

}  // namespace
}  // namespace gm

namespace gm {
namespace {

TEST(ConfigReference, DocsConfigsMdIsInSyncWithTheLoaders) {
  const std::string md = configReferenceMarkdown(std::string(GAMMA_SOURCE_DIR) + "/configs");
  // Entries come from the reader calls: type, range and unit as the errors give them, and
  // the struct defaults (not the example file's values).
  EXPECT_NE(md.find("| `optim.batch_size` | an integer in [1, 65536] (windows) |"),
            std::string::npos);
  EXPECT_NE(md.find("| `avoid.min_separation` | a number in "), std::string::npos);
  EXPECT_NE(md.find("| `search.contact_markers` | one of all, feet | all |"), std::string::npos);
  EXPECT_NE(md.find("| `variants` | a list of {name, avoid, search, lookahead, goal_thresh}"),
            std::string::npos);
  EXPECT_EQ(md.find("variants[0]"), std::string::npos);
  EXPECT_EQ(config_detail::fieldRecorder(), nullptr);  // reference mode is off again
  const std::string path = std::string(GAMMA_SOURCE_DIR) + "/docs/configs.md";
  EXPECT_EQ(md, readTextFile(path))
      << "docs/configs.md is out of date: run build/gamma config reference > docs/configs.md";
}

}  // namespace
}  // namespace gm
