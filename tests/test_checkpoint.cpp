// The checkpoint format of the models layer (models/checkpoint.h, models/load.h): network
// options stored in the file and read back, loading without the training config, files
// from before the `network` key (the shipped models), errors naming file and key, and the
// layering that keeps inference free of src/train.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>

#include "core/error.h"
#include "models/checkpoint.h"
#include "models/load.h"
#include "test_util.h"

namespace gm {
namespace {

namespace fs = std::filesystem;

TEST(Checkpoint, NetworkOptionsRoundTripThroughYaml) {
  MarkerPredictorOptions p;
  p.in_dim(150).h_dim(24).z_dim(6).t_his(2).t_pred(8).residual(false).goal_dim(150);
  p.hdims_mlp({64, 32, 16});
  const std::string text = optionsYaml(p);
  EXPECT_NE(text.find("h_dim: 24\n"), std::string::npos) << text;
  EXPECT_NE(text.find("hdims_mlp: [64, 32, 16]\n"), std::string::npos) << text;
  EXPECT_NE(text.find("residual: false\n"), std::string::npos) << text;
  MarkerPredictorOptions q;
  OptionsYaml in(text, "test");
  visitOptions(in, q);
  in.finish();
  EXPECT_EQ(q.in_dim(), 150);
  EXPECT_EQ(q.h_dim(), 24);
  EXPECT_EQ(q.z_dim(), 6);
  EXPECT_EQ(q.t_his(), 2);
  EXPECT_EQ(q.t_pred(), 8);
  EXPECT_EQ(q.residual(), false);
  EXPECT_EQ(q.goal_dim(), 150);
  EXPECT_EQ(q.hdims_mlp(), (std::vector<int64_t>{64, 32, 16}));

  GammaPolicyOptions g;
  g.min_logvar(-1.25).max_logvar(0.1);
  GammaPolicyOptions g2;
  OptionsYaml gin(optionsYaml(g), "test");
  visitOptions(gin, g2);
  EXPECT_EQ(g2.min_logvar(), -1.25);
  EXPECT_EQ(g2.max_logvar(), 0.1);  // exact: written with 17 significant digits

  BodyRegressorOptions r;
  r.gender("female").n_recur(2);
  BodyRegressorOptions r2;
  OptionsYaml rin(optionsYaml(r), "test");
  visitOptions(rin, r2);
  EXPECT_EQ(r2.gender(), "female");
  EXPECT_EQ(r2.n_recur(), 2);
}

TEST(Checkpoint, LoadsFromTheNetworkKeyWithoutTheTrainingConfig) {
  const std::string path = test::scratchDir("ckpt_network") + "/p.pt";
  torch::manual_seed(1);
  MarkerPredictorOptions o;
  o.h_dim(24).z_dim(6);
  MarkerPredictor m(o);
  // Provenance only: not a training config at all, so loading must not read it.
  saveCheckpoint(path, "predictor", *m, nullptr, 3, 7, "this: [is not a training config",
                 optionsYaml(o));
  const CheckpointInfo info = readCheckpointInfo(path, "predictor");
  EXPECT_EQ(info.epoch, 3);
  EXPECT_EQ(info.seed, 7u);
  EXPECT_EQ(info.network_yaml, optionsYaml(o));
  MarkerPredictor l = loadMarkerPredictor(path, 67);
  EXPECT_EQ(l->options.h_dim(), 24);
  EXPECT_EQ(l->options.z_dim(), 6);
  EXPECT_FALSE(l->is_training());
  const auto a = m->named_parameters(), b = l->named_parameters();
  ASSERT_EQ(a.size(), b.size());
  for (const auto& kv : a) EXPECT_TRUE(at::equal(kv.value(), b[kv.key()])) << kv.key();
  for (const auto& p : l->parameters()) EXPECT_FALSE(p.requires_grad());
}

TEST(Checkpoint, ShippedFilesFromBeforeTheNetworkKeyStillLoad) {
  const std::string d = std::string(GAMMA_SOURCE_DIR) + "/models/default/";
  // (regressor_female.pt was trained again since, with the key; regressor_male.pt is not.)
  for (const char* f :
       {"predictor_1f.pt", "predictor_2f.pt", "regressor_male.pt", "pose_prior.pt", "policy.pt"})
    EXPECT_EQ(readCheckpointInfo(d + f).network_yaml, "") << f;
  MarkerPredictor p1 = loadMarkerPredictor(d + "predictor_1f.pt", 67);
  MarkerPredictor p2 = loadMarkerPredictor(d + "predictor_2f.pt", 67);
  EXPECT_EQ(p1->options.t_his(), 1);
  EXPECT_EQ(p2->options.t_his(), 2);
  EXPECT_EQ(p1->options.t_pred() + p1->options.t_his(), 10);
  std::string gender;
  loadBodyRegressor(d + "regressor_male.pt", 67, &gender);
  EXPECT_EQ(gender, "male");
  EXPECT_NE(readCheckpointInfo(d + "regressor_female.pt").network_yaml, "");
  loadBodyRegressor(d + "regressor_female.pt", 67, &gender);
  EXPECT_EQ(gender, "female");
  loadPosePrior(d + "pose_prior.pt");
  GammaPolicy pol = loadGammaPolicy(d + "policy.pt", 67, p1->options.z_dim());
  EXPECT_EQ(pol->options.state_dim(), 2 * 67 * 3);
  // The same network read from a copy with the key equals the one read without it.
  const std::string copy = test::scratchDir("ckpt_shipped") + "/p1.pt";
  saveCheckpoint(copy, "predictor", *p1, nullptr, 0, 0, "", optionsYaml(p1->options));
  MarkerPredictor c = loadMarkerPredictor(copy, 67);
  auto x = at::randn({2, 1, 201});
  auto z = at::randn({2, p1->options.z_dim()});
  EXPECT_TRUE(at::allclose(c->decode(x, z), p1->decode(x, z)));
}

TEST(Checkpoint, MismatchesAndUnknownKeysNameTheFileAndTheKey) {
  const std::string dir = test::scratchDir("ckpt_errors");
  MarkerPredictorOptions o;  // 67 markers
  MarkerPredictor m(o);
  saveCheckpoint(dir + "/p.pt", "predictor", *m, nullptr, 0, 0, "", optionsYaml(o));
  try {
    loadMarkerPredictor(dir + "/p.pt", 50);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find(dir + "/p.pt"), std::string::npos) << w;
    EXPECT_NE(w.find("network.in_dim"), std::string::npos) << w;
  }
  saveCheckpoint(dir + "/q.pt", "predictor", *m, nullptr, 0, 0, "",
                 optionsYaml(o) + "dropout: 0.5\n");
  try {
    loadMarkerPredictor(dir + "/q.pt", 67);
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("network.dropout"), std::string::npos) << e.what();
  }
  std::string wide = optionsYaml(o);
  wide.replace(wide.find("h_dim: 256"), 10, "h_dim: wide");
  saveCheckpoint(dir + "/r.pt", "predictor", *m, nullptr, 0, 0, "", wide);
  try {
    loadMarkerPredictor(dir + "/r.pt", 67);
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("network.h_dim"), std::string::npos) << e.what();
  }
  EXPECT_THROW(loadGammaPolicy(dir + "/p.pt", 67, 128), IoError);  // a predictor, not a policy
}

TEST(Checkpoint, HalfCopyKeepsTheNetworkKey) {
  const std::string dir = test::scratchDir("ckpt_half");
  GammaPolicyOptions o;
  o.h_dim(32).z_dim(8);
  GammaPolicy p(o);
  saveCheckpoint(dir + "/full.pt", "policy", *p, nullptr, 2, 1, "x: 1", optionsYaml(o));
  writeHalfCheckpoint(dir + "/full.pt", dir + "/half.pt");
  EXPECT_EQ(readCheckpointInfo(dir + "/half.pt").network_yaml, optionsYaml(o));
  GammaPolicy h = loadGammaPolicy(dir + "/half.pt", 67, 8);
  const auto a = p->named_parameters(), b = h->named_parameters();
  for (const auto& kv : a) EXPECT_TRUE(at::allclose(kv.value(), b[kv.key()], 1e-2, 1e-3));
}

// Project headers a source reaches through its quoted includes.
void reach(const fs::path& file, std::set<std::string>& seen) {
  std::ifstream in(file);
  const std::regex inc("^\\s*#\\s*include\\s+\"([^\"]+)\"");
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (!std::regex_search(line, m, inc)) continue;
    const fs::path h = fs::path(GAMMA_SOURCE_DIR) / "src" / m[1].str();
    if (fs::exists(h) && seen.insert(m[1].str()).second) reach(h, seen);
  }
}

TEST(Layers, InferenceEvaluationAndPopulationIncludeNothingFromTheTrainers) {
  const fs::path src = fs::path(GAMMA_SOURCE_DIR) / "src";
  std::vector<fs::path> files;
  for (const char* dir : {"models", "infer", "scene", "view"})
    for (const auto& e : fs::directory_iterator(src / dir)) files.push_back(e.path());
  files.push_back(src / "rl/evaluate_control.cpp");
  ASSERT_GT(files.size(), 30u);
  for (const auto& f : files) {
    std::set<std::string> seen;
    reach(f, seen);
    for (const auto& h : seen) {
      EXPECT_NE(h.rfind("train/", 0), 0u) << f << " reaches " << h;
      EXPECT_NE(h, "rl/train_policy.h") << f;
    }
  }
}

// Each folder of src/ includes only its own headers and those of lower layers: core knows
// no domain; body, models and view build on core; data on body; infer and train on data and
// models; rl on both; scene on rl; cli, the commands, on everything.
TEST(Layers, EachFolderIncludesOnlyLowerLayers) {
  const std::map<std::string, int> layer = {{"core", 0},  {"body", 1},  {"models", 1}, {"view", 1},
                                            {"data", 2},  {"infer", 3}, {"train", 3},  {"rl", 4},
                                            {"scene", 5}, {"cli", 6}};
  const fs::path src = fs::path(GAMMA_SOURCE_DIR) / "src";
  const std::regex inc("^\\s*#\\s*include\\s+\"([a-z_]+)/[^\"]+\"");
  size_t checked = 0;
  for (const auto& [dir, level] : layer)
    for (const auto& e : fs::directory_iterator(src / dir)) {
      std::ifstream in(e.path());
      std::smatch m;
      for (std::string line; std::getline(in, line);) {
        if (!std::regex_search(line, m, inc)) continue;
        const auto it = layer.find(m[1].str());
        if (it == layer.end()) continue;
        ++checked;
        EXPECT_TRUE(it->first == dir || it->second < level) << e.path() << ": " << line;
      }
    }
  EXPECT_GT(checked, 500u);  // the scan saw the sources' includes
}

// The functions defined at the top level of a source, as {first line, length in lines}:
// a definition starts at column 0 with a name and a '(' and its signature (up to 8 lines)
// ends in '{' before any ';'; it runs to the balancing brace. Strings, characters and
// comments do not count. Functions inside class bodies are not seen.
std::vector<std::pair<size_t, size_t>> topLevelFunctions(const std::vector<std::string>& lines) {
  const std::regex strip("//.*$|\"(\\\\.|[^\"\\\\])*\"|'(\\\\.|[^'\\\\])*'");
  const std::regex head("^[A-Za-z].*\\(.*");
  const std::regex not_fn(
      "^(namespace|using|struct|class|enum|union|template|typedef|extern)\\b.*");
  auto code = [&](size_t i) { return std::regex_replace(lines[i], strip, ""); };
  std::vector<std::pair<size_t, size_t>> out;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (!std::regex_match(lines[i], head) || std::regex_match(lines[i], not_fn)) continue;
    size_t open = lines.size();
    for (size_t k = i; k < lines.size() && k < i + 8; ++k) {
      std::string c = code(k);
      while (!c.empty() && std::isspace(static_cast<unsigned char>(c.back()))) c.pop_back();
      if (c.find(';') != std::string::npos && c.find('{') == std::string::npos) break;
      if (!c.empty() && c.back() == '{') {
        open = k;
        break;
      }
    }
    if (open == lines.size()) continue;
    int depth = 0;
    size_t j = i;
    for (; j < lines.size(); ++j) {
      const std::string c = code(j);
      depth += static_cast<int>(std::count(c.begin(), c.end(), '{')) -
               static_cast<int>(std::count(c.begin(), c.end(), '}'));
      if (j >= open && depth == 0) break;
    }
    out.emplace_back(i, j - i + 1);
    i = j;
  }
  return out;
}

TEST(Layers, NoFunctionInSrcIsLongerThan150Lines) {
  // The scan itself, on a made-up source: a declaration, a one-line signature, and a
  // signature over two lines with a 160-line body (whose strings and comments hold braces).
  std::vector<std::string> fake = {"int g(int a);",       "int h() {",
                                   "  return 1;",         "}",
                                   "Locomotion f(int a,", "             int b) {"};
  for (int k = 0; k < 160; ++k) fake.push_back("  x(\"{\", '}');  // {");
  fake.push_back("}");
  const auto found = topLevelFunctions(fake);
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0], std::make_pair(size_t{1}, size_t{3}));
  EXPECT_EQ(found[1], std::make_pair(size_t{4}, size_t{163}));

  size_t functions = 0;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(GAMMA_SOURCE_DIR) / "src")) {
    if (e.path().extension() != ".cpp") continue;
    std::ifstream in(e.path());
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    for (const auto& [first, length] : topLevelFunctions(lines)) {
      ++functions;
      EXPECT_LE(length, 150u) << e.path().string() << ":" << first + 1 << " " << lines[first];
    }
  }
  EXPECT_GT(functions, 500u);  // the scan found the sources' functions (565 when written)
}

}  // namespace
}  // namespace gm
