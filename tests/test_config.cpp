#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "body/body_config.h"
#include "cli/config_reference.h"
#include "cli/registry.h"
#include "core/config.h"
#include "core/config_section.h"
#include "core/error.h"
#include "core/fs.h"
#include "infer/infer_config.h"
#include "rl/rl_config.h"
#include "scene/scene_config.h"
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

// The command records (cli/registry.h): unique names, a run function each, every config
// command's example shipped and its own, and each command name written once in src/ (in
// its record in the application layer, src/cli, and nowhere in core; the dispatcher,
// --help, the reference and the WORLD_SIZE check read it).
TEST(Registry, OneRecordPerCommandAndNamesWrittenOnce) {
  std::set<std::string> names;
  int with_config = 0, parallel = 0;
  for (const auto& c : cli::commands()) {
    SCOPED_TRACE(c.name);
    EXPECT_TRUE(names.insert(c.name).second);
    EXPECT_NE(c.run, nullptr);
    EXPECT_FALSE(c.help.empty());
    parallel += c.data_parallel;
    if (!c.config) continue;
    ++with_config;
    const std::string example = std::string(GAMMA_SOURCE_DIR) + "/configs/" + c.config->example;
    EXPECT_EQ(guessConfigCommand(example), c.name);
    EXPECT_NO_THROW(resolveConfigYaml(c.name, example));
  }
  EXPECT_EQ(names.size(), 23u);
  EXPECT_EQ(with_config, 13);
  EXPECT_EQ(parallel,
            8);  // the four trainers, generate, evaluate control, populate, evaluate scene
  EXPECT_EQ(cli::findCommand("populate")->name, "populate");
  EXPECT_EQ(cli::findCommand("train everything"), nullptr);
  // Each name as a string literal: once in src/cli and src/core.
  std::string all;
  for (const char* dir : {"/src/cli", "/src/core"})
    for (const auto& e : std::filesystem::directory_iterator(std::string(GAMMA_SOURCE_DIR) + dir))
      all += readTextFile(e.path().string());
  for (const auto& n : names) {
    size_t count = 0;
    for (size_t i = 0; (i = all.find("\"" + n + "\"", i)) != std::string::npos; ++i) ++count;
    EXPECT_EQ(count, 1u) << "\"" << n << "\" in src/cli and src/core";
  }
}

// Every config the project ships must load (guards against drift between code and YAML),
// and its resolved config, as runs write it, reads back to the same text: emission and
// reading are the same field descriptions.
TEST(Config, EveryShippedConfigLoadsAndItsResolvedCopyReadsBackTheSame) {
  setenv("GAMMA_DATA", "/data", 1);
  const std::string scratch = test::scratchDir("config_resolved");
  int n = 0;
  for (const auto& e :
       std::filesystem::recursive_directory_iterator(std::string(GAMMA_SOURCE_DIR) + "/configs")) {
    if (e.path().extension() != ".yaml") continue;
    const std::string p = e.path().string(), name = e.path().filename().string();
    if (name[0] == '.') continue;  // scratch copies of scripts (scripts/ablate-ppo.sh)
    SCOPED_TRACE(p);
    const std::string command = guessConfigCommand(p);
    if (command.empty()) {
      ADD_FAILURE() << "no loader for " << p;
      continue;
    }
    std::string resolved;
    ASSERT_NO_THROW(resolved = resolveConfigYaml(command, p));
    const std::string copy = scratch + "/" + std::to_string(n) + "_" + name;
    std::ofstream(copy) << resolved;
    EXPECT_EQ(resolveConfigYaml(command, copy), resolved);
    ++n;
  }
  unsetenv("GAMMA_DATA");
  EXPECT_GE(n, 18);
  EXPECT_EQ(guessConfigCommand("configs/train/predictor_2f_real.yaml"), "train predictor");
  EXPECT_EQ(guessConfigCommand("configs/evaluate/scene_apartment.yaml"), "evaluate scene");
  EXPECT_EQ(guessConfigCommand("/tmp/my.yaml"), "");
  EXPECT_THROW(resolveConfigYaml("train everything", "x.yaml"), ConfigError);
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
        if (std::string(dir) != "populate")
          for (const auto& sc : loadEvaluateSceneConfig(p).scenes) inputs.push_back(sc);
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
  // Entries come from the reader calls: meaning, type, range and unit as the errors give
  // them, and the struct defaults (not the example file's values).
  EXPECT_NE(md.find("| `optim.batch_size` | training windows per step | an integer in [1, 65536] "
                    "(windows) |"),
            std::string::npos);
  EXPECT_NE(md.find("| `avoid.min_separation` | pelvis distance kept between bodies (0: off) | "
                    "a number in "),
            std::string::npos);
  EXPECT_NE(md.find("| one of all, feet | all |"), std::string::npos);
  EXPECT_NE(md.find("| a list of variants, each {name, avoid, crowd, search, goal_thresh, "
                    "stop_speed, policy, fast_policy, fast_share} |"),
            std::string::npos);
  EXPECT_NE(md.find("| `variants[].name` | variant label; names its folder |"), std::string::npos);
  EXPECT_EQ(md.find("variants[].search."), std::string::npos);  // sections listed once above
  // Every field has a meaning: the second cell of every table row is filled in.
  std::istringstream lines(md);
  int rows = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("| `", 0) != 0) continue;
    ++rows;
    const size_t a = line.find(" | "), b = line.find(" | ", a + 3);
    EXPECT_NE(line.substr(a + 3, b - a - 3), "(none)") << line;
  }
  EXPECT_GT(rows, 200);
  EXPECT_EQ(md.find("variants[0]"), std::string::npos);
  EXPECT_EQ(config_detail::fieldRecorder(), nullptr);  // reference mode is off again
  const std::string path = std::string(GAMMA_SOURCE_DIR) + "/docs/configs.md";
  EXPECT_EQ(md, readTextFile(path))
      << "docs/configs.md is out of date: run build/gamma config reference > docs/configs.md";
}

}  // namespace
}  // namespace gm

namespace gm {
namespace {

using config_detail::EmitState;
using config_detail::ItemStyle;
using config_detail::Section;

struct Toy {
  int n = 3;
  double x = 0.5;
  std::string name = "a";
  struct Item {
    std::string label;
    double w = 1;
  };
  std::vector<Item> items;
};

void describeToy(Section& s, Toy& t) {
  s.number("n", t.n, 0, 10, "count", "how many");
  Section sub = s.sub("inner");
  sub.number("x", t.x, 0, 1, "m", "a length");
  sub.finish();
  s.string("name", t.name, "a label");
  s.items("items", t.items, Toy::Item{}, ItemStyle{true, false}, "a list", "things",
          [](Section& i, Toy::Item& it) {
            i.string("label", it.label, "item label");
            i.number("w", it.w, 0, 5, "", "weight");
            i.finish();
          });
  s.finish();
  s.require(t.n != 7, "n", "not 7");  // checks are skipped when writing
}

TEST(ConfigSection, TheSameDescriptionReadsAndEmits) {
  Toy t;
  t.n = 7;
  t.items = {{"p", 2}, {"q", 0.25}};
  const std::string yaml = config_detail::emitYaml(t, describeToy);
  EXPECT_EQ(yaml,
            "n: 7\ninner:\n  x: 0.5\nname: a\nitems:\n  - {label: p, w: 2}\n  - {label: q, "
            "w: 0.25}\n");
  // Read back (n = 7 fails the cross-field check only when reading).
  Toy r;
  Section in(YAML::Load(yaml), "toy.yaml", "");
  EXPECT_THROW(describeToy(in, r), ConfigError);
  Toy r2;
  Section in2(YAML::Load("n: 2\ninner: {x: 0.25}\nitems: [{label: z}]\n"), "toy.yaml", "");
  describeToy(in2, r2);
  EXPECT_EQ(r2.n, 2);
  EXPECT_DOUBLE_EQ(r2.x, 0.25);
  ASSERT_EQ(r2.items.size(), 1u);
  EXPECT_EQ(r2.items[0].label, "z");
  EXPECT_DOUBLE_EQ(r2.items[0].w, 1);  // the item prototype's default
  // An empty list with emit_empty false is left out.
  Toy e;
  EXPECT_EQ(config_detail::emitYaml(e, describeToy), "n: 3\ninner:\n  x: 0.5\nname: a\n");
}

TEST(ConfigSection, WritingAKeyWhileASubSectionIsOpenIsABug) {
  EmitState st;
  Section s(st);
  int n = 1;
  Section sub = s.sub("inner");
  EXPECT_THROW(s.number("n", n, 0, 2, "", "d"), std::logic_error);
  sub.finish();
  EXPECT_NO_THROW(s.number("n", n, 0, 2, "", "d"));
}

}  // namespace
}  // namespace gm
