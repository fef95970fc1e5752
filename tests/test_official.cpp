// Official GAMMA checkpoints: the torch.save reader, the import, and golden outputs. The
// fixtures in tests/data/official come from scripts/official-fixtures.py (the official
// modules of ../shared/reference/gamma-release with reduced widths, fixed random weights).
#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "core/error.h"
#include "core/fs.h"
#include "core/npy.h"
#include "core/torch_save.h"
#include "infer/generate.h"
#include "infer/infer_config.h"
#include "models/forward.h"
#include "models/official.h"
#include "rl/evaluate_control.h"
#include "rl/rl_config.h"
#include "scene/populate.h"
#include "scene/scene_config.h"
#include "test_models.h"
#include "test_util.h"

namespace fs = std::filesystem;

namespace gm {
namespace {

const std::string kFix = std::string(GAMMA_SOURCE_DIR) + "/tests/data/official/";
const std::string kCfg = kFix + "cfg/";
const std::string kShared = std::string(GAMMA_SOURCE_DIR) + "/../shared/reference/gamma-release/";

std::string cfgOf(OfficialRole r) {
  return kCfg + defaultCfgName(r) + ".yml";
}

// The largest |ours - official| over every key of `expected`.
double maxDiff(const std::map<std::string, NpyArray>& ours,
               const std::map<std::string, NpyArray>& expected, std::string* worst_key) {
  double worst = 0;
  for (const auto& [k, e] : expected) {
    auto it = ours.find(k);
    if (it == ours.end()) {
      ADD_FAILURE() << "output '" << k << "' missing";
      continue;
    }
    EXPECT_EQ(it->second.shape, e.shape) << k;
    const auto a = it->second.toFloats(), b = e.toFloats();
    if (a.size() != b.size()) continue;
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_TRUE(std::isfinite(a[i])) << k;
      const double d = std::abs(static_cast<double>(a[i]) - b[i]);
      if (d > worst) {
        worst = d;
        *worst_key = k;
      }
    }
  }
  return worst;
}

struct Golden {
  OfficialRole role;
  const char* ckp;
  const char* stem;  // fixtures STEM_in.npz, STEM_out.npz
};

// Each network imported from its official file computes what the official module computed
// on the same inputs, to 1e-5 in float32.
TEST(Official, ImportedNetworksReproduceTheOfficialOutputs) {
  const std::string dir = test::scratchDir("official_golden");
  const Golden cases[] = {
      {OfficialRole::Predictor1f, "predictor_1f.ckp", "predictor_1f"},
      {OfficialRole::Predictor2f, "combo_2f_female.ckp", "predictor_2f"},
      {OfficialRole::RegressorMale, "regressor_male.ckp", "regressor_male"},
      {OfficialRole::RegressorFemale, "combo_2f_female.ckp", "regressor_female"},
      {OfficialRole::Policy, "policy.ckp", "policy"},
  };
  for (const Golden& g : cases) {
    SCOPED_TRACE(g.stem);
    const std::string out = dir + "/" + g.stem + ".pt";
    const ImportedNetwork n = importOfficialCheckpoint(g.role, kFix + g.ckp, cfgOf(g.role), out);
    EXPECT_EQ(n.combo, std::string(g.ckp).rfind("combo", 0) == 0);
    EXPECT_GT(n.parameters, 1000);
    EXPECT_GT(n.epoch, 0);  // the official `epoch` is carried over
    const std::string in = kFix + g.stem + "_in.npz";
    const ForwardResult r = runForward(out, readNpz(in).arrays, in);
    std::string key;
    const double d = maxDiff(r.outputs, readNpz(kFix + g.stem + "_out.npz").arrays, &key);
    EXPECT_LT(d, 1e-5) << "worst output: " << key;
  }
}

// The table names every official parameter exactly once: the fixture files' state dicts
// hold exactly the table's official names, with its shapes.
TEST(Official, ParameterTableIsTheOfficialStateDict) {
  const std::pair<OfficialRole, const char*> cases[] = {
      {OfficialRole::Predictor1f, "predictor_1f.ckp"},
      {OfficialRole::RegressorMale, "regressor_male.ckp"},
      {OfficialRole::Policy, "policy.ckp"}};
  for (const auto& [role, ckp] : cases) {
    SCOPED_TRACE(ckp);
    const PickleTree t = readTorchSave(kFix + ckp);
    const int sd = t.get(t.root(), "model_state_dict");
    ASSERT_GE(sd, 0);
    std::map<std::string, std::vector<int64_t>> official;
    for (const auto& [k, v] : t.node(sd).entries) official[t.node(k).s] = t.node(v).tensor.shape;
    const auto table = officialParameterTable(role, cfgOf(role));
    std::set<std::string> ours;
    for (const ParameterRow& row : table) {
      EXPECT_TRUE(ours.insert(row.ours).second) << row.ours;
      ASSERT_TRUE(official.count(row.official)) << row.official;
      EXPECT_EQ(official[row.official], row.shape) << row.official;
    }
    EXPECT_EQ(table.size(), official.size());
  }
  // At the official widths (the shared cfgs), as docs/official-models.md lists them.
  const std::string cfg = kShared + "exp_GAMMAPrimitive/cfg/";
  if (!fs::exists(cfg)) GTEST_SKIP() << "no " << cfg;
  int64_t n = 0;
  for (const auto& row :
       officialParameterTable(OfficialRole::RegressorMale, cfg + "MoshRegressor_v3_male.yml")) {
    int64_t k = 1;
    for (int64_t s : row.shape) k *= s;
    n += k;
  }
  EXPECT_EQ(n, 398239);  // the official module's count (docs of the official code)
}

// docs/official-models.md lists the table `--table` prints for the official cfgs.
TEST(Official, DocsHoldTheTableOfTheOfficialCfgs) {
  const std::string cfg = kShared + "exp_GAMMAPrimitive/cfg";
  if (!fs::exists(cfg)) GTEST_SKIP() << "no " << cfg;
  const std::string doc = readTextFile(std::string(GAMMA_SOURCE_DIR) + "/docs/official-models.md");
  const std::string from = "<!-- table: gamma models import-official --table",
                    to = "<!-- end table -->";
  const size_t a = doc.find(from), b = doc.find(to);
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  const size_t start = doc.find('\n', a) + 1;
  EXPECT_EQ(doc.substr(start, b - start), officialParameterMarkdown(cfg))
      << "regenerate the table: gamma models import-official --cfg-dir " << cfg << " --table";
}

// The reader walks the optimizer state (tuples, floats, bools, step counters) of a real
// Adam step and keeps the values.
TEST(Official, TorchSaveReaderKeepsThePickledValues) {
  const PickleTree t = readTorchSave(kFix + "regressor_male.ckp");
  const int ep = t.get(t.root(), "epoch");
  ASSERT_GE(ep, 0);
  EXPECT_EQ(t.node(ep).i, 100);
  const int opt = t.get(t.root(), "optimizer_state_dict");
  ASSERT_GE(opt, 0);
  const int groups = t.get(opt, "param_groups");
  ASSERT_GE(groups, 0);
  ASSERT_EQ(t.node(groups).kind, PickleTree::Kind::List);
  const int g0 = t.node(groups).items.at(0);
  EXPECT_DOUBLE_EQ(t.node(t.get(g0, "lr")).f, 3e-4);
  const int betas = t.get(g0, "betas");
  ASSERT_EQ(t.node(betas).kind, PickleTree::Kind::Tuple);
  EXPECT_DOUBLE_EQ(t.node(t.node(betas).items.at(1)).f, 0.999);
  EXPECT_EQ(t.node(t.get(g0, "amsgrad")).kind, PickleTree::Kind::Bool);
  EXPECT_FALSE(t.node(t.get(g0, "amsgrad")).b);
  // The state of parameter 0 holds exp_avg with the shape of pnet.in_fc.weight.
  const int state = t.get(opt, "state");
  ASSERT_EQ(t.node(state).kind, PickleTree::Kind::Dict);
  ASSERT_FALSE(t.node(state).entries.empty());
  const int s0 = t.node(state).entries[0].second;
  const int sd = t.get(t.root(), "model_state_dict");
  EXPECT_EQ(t.node(t.get(s0, "exp_avg")).tensor.shape,
            t.node(t.get(sd, "pnet.in_fc.weight")).tensor.shape);
  EXPECT_EQ(t.get(t.root(), "no such key"), -1);
}

// Every storage type, a transposed view, a slice with a storage offset sharing that
// storage, a Parameter, ints of every pickle width, nested containers.
TEST(Official, TorchSaveReaderReadsEveryStorageTypeAndView) {
  const PickleTree t = readTorchSave(kFix + "reader_types.ckp");
  const int r = t.root();
  auto floats = [&](const char* k) { return t.node(t.get(r, k)).tensor.toFloats(); };
  EXPECT_EQ(floats("half"), (std::vector<float>{1.5f, -2.25f, 65504.0f, std::ldexp(1.0f, -24)}));
  EXPECT_EQ(floats("bf16"), (std::vector<float>{1.0f, -3.5f}));
  const NpyArray& f64 = t.node(t.get(r, "f64")).tensor;
  EXPECT_EQ(f64.dtype, DType::Float64);
  EXPECT_EQ(f64.toDoubles(), (std::vector<double>{0.1, -1e300}));
  const NpyArray& i64 = t.node(t.get(r, "i64")).tensor;
  EXPECT_EQ(i64.shape, (std::vector<int64_t>{1, 2}));
  EXPECT_EQ(i64.toInt64s(), (std::vector<int64_t>{int64_t{1} << 40, -5}));
  EXPECT_EQ(t.node(t.get(r, "i32")).tensor.toInt64s(), (std::vector<int64_t>{-7}));
  EXPECT_EQ(t.node(t.get(r, "i16")).tensor.toInt64s(), (std::vector<int64_t>{-300, 2}));
  EXPECT_EQ(t.node(t.get(r, "i8")).tensor.toInt64s(), (std::vector<int64_t>{-100}));
  EXPECT_EQ(t.node(t.get(r, "u8")).tensor.toInt64s(), (std::vector<int64_t>{255, 0}));
  EXPECT_EQ(t.node(t.get(r, "bool")).tensor.toInt64s(), (std::vector<int64_t>{1, 0}));
  // arange(12).view(3, 4).t(): element (i, j) is 4 j + i.
  EXPECT_EQ(t.node(t.get(r, "transposed")).tensor.shape, (std::vector<int64_t>{4, 3}));
  EXPECT_EQ(floats("transposed"), (std::vector<float>{0, 4, 8, 1, 5, 9, 2, 6, 10, 3, 7, 11}));
  EXPECT_EQ(floats("slice"), (std::vector<float>{5, 6, 7, 8}));
  EXPECT_EQ(floats("param"), (std::vector<float>{0.5f, 0.5f}));
  std::vector<int64_t> ints;
  for (int i : t.node(t.get(r, "ints")).items) ints.push_back(t.node(i).i);
  EXPECT_EQ(ints, (std::vector<int64_t>{0, 255, 256, 65535, 65536, -1, int64_t{1} << 40,
                                        -(int64_t{1} << 62)}));
  const int nested = t.get(r, "nested");
  const auto& list = t.node(t.get(nested, "list")).items;
  ASSERT_EQ(list.size(), 4u);
  EXPECT_DOUBLE_EQ(t.node(list[0]).f, 2.5);
  EXPECT_EQ(t.node(list[1]).s, "text");
  EXPECT_EQ(t.node(list[2]).kind, PickleTree::Kind::None);
  EXPECT_TRUE(t.node(list[3]).b);
  const auto& tup = t.node(t.get(nested, "tuple")).items;
  ASSERT_EQ(tup.size(), 2u);
  EXPECT_EQ(t.node(tup[1]).kind, PickleTree::Kind::Tuple);
  EXPECT_EQ(t.node(t.node(tup[1]).items.at(1)).i, 3);
  EXPECT_EQ(t.node(t.get(nested, "bytes")).kind, PickleTree::Kind::Bytes);
  EXPECT_EQ(t.node(t.get(nested, "bytes")).s, std::string("\0\1", 2));
}

std::string importError(OfficialRole role, const std::string& ckp, const std::string& cfg) {
  try {
    importOfficialCheckpoint(role, ckp, cfg, test::scratchDir("official_err") + "/x.pt");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

void expectHas(const std::string& msg, const std::string& part) {
  EXPECT_NE(msg.find(part), std::string::npos) << "'" << part << "' not in: " << msg;
}

TEST(Official, WrongFilesKeysAndShapesAreClearErrors) {
  const std::string dir = test::scratchDir("official_bad");
  // A policy file read as a predictor: the first parameter's shape does not fit.
  std::string m =
      importError(OfficialRole::Predictor1f, kFix + "policy.ckp", cfgOf(OfficialRole::Predictor1f));
  expectHas(m, kFix + "policy.ckp");
  expectHas(m, "'model_state_dict.x_enc.weight_ih_l0' has shape [48, 402]");
  // The cfg asks for a fourth residual block the file does not hold: a missing key.
  std::string cfg = readTextFile(cfgOf(OfficialRole::RegressorMale));
  const auto put = [&](const std::string& from, const std::string& to) {
    std::string c = cfg;
    c.replace(c.find(from), from.size(), to);
    std::ofstream(dir + "/MoshRegressor_v3_male.yml") << c;
    return dir + "/MoshRegressor_v3_male.yml";
  };
  m = importError(OfficialRole::RegressorMale, kFix + "regressor_male.ckp",
                  put("n_blocks: 3", "n_blocks: 4"));
  expectHas(m, "'model_state_dict.pnet.layers.3.layers.0.weight' is missing");
  // ... or fewer blocks than the file: a parameter the cfg's network does not have.
  m = importError(OfficialRole::RegressorMale, kFix + "regressor_male.ckp",
                  put("n_blocks: 3", "n_blocks: 2"));
  expectHas(m, "'model_state_dict.pnet.layers.2.layers.0.bias' is not a parameter");
  // Cfg keys: missing, a variant gamma does not implement, the wrong gender or frames.
  m = importError(OfficialRole::RegressorMale, kFix + "regressor_male.ckp",
                  put("  h_dim: 16\n", ""));
  expectHas(m, "key 'modelconfig.h_dim' is missing");
  m = importError(OfficialRole::RegressorMale, kFix + "regressor_male.ckp",
                  put("use_cont: true", "use_cont: false"));
  expectHas(m, "modelconfig.use_cont");
  m = importError(OfficialRole::RegressorMale, kFix + "regressor_male.ckp",
                  cfgOf(OfficialRole::RegressorFemale));
  expectHas(m, "modelconfig.gender");
  m = importError(OfficialRole::Predictor1f, kFix + "predictor_1f.ckp",
                  cfgOf(OfficialRole::Predictor2f));
  expectHas(m, "modelconfig.t_his");
  m = importError(OfficialRole::Policy, kFix + "combo_2f_female.ckp", cfgOf(OfficialRole::Policy));
  expectHas(m, "GAMMAPrimitiveCombo");
  // Files that are no torch.save checkpoints at all.
  m = importError(OfficialRole::Predictor1f,
                  std::string(GAMMA_SOURCE_DIR) + "/models/default/predictor_1f.pt",
                  cfgOf(OfficialRole::Predictor1f));
  expectHas(m, "LibTorch");
  const std::string legacy = dir + "/legacy.ckp";
  {
    std::ofstream f(legacy, std::ios::binary);
    const unsigned char head[] = {0x80, 0x02, 0x8a, 0x0a, 0x6c, 0xfc, 0x9c,
                                  0x46, 0xf9, 0x20, 0x6a, 0xa8, 0x50};
    f.write(reinterpret_cast<const char*>(head), sizeof(head));
  }
  m = importError(OfficialRole::Predictor1f, legacy, cfgOf(OfficialRole::Predictor1f));
  expectHas(m, "legacy format");
  m = importError(OfficialRole::Predictor1f, kFix + "predictor_1f_in.npz",
                  cfgOf(OfficialRole::Predictor1f));
  expectHas(m, "not a torch.save file");
  m = importError(OfficialRole::Predictor1f, dir + "/none.ckp", cfgOf(OfficialRole::Predictor1f));
  expectHas(m, dir + "/none.ckp");
  // A file cut short (a broken download) is an error naming it, not a crash; the output
  // of an earlier import is left as it was.
  const std::string good = dir + "/keep.pt";
  importOfficialCheckpoint(OfficialRole::Policy, kFix + "policy.ckp", cfgOf(OfficialRole::Policy),
                           good);
  const auto before = fs::file_size(good);
  const std::string bytes = readTextFile(kFix + "policy.ckp");
  for (size_t cut : {bytes.size() / 2, bytes.size() - 30}) {
    std::ofstream(dir + "/cut.ckp", std::ios::binary) << bytes.substr(0, cut);
    EXPECT_THROW(importOfficialCheckpoint(OfficialRole::Policy, dir + "/cut.ckp",
                                          cfgOf(OfficialRole::Policy), good),
                 IoError);
  }
  EXPECT_EQ(fs::file_size(good), before);
}

// The command line: import everything at once, then `models forward` on one network; and
// the imported networks drive generate, evaluate control and populate on a body model in
// the official SMPL-X file format (the synthetic one).
TEST(Official, ImportedModelsRunTheWholeInferencePath) {
  const std::string dir = test::scratchDir("official_cli");
  const std::string cli = GAMMA_CLI_PATH;
  std::string out;
  ASSERT_EQ(test::runCommand(cli + " models import-official --cfg-dir " + kCfg + " --out " + dir +
                                 "/m --predictor-1f " + kFix + "predictor_1f.ckp --predictor-2f " +
                                 kFix + "combo_2f_female.ckp --regressor-male " + kFix +
                                 "regressor_male.ckp --regressor-female " + kFix +
                                 "combo_2f_female.ckp --policy " + kFix + "policy.ckp",
                             &out),
            0)
      << out;
  expectHas(out, "[combo]");
  ASSERT_EQ(test::runCommand(cli + " models forward --model " + dir + "/m/policy.pt --input " +
                                 kFix + "policy_in.npz --out " + dir + "/p.npz",
                             &out),
            0)
      << out;
  std::string key;
  EXPECT_LT(maxDiff(readNpz(dir + "/p.npz").arrays, readNpz(kFix + "policy_out.npz").arrays, &key),
            1e-5)
      << key;
  EXPECT_NE(test::runCommand(
                cli + " models import-official --cfg-dir " + kCfg + " --out " + dir + "/m", &out),
            0);
  expectHas(out, "no checkpoint given");

  const std::string m = dir + "/m/";
  const std::string models =
      "body: {model_dir: " + test::smallBodyDir() + "}\nmodels: {predictor_1f: " + m +
      "predictor_1f.pt, predictor_2f: " + m + "predictor_2f.pt, regressor_male: " + m +
      "regressor_male.pt, regressor_female: " + m +
      "regressor_female.pt, pose_prior: " + test::tinyModels().pose_prior + "}\n";
  std::ofstream(dir + "/g.yaml") << models << "num_sequences: 2\nduration: 1.0\nbatch: 2\n"
                                 << "search: {children: 4}\noutput_dir: gen\n";
  const GenerateResult g = runGenerate(loadGenerateConfig(dir + "/g.yaml"), true);
  ASSERT_EQ(g.run.sequences.size(), 2u);
  EXPECT_GE(g.run.sequences[0].params.size(0), 40);
  EXPECT_TRUE(at::isfinite(g.run.sequences[1].params).all().item<bool>());
  EXPECT_TRUE(fs::exists(dir + "/gen/seq_0001.glb"));

  std::ofstream(dir + "/e.yaml") << models << "env: {episodes: 2, clones: 2, max_depth: 3}\n"
                                 << "rows:\n  - {name: policy, policy: " << m << "policy.pt}\n"
                                 << "output_dir: eval\n";
  const ControlResult c = runEvaluateControl(loadEvaluateControlConfig(dir + "/e.yaml"), true);
  ASSERT_EQ(c.rows.size(), 1u);
  EXPECT_EQ(c.rows[0].pairs, 2);
  EXPECT_TRUE(std::isfinite(c.rows[0].avg_dist));

  const std::string scene = test::roomObj("official_room", 6, 4);
  std::ofstream(dir + "/p.yaml")
      << models << "policy: " << m << "policy.pt\n"
      << "scene: {mesh: " << scene << ", navmesh: nav.bin}\n"
      << "num_bodies: 1\nstarts: [[1, 1]]\ngoals: [[5, 3]]\nmax_seconds: 1\n"
      << "search: {children: 4}\noutput_dir: pop\n";
  const PopulateResult p = runPopulate(loadPopulateConfig(dir + "/p.yaml"), true);
  ASSERT_EQ(p.bodies.size(), 1u);
  EXPECT_GT(p.bodies[0].seconds, 0.9);
  EXPECT_TRUE(fs::exists(dir + "/pop/body_000.npz"));
}

}  // namespace
}  // namespace gm
