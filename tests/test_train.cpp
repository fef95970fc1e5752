#include <ATen/ATen.h>
#include <gtest/gtest.h>
#include <torch/nn/modules/container/sequential.h>
#include <torch/nn/modules/linear.h>
#include <torch/serialize/archive.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>

#include "core/dist.h"
#include "core/error.h"
#include "core/fs.h"
#include "data/data_config.h"
#include "data/dataset.h"
#include "data/motion.h"
#include "data/prepare.h"
#include "data/procedural.h"
#include "models/body_regressor.h"
#include "models/marker_predictor.h"
#include "test_util.h"
#include "train/grad_reducer.h"
#include "train/losses.h"
#include "train/train_config.h"
#include "train/trainers.h"

namespace fs = std::filesystem;

namespace gm {
namespace {

TEST(Losses, HandComputedValues) {
  EXPECT_NEAR(robustKld(at::tensor(0.75)).item<double>(), 0.25, 1e-7);
  EXPECT_NEAR(robustKld(at::tensor(0.0)).item<double>(), 0.0, 1e-9);
  // KL of N(1, 1) and N(0, 2) against N(0, 1), averaged over the two dims.
  auto mu = at::tensor({1.0, 0.0}, at::kDouble).reshape({1, 2});
  auto lv = at::tensor({0.0, std::log(2.0)}, at::kDouble).reshape({1, 2});
  EXPECT_NEAR(gaussianKld(mu, lv).item<double>(), 0.25 * (2 - std::log(2.0)), 1e-12);
  // y = [0, 1, 3], y_rec = [0, 2, 2]: rec = 2/3, td = mean(|1-2|, |2-0|) = 1.5.
  auto y = at::tensor({0.0, 1.0, 3.0}, at::kDouble).reshape({1, 3, 1});
  auto yr = at::tensor({0.0, 2.0, 2.0}, at::kDouble).reshape({1, 3, 1});
  PredictorLossWeights w;
  PredictorLoss l = predictorLoss(y, yr, mu, lv, w);
  EXPECT_NEAR(l.rec.item<double>(), 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(l.td.item<double>(), 1.5, 1e-12);
  const double k = 0.25 * (2 - std::log(2.0));
  EXPECT_NEAR(l.kld.item<double>(), std::sqrt(1 + k * k) - 1, 1e-12);
  EXPECT_NEAR(l.total.item<double>(), 2.0 / 3.0 + 3 * 1.5 + std::sqrt(1 + k * k) - 1, 1e-12);
  w.robust = false;
  EXPECT_NEAR(predictorLoss(y, yr, mu, lv, w).kld.item<double>(), k, 1e-12);
}

TEST(Losses, LearningRateScheduleIsConstantThenLinear) {
  EXPECT_DOUBLE_EQ(lrFactor(0, 10, 4), 1.0);
  EXPECT_DOUBLE_EQ(lrFactor(4, 10, 4), 1.0);
  EXPECT_DOUBLE_EQ(lrFactor(5, 10, 4), 1.0 - 1.0 / 7.0);
  EXPECT_DOUBLE_EQ(lrFactor(9, 10, 4), 1.0 - 5.0 / 7.0);
}

// A small prepared synthetic set: 6 training and 2 validation sequences of 8 s.
const std::string& smokeData() {
  static const std::string dir = [] {
    const std::string root = test::scratchDir("train_data");
    const int counts[2] = {6, 2};
    const char* subs[2] = {"T", "V"};
    for (int s = 0; s < 2; ++s) {
      ensureDirectory(root + "/amass/" + subs[s]);
      for (int k = 0; k < counts[s]; ++k) {
        Gender g = k % 2 ? Gender::Female : Gender::Male;
        BodyModel m = BodyModel::load(test::smallBodyDir() + "/" + bodyModelFileName(g));
        std::mt19937_64 rng(100 * s + k);
        LocomotionOptions o;
        o.duration = 8;
        o.fps = 40;
        std::vector<float> betas(10, 0.f);
        betas[0] = 0.3f * k - 0.6f;
        auto l = synthesizeLocomotion(m, g, betas, o, rng);
        writeAmassSmplx(root + "/amass/" + subs[s] + "/s" + std::to_string(k) + ".npz", l.seq);
      }
    }
    std::ofstream(root + "/p.yaml") << "body:\n  model_dir: " << test::smallBodyDir()
                                    << "\ninput_dir: amass\noutput_dir: prepared\n"
                                       "splits:\n  train: [T]\n  val: [V]\n";
    runDataPrepare(loadDataPrepareConfig(root + "/p.yaml"));
    return root + "/prepared";
  }();
  return dir;
}

// The shipped smoke configs, pointed at the test's data and scratch output.
std::string smokeConfig(const std::string& name) {
  return std::string(GAMMA_SOURCE_DIR) + "/configs/train/" + name;
}

TrainPredictorConfig smokePredictor(const std::string& out, int t_his = 1,
                                    const std::string& file = "") {
  TrainPredictorConfig c = loadTrainPredictorConfig(
      smokeConfig(file.empty() ? "predictor_" + std::to_string(t_his) + "f_smoke.yaml" : file));
  c.data.train = smokeData() + "/train.h5";
  c.data.val = smokeData() + "/val.h5";
  c.output_dir = out;
  return c;
}

std::vector<double> valColumn(const std::string& csv, const std::string& col) {
  std::ifstream f(csv);
  std::string line;
  std::getline(f, line);
  std::vector<std::string> cols;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) cols.push_back(c);
  const size_t k = std::find(cols.begin(), cols.end(), col) - cols.begin();
  std::vector<double> out;
  while (std::getline(f, line)) {
    std::stringstream ls(line);
    std::string c;
    for (size_t i = 0; i <= k && std::getline(ls, c, ','); ++i) {
    }
    out.push_back(std::stod(c));
  }
  return out;
}

TEST(Train, PredictorSmokeLowersValidationLoss) {
  TrainFlags q;
  q.quiet = true;
  for (int t_his : {1, 2}) {
    SCOPED_TRACE(t_his);
    const std::string out = test::scratchDir("train_pred" + std::to_string(t_his));
    TrainResult r = trainPredictor(smokePredictor(out, t_his), q);
    auto val = valColumn(r.log_csv, "val_loss");
    ASSERT_EQ(val.size(), 6u);
    EXPECT_LT(val.back(), 0.6 * val.front());  // stated margin: at least 40 % lower
    EXPECT_TRUE(fs::exists(r.plot_png));
    EXPECT_TRUE(fs::exists(out + "/checkpoints/epoch-0003.pt"));
    EXPECT_TRUE(fs::exists(out + "/config.yaml"));
  }
}

TEST(Train, GoalConditionedPredictorLearnsAndNeedsItsGoal) {
  TrainFlags q;
  q.quiet = true;
  TrainPredictorConfig c = smokePredictor(test::scratchDir("train_gcvae"));
  c.goal_cond = true;
  TrainResult r = trainPredictor(c, q);
  auto val = valColumn(r.log_csv, "val_loss");
  ASSERT_EQ(val.size(), 6u);
  EXPECT_LT(val.back(), 0.6 * val.front());
  // The seed encoder reads seed and goal features; both entry points check the goal.
  MarkerPredictor m = buildPredictor(c, 67, 10);
  EXPECT_EQ(m->options.goal_dim(), 201);
  auto x = torch::randn({3, 1, 201}), z = torch::randn({3, c.z_dim});
  auto g = goalFeatures(x, torch::tensor({5.f, 0.f, -1.f}).repeat({3, 1}));
  EXPECT_NEAR((g.reshape({3, 67, 3}).norm(2, -1) - 1).abs().max().item<float>(), 0, 1e-5);
  // A marker at the origin sees a goal straight along +x as (1, 0, 0) after normalising.
  auto g0 = goalFeatures(torch::zeros({1, 1, 3}), torch::tensor({{4.f, 0.f, 0.f}}));
  EXPECT_NEAR(g0[0][0][0].item<float>(), 1.f, 1e-6);
  EXPECT_EQ(m->decode(x, z, g).sizes(), (std::vector<int64_t>{3, 9, 201}));
  EXPECT_THROW(m->decode(x, z), CheckError);
  c.rollout = true;
  EXPECT_THROW(loadTrainPredictorConfigText(toYaml(c), "mem"), ConfigError);
}

TEST(Train, RolloutFineTuningStartsFromATrainedModel) {
  const std::string base = test::scratchDir("train_roll_base");
  TrainFlags q;
  q.quiet = true;
  trainPredictor(smokePredictor(base), q);
  // 100-frame clips, 2 per batch, 4 chained windows, 3 epochs.
  TrainPredictorConfig c =
      smokePredictor(test::scratchDir("train_roll"), 1, "predictor_1f_rollout_smoke.yaml");
  ASSERT_TRUE(c.rollout);
  TrainFlags f = q;
  f.init_from = base + "/checkpoints/last.pt";
  TrainResult r = trainPredictor(c, f);
  auto val = valColumn(r.log_csv, "val_loss");
  ASSERT_EQ(val.size(), 3u);
  for (double v : val) EXPECT_TRUE(std::isfinite(v));
  EXPECT_LT(val.back(), val.front());
  // Fine-tuning from the trained model starts far lower than from scratch.
  TrainPredictorConfig scratch = c;
  scratch.output_dir = test::scratchDir("train_roll_scratch");
  scratch.optim.num_epochs = 1;
  TrainResult s = trainPredictor(scratch, q);
  EXPECT_LT(val.front(), valColumn(s.log_csv, "val_loss").front());
}

// loss.weight_contact (ours, issue 30): fine-tuning a converged smoke 2-frame model with the
// prior-contact term plants the motion it decodes from prior latents better than the same
// fine-tuning without it (measured 0.0017 against 0.0078 of 1 - Eq. 11). The base must be
// converged, as the real one is: on a young model (6 epochs, the smoke default) the term's
// gradient, on one marker of each row, swamps the reconstruction that is still learning and the
// motion slides more, not less. Measured apart from the trainer: fixed N(0, I) latents decoded on
// every validation seed, the windows moved to world coordinates with the rows' own
// transforms, Eq. 11 written out here (the lowest marker's height, the slowest marker's
// central-difference speed).
TEST(Train, PriorContactTermPlantsThePriorSamples) {
  TrainFlags q;
  q.quiet = true;
  const PrimitiveDataset val(smokeData() + "/val.h5");
  std::vector<int64_t> rows(val.size());
  std::iota(rows.begin(), rows.end(), 0);
  const PrimitiveBatch b = val.get(rows);
  const int64_t N = val.size(), K = b.markers.size(2);
  const std::string base = test::scratchDir("train_contact_base");
  TrainPredictorConfig bc = smokePredictor(base, 2);
  bc.optim.num_epochs = 20;
  bc.optim.num_epochs_fix = 10;
  trainPredictor(bc, q);
  auto deficit = [&](double weight, const std::string& name, std::vector<double>* log) {
    TrainPredictorConfig c = smokePredictor(test::scratchDir(name), 2);
    c.weight_contact = weight;
    c.optim.num_epochs = 6;
    c.optim.num_epochs_fix = 3;
    c.optim.learning_rate = 1e-4;
    TrainFlags f = q;
    f.init_from = base + "/checkpoints/last.pt";
    TrainResult r = trainPredictor(c, f);
    if (log) *log = valColumn(r.log_csv, "val_contact");
    auto m = buildPredictor(c, K, 10);
    loadCheckpoint(c.output_dir + "/checkpoints/last.pt", *m, nullptr, "predictor");
    torch::NoGradGuard ng;
    torch::manual_seed(7);
    auto z = torch::randn({N, c.z_dim});
    auto seed = b.seed(2);
    auto win = torch::cat({seed, m->decode(seed, z)}, 1).reshape({N, 10, K, 3});
    auto world = torch::einsum("nij,nfkj->nfki", {b.transf_rotmat, win}) +
                 b.transf_transl.reshape({N, 1, 1, 3});
    auto h = world.select(-1, 2).reshape({N, -1}).amin(1).abs();
    auto v = (world.narrow(1, 2, 8) - world.narrow(1, 0, 8)).norm(2, -1) * 20.0;
    auto vmin = v.reshape({N, -1}).amin(1);
    auto s = torch::exp(-(h - 0.05).clamp_min(0)) * torch::exp(-(vmin - 0.075).clamp_min(0));
    return (1 - s).mean().item<double>();
  };
  std::vector<double> log;
  const double without = deficit(0, "train_contact0", nullptr);
  const double with = deficit(0.2, "train_contact1", &log);
  ASSERT_EQ(log.size(), 6u);  // the term is logged each epoch when on
  EXPECT_GT(without, 0.005) << "the converged smoke model should slide measurably";
  EXPECT_LT(with, 0.5 * without) << with << " vs " << without;
  // The term trains single primitives only: with rollout it is a clear error.
  TrainPredictorConfig c = smokePredictor("unused", 1, "predictor_1f_rollout_smoke.yaml");
  c.weight_contact = 0.1;
  try {
    loadTrainPredictorConfigText(toYaml(c), "mem");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("loss.weight_contact"), std::string::npos) << e.what();
  }
}

TEST(Train, RegressorSmokeReachesMillimetreBound) {
  TrainRegressorConfig c = loadTrainRegressorConfig(smokeConfig("regressor_male_smoke.yaml"));
  c.data.train = smokeData() + "/train.h5";
  c.data.val = smokeData() + "/val.h5";
  c.body.model_dir = test::smallBodyDir();
  c.output_dir = test::scratchDir("train_reg");
  TrainFlags q;
  q.quiet = true;
  TrainResult r = trainRegressor(c, q);
  auto mm = valColumn(r.log_csv, "val_marker_mm");
  auto loss = valColumn(r.log_csv, "val_loss");
  EXPECT_LT(loss.back(), 0.5 * loss.front());
  EXPECT_LT(mm.back(), 40.0) << "mean marker error on held-out motion, mm";
}

// The pose term (ours) pulls the regressed pose toward the data's: the logged joint-angle
// error on held-out motion ends lower with it than without, from the same seed, at the
// same marker error (the markers alone leave the angles free).
TEST(Train, RegressorPoseTermLowersTheJointAngleError) {
  TrainFlags q;
  q.quiet = true;
  std::vector<double> deg[2], mm[2];
  for (int k = 0; k < 2; ++k) {
    TrainRegressorConfig c = loadTrainRegressorConfig(smokeConfig("regressor_male_smoke.yaml"));
    c.data.train = smokeData() + "/train.h5";
    c.data.val = smokeData() + "/val.h5";
    c.body.model_dir = test::smallBodyDir();
    c.optim.num_epochs = 12;
    c.optim.num_epochs_fix = 8;
    c.weight_pose = k ? 0.1 : 0.0;
    c.output_dir = test::scratchDir(k ? "train_reg_pose" : "train_reg_nopose");
    TrainResult r = trainRegressor(c, q);
    deg[k] = valColumn(r.log_csv, "val_pose_deg");
    mm[k] = valColumn(r.log_csv, "val_marker_mm");
  }
  ASSERT_EQ(deg[0].size(), 12u);
  EXPECT_GT(deg[0].back(), 0.0);
  EXPECT_LT(deg[1].back(), 0.8 * deg[0].back()) << deg[1].back() << " vs " << deg[0].back();
  EXPECT_LT(mm[1].back(), 1.1 * mm[0].back()) << mm[1].back() << " vs " << mm[0].back();
}

TEST(Train, PosePriorSmokeLowersValidationLoss) {
  TrainPosePriorConfig c = loadTrainPosePriorConfig(smokeConfig("poseprior_smoke.yaml"));
  c.data.train = smokeData() + "/train.h5";
  c.data.val = smokeData() + "/val.h5";
  c.output_dir = test::scratchDir("train_pp");
  TrainFlags q;
  q.quiet = true;
  TrainResult r = trainPosePrior(c, q);
  auto val = valColumn(r.log_csv, "val_loss");
  EXPECT_LT(val.back(), 0.7 * val.front());
  // Better than the trivial prior that returns the mean training pose.
  PrimitiveDataset tr(c.data.train), va(c.data.val);
  std::vector<int64_t> ti(tr.size()), vi(va.size());
  std::iota(ti.begin(), ti.end(), 0);
  std::iota(vi.begin(), vi.end(), 0);
  auto mean = tr.get(ti).params.narrow(2, 6, 63).reshape({-1, 63}).mean(0);
  auto vp = va.get(vi).params.narrow(2, 6, 63).reshape({-1, 63});
  const double baseline = (vp - mean).abs().mean().item<double>();
  EXPECT_LT(valColumn(r.log_csv, "val_rec").back(), 0.6 * baseline);
}

TEST(Train, ResumeEqualsAnUninterruptedRun) {
  TrainFlags q;
  q.quiet = true;
  TrainPredictorConfig a = smokePredictor(test::scratchDir("resume_a"));
  a.optim.num_epochs = 4;
  a.optim.save_every = 1;
  TrainPredictorConfig b = a;
  b.output_dir = test::scratchDir("resume_b");
  trainPredictor(a, q);
  TrainFlags stop = q;
  stop.stop_after = 2;  // as if killed after epoch 2
  trainPredictor(b, stop);
  TrainFlags resume = q;
  resume.resume = true;
  TrainResult rb = trainPredictor(b, resume);
  EXPECT_EQ(rb.epochs_run, 2);
  auto ma = buildPredictor(a, 67, 10), mb = buildPredictor(b, 67, 10);
  loadCheckpoint(a.output_dir + "/checkpoints/last.pt", *ma, nullptr, "predictor");
  loadCheckpoint(b.output_dir + "/checkpoints/last.pt", *mb, nullptr, "predictor");
  auto pa = ma->parameters(), pb = mb->parameters();
  ASSERT_EQ(pa.size(), pb.size());
  for (size_t i = 0; i < pa.size(); ++i) EXPECT_TRUE(at::allclose(pa[i], pb[i], 1e-5, 1e-6)) << i;
  EXPECT_EQ(valColumn(a.output_dir + "/log.csv", "val_loss").size(),
            valColumn(b.output_dir + "/log.csv", "val_loss").size());
}

// The decoder's GRU cell, written out with its constant input parts multiplied once,
// against LibTorch's own cell on the same weights; and several latents per seed give the
// rows of the seed repeated.
TEST(Train, PredictorDecodeMatchesTheGruCellAndRunsOfLatents) {
  torch::manual_seed(4);
  TrainPredictorConfig pc = smokePredictor(test::scratchDir("decode_ref"));
  auto p = buildPredictor(pc, 67, 10);
  torch::NoGradGuard ng;
  auto x = torch::randn({3, 1, 201}), z = torch::randn({6, pc.z_dim});
  auto prm = p->named_parameters();
  auto mods = p->named_children();
  auto seq = [&](const std::string& n) { return mods[n]->as<torch::nn::Sequential>(); };
  auto xr = x.repeat_interleave(2, 0);
  // The reference: hx from the seed encoder, then at::gru_cell frame by frame.
  auto hx = std::get<1>(mods["x_enc"]->as<torch::nn::GRU>()->forward(xr)).squeeze(0);
  auto h = seq("drnn_mlp")->forward(hx);
  auto prev = xr.select(1, 0);
  std::vector<at::Tensor> frames;
  for (int64_t t = 0; t < p->options.t_pred(); ++t) {
    h = at::gru_cell(torch::cat({hx, z, prev}, -1), h, prm["d_rnn.weight_ih"],
                     prm["d_rnn.weight_hh"], prm["d_rnn.bias_ih"], prm["d_rnn.bias_hh"]);
    auto y = mods["d_out"]->as<torch::nn::Linear>()->forward(seq("d_mlp")->forward(h)) + prev;
    frames.push_back(y);
    prev = y;
  }
  auto ref = torch::stack(frames, 1);
  EXPECT_TRUE(at::allclose(p->decode(xr, z), ref, 1e-5, 1e-5));
  EXPECT_TRUE(at::allclose(p->decode(x, z), ref, 1e-5, 1e-5));  // 2 latents per seed
  EXPECT_THROW(p->decode(torch::randn({4, 1, 201}), z), CheckError);
}

// The regressor runs its blocks in place without gradients (synthesis): same result as
// the autograd path that training differentiates, and the inputs are left as they were.
TEST(Train, RegressorInPlacePathMatchesTheAutogradOne) {
  torch::manual_seed(5);
  BodyRegressor r(BodyRegressorOptions().h_dim(32).n_blocks(3).n_recur(3));
  auto x = torch::randn({7, 201}), b = torch::randn({7, 10});
  const auto x0 = x.clone(), b0 = b.clone();
  auto with_grad = r->forward(x, b);
  ASSERT_TRUE(with_grad.requires_grad());
  torch::NoGradGuard ng;
  auto in_place = r->forward(x, b);
  EXPECT_TRUE(at::allclose(in_place, with_grad.detach(), 1e-5, 1e-6));
  EXPECT_TRUE(at::equal(x, x0) && at::equal(b, b0));
}

TEST(Train, SaveLoadGivesIdenticalForward) {
  const std::string dir = test::scratchDir("save_load");
  torch::manual_seed(1);
  TrainPredictorConfig pc = smokePredictor(dir);
  auto a = buildPredictor(pc, 67, 10);
  torch::manual_seed(2);
  auto b = buildPredictor(pc, 67, 10);
  saveCheckpoint(dir + "/p.pt", "predictor", *a, nullptr, 1, 0, "x");
  loadCheckpoint(dir + "/p.pt", *b, nullptr, "predictor");
  auto x = torch::randn({3, 1, 201}), z = torch::randn({3, 8});
  EXPECT_TRUE(at::equal(a->decode(x, z), b->decode(x, z)));
  TrainRegressorConfig rc;
  rc.h_dim = 32;
  rc.n_blocks = 2;
  auto ra = buildRegressor(rc, 67), rb = buildRegressor(rc, 67);
  saveCheckpoint(dir + "/r.pt", "regressor", *ra, nullptr, 1, 0, "x");
  loadCheckpoint(dir + "/r.pt", *rb, nullptr, "regressor");
  auto m = torch::randn({5, 201}), be = torch::randn({5, 10});
  EXPECT_TRUE(at::equal(ra->forward(m, be), rb->forward(m, be)));
  TrainPosePriorConfig ppc;
  ppc.h_dim = 32;
  ppc.z_dim = 4;
  auto pa = buildPosePrior(ppc), pb = buildPosePrior(ppc);
  pa->setNormalization(torch::full({63}, 0.1), torch::full({63}, 2.0));
  saveCheckpoint(dir + "/pp.pt", "poseprior", *pa, nullptr, 1, 0, "x");
  loadCheckpoint(dir + "/pp.pt", *pb, nullptr, "poseprior");
  auto zz = torch::randn({4, 4});
  EXPECT_TRUE(at::equal(pa->decode(zz), pb->decode(zz)));  // normalisation travels too
  // The wrong kind or a missing file is a clear error.
  EXPECT_THROW(loadCheckpoint(dir + "/pp.pt", *ra, nullptr, "regressor"), IoError);
  EXPECT_THROW(loadCheckpoint(dir + "/none.pt", *ra), IoError);
}

// data.fast_speed / fast_repeat: rows whose pelvis moves at least that fast count that many
// times; the speeds are the pelvis's horizontal displacement over the window's duration,
// computed here again from the rows themselves.
TEST(Train, FastRowsAreRepeated) {
  const std::string a = smokeData() + "/train.h5";
  const PrimitiveDataset da(a);
  const std::vector<float> speed = da.pelvisSpeeds();
  ASSERT_EQ(static_cast<int64_t>(speed.size()), da.size());
  for (int64_t r : {int64_t{0}, da.size() / 2, da.size() - 1}) {
    const auto j = da.get({r}).joints[0];  // [F,22,3]
    const double dx = (j[da.frames() - 1][0][0] - j[0][0][0]).item<double>();
    const double dy = (j[da.frames() - 1][0][1] - j[0][0][1]).item<double>();
    EXPECT_NEAR(speed[r], std::hypot(dx, dy) * 40.0 / (da.frames() - 1), 1e-4) << r;
  }
  std::vector<float> sorted = speed;
  std::sort(sorted.begin(), sorted.end());
  const float median = sorted[sorted.size() / 2];
  int64_t fast = 0;
  for (float s : speed) fast += s >= median;
  PrimitiveSet::Part p{a, 1.0, median, 3};
  const PrimitiveSet set({p});
  EXPECT_EQ(set.size(), da.size() + 2 * fast);
  // The rows of a fast one repeat in place: the first fast row is rows k, k+1, k+2.
  int64_t k = 0;
  while (speed[k] < median) ++k;
  const auto m = set.get({k, k + 1, k + 2}).markers;
  EXPECT_TRUE(at::equal(m[0], m[1]));
  EXPECT_TRUE(at::equal(m[0], m[2]));
  EXPECT_TRUE(at::equal(m[0], da.get({k}).markers[0]));
  EXPECT_EQ(PrimitiveSet({{a, 1.0, 0, 3}}).size(), da.size());  // 0: off
}

// data.mix: further files beside `train`, each with round(weight x size) rows an epoch;
// a batch across files holds exactly the rows asked for, in the asked order.
TEST(Train, MixedTrainingFilesKeepRowsAndWeights) {
  const std::string a = smokeData() + "/train.h5", b = smokeData() + "/val.h5";
  const PrimitiveDataset da(a), db(b);
  ASSERT_GT(db.size(), 3);
  PrimitiveSet set({{a, 1.0}, {b, 0.5}});
  const int64_t nb = std::llround(0.5 * db.size());
  ASSERT_EQ(set.size(), da.size() + nb);
  // Rows da.size().. are the evenly spaced half of b: row k -> k * size / n.
  const std::vector<int64_t> ask = {da.size() + 1, 0, da.size() + nb - 1, 2};
  PrimitiveBatch got = set.get(ask);
  const std::vector<std::pair<const PrimitiveDataset*, int64_t>> want = {
      {&db, 1 * db.size() / nb}, {&da, 0}, {&db, (nb - 1) * db.size() / nb}, {&da, 2}};
  for (size_t i = 0; i < ask.size(); ++i) {
    PrimitiveBatch w = want[i].first->get({want[i].second});
    EXPECT_TRUE(at::equal(got.markers[i], w.markers[0])) << i;
    EXPECT_TRUE(at::equal(got.params[i], w.params[0])) << i;
    EXPECT_TRUE(at::equal(got.gender[i], w.gender[0])) << i;
  }
  // Weight above 1 repeats rows; a single file is the file itself.
  EXPECT_EQ(PrimitiveSet({{b, 2.0}}).size(), 2 * db.size());
  EXPECT_EQ(PrimitiveSet({{a, 1.0}}).size(), da.size());
  // The config reads the list with paths relative to the config file; bad weights name
  // the key.
  const std::string dir = test::scratchDir("train_mix");
  std::ofstream(dir + "/m.yaml") << "data:\n  train: a.h5\n  val: b.h5\n  mix:\n"
                                    "    - {file: sub/c.h5, weight: 0.25}\noutput_dir: o\n";
  TrainPredictorConfig c = loadTrainPredictorConfig(dir + "/m.yaml");
  ASSERT_EQ(c.data.mix.size(), 1u);
  EXPECT_EQ(fs::path(c.data.mix[0].file), fs::path(dir) / "sub/c.h5");
  EXPECT_DOUBLE_EQ(c.data.mix[0].weight, 0.25);
  EXPECT_NE(toYaml(c).find("weight: 0.25"), std::string::npos);
  std::ofstream(dir + "/w.yaml") << "data:\n  train: a.h5\n  val: b.h5\n  mix:\n"
                                    "    - {file: c.h5, weight: 0}\noutput_dir: o\n";
  try {
    loadTrainPredictorConfig(dir + "/w.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("data.mix[0].weight"), std::string::npos) << e.what();
  }
  // A training on the mix runs.
  TrainPredictorConfig t = smokePredictor(test::scratchDir("train_mix_run"));
  t.data.mix = {{b, 0.5}};
  t.optim.num_epochs = 1;
  t.optim.num_epochs_fix = 0;
  TrainFlags q;
  q.quiet = true;
  EXPECT_EQ(trainPredictor(t, q).epochs_run, 1);
}

TEST(Train, BadConfigsAndMissingDataAreClearErrors) {
  const std::string dir = test::scratchDir("train_cfg");
  std::ofstream(dir + "/p.yaml") << "data:\n  train: a.h5\n  val: b.h5\noutput_dir: o\n"
                                    "model:\n  t_his: 1\n  h_dimm: 3\n";
  try {
    loadTrainPredictorConfig(dir + "/p.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("model.h_dimm"), std::string::npos) << e.what();
  }
  std::ofstream(dir + "/q.yaml") << "data:\n  train: missing.h5\n  val: b.h5\noutput_dir: o\n";
  auto c = loadTrainPredictorConfig(dir + "/q.yaml");
  try {
    trainPredictor(c);
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.h5"), std::string::npos) << e.what();
  }
  std::ofstream(dir + "/r.yaml") << "data:\n  train: a.h5\n  val: b.h5\noutput_dir: o\n"
                                    "model:\n  t_his: 3\n";
  EXPECT_THROW(loadTrainPredictorConfig(dir + "/r.yaml"), ConfigError);
}

// ---- data-parallel training (issue 16; loopback, bounded time) ----------------------

namespace dp {

const std::string kCli = GAMMA_CLI_PATH;

// A predictor smoke config written to `dir`/cfg.yaml: 2 epochs of batch 16 (about 12
// steps each), rollout off, seeded.
std::string writeConfig(const std::string& dir, int epochs = 2) {
  TrainPredictorConfig c = smokePredictor(dir + "/out", 2);
  c.optim.num_epochs = epochs;
  // Adam turns gradients near zero into steps of up to the learning rate, so float noise
  // from another summation order grows with it: a small rate keeps the comparison sharp.
  c.optim.batch_size = 48;  // 4 steps per epoch
  c.optim.learning_rate = 1e-4;
  c.optim.num_epochs_fix = 1;
  c.optim.save_every = 1;
  std::ofstream(dir + "/cfg.yaml") << toYaml(c);
  return dir + "/cfg.yaml";
}

std::vector<at::Tensor> weights(const std::string& checkpoint) {
  TrainPredictorConfig c = smokePredictor("unused", 2);
  auto m = buildPredictor(c, 67, 10);
  loadCheckpoint(checkpoint, *m, nullptr, "predictor");
  std::vector<at::Tensor> w;
  for (auto& p : m->parameters()) w.push_back(p.detach().clone());
  return w;
}

// Largest |a - b| over all weights.
double maxDiff(const std::vector<at::Tensor>& a, const std::vector<at::Tensor>& b) {
  EXPECT_EQ(a.size(), b.size());
  double d = 0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i)
    d = std::max(d, (a[i] - b[i]).abs().max().item<double>());
  return d;
}

std::string env(int world, int rank, int port) {
  return "OPENBLAS_NUM_THREADS=1 WORLD_SIZE=" + std::to_string(world) +
         " RANK=" + std::to_string(rank) +
         " MASTER_ADDR=127.0.0.1 MASTER_PORT=" + std::to_string(port) + " ";
}

}  // namespace dp

// A module with a parameter that the forward below never uses.
struct TwoLayers : torch::nn::Module {
  TwoLayers() {
    a = register_module("a", torch::nn::Linear(8, 32));
    b = register_module("b", torch::nn::Linear(32, 32));
    c = register_module("c", torch::nn::Linear(32, 4));
    unused = register_parameter("unused", torch::zeros({3}));
  }
  at::Tensor forward(const at::Tensor& x) { return c(torch::relu(b(torch::relu(a(x))))); }
  torch::nn::Linear a{nullptr}, b{nullptr}, c{nullptr};
  at::Tensor unused;
};

TEST(DataParallel, GradientReducerSlicesOneBufferAndStartsBucketsDuringBackward) {
  // One process (the all-reduces are no-ops): the gradients through the reducer are
  // autograd's, in one buffer, and buckets start from the hooks while backward runs.
  torch::manual_seed(0);
  TwoLayers net;
  const auto x = torch::randn({5, 8});
  net.forward(x).pow(2).sum().backward();
  std::vector<at::Tensor> ref;
  for (auto& p : net.parameters())
    ref.push_back(p.grad().defined() ? p.grad().clone() : at::zeros_like(p));  // unused: 0
  for (auto& p : net.parameters()) p.mutable_grad() = at::Tensor();
  GradientReducer r(net, 2, 1024);  // 1 KiB: each 32x32 weight alone in its bucket
  EXPECT_GE(r.numBuckets(), 4);
  for (int step = 0; step < 2; ++step) {  // the second step must not add to the first
    std::vector<std::pair<std::string, double>> v = {{"a", 1.5}, {"b", -2.0}};
    r.begin(v);
    net.forward(x).pow(2).sum().backward();
    v[0].second = v[1].second = 0;
    r.finish(&v);
    EXPECT_EQ(v[0].second, 1.5);
    EXPECT_EQ(v[1].second, -2.0);
    const auto params = net.parameters();
    for (size_t i = 0; i < params.size(); ++i) {
      EXPECT_TRUE(at::equal(params[i].grad(), ref[i])) << i;
      EXPECT_EQ(params[i].grad().storage().data(), params[0].grad().storage().data());
    }
    // A module's own parameters come before its children's: the unused one is last in
    // the buffer, so every bucket but the last starts during backward, that one in finish().
    EXPECT_EQ(r.startedDuringBackward(), r.numBuckets() - 1);
  }
  // Without the unused parameter in the first bucket, buckets start during backward.
  TwoLayers used;
  GradientReducer r2(*used.c, 0, 1024);
  GradientReducer r3(*used.b, 0, 1024);
  r2.begin();
  r3.begin();
  used.forward(x).sum().backward();
  r2.finish();
  r3.finish();
  EXPECT_EQ(r2.startedDuringBackward(), r2.numBuckets());
  EXPECT_EQ(r3.startedDuringBackward(), r3.numBuckets());
}

TEST(DataParallel, ShardsSplitTheGlobalBatchContiguously) {
  // One process is rank 0 of 1: the whole batch.
  auto s = dist::shardOf(17);
  EXPECT_EQ(s.begin, 0);
  EXPECT_EQ(s.size, 17);
  EXPECT_EQ(s.total, 17);
  // Outside a group, shardMean is the identity and the noise is plain randn.
  auto m = at::tensor({0.25});
  {
    dist::ShardScope scope(s);
    EXPECT_TRUE(at::equal(dist::shardMean(m), m));
    at::manual_seed(4);
    auto a = dist::shardRandn({17, 3});
    at::manual_seed(4);
    EXPECT_TRUE(at::equal(a, at::randn({17, 3})));
  }
}

TEST(DataParallel, TwoRanksTrainTheWeightsOfOneAndResumeOnOne) {
  const std::string one = test::scratchDir("dp_one"), two = test::scratchDir("dp_two");
  const std::string envr = test::scratchDir("dp_env"), res = test::scratchDir("dp_resume");
  std::string out;
  // One rank, the reference.
  ASSERT_EQ(test::runCommand("OPENBLAS_NUM_THREADS=1 " + dp::kCli +
                                 " train predictor --quiet --config " + dp::writeConfig(one),
                             &out),
            0)
      << out;
  // The same global batch on two local ranks, the gradients in buckets of 4 KiB (many
  // all-reduces started from backward's hooks; the runs below use the default size).
  ASSERT_EQ(
      test::runCommand("OPENBLAS_NUM_THREADS=1 GAMMA_DIST_BUCKET_KB=4 " + dp::kCli +
                           " train predictor --quiet --nproc 2 --config " + dp::writeConfig(two),
                       &out),
      0)
      << out;
  EXPECT_NE(out.find("data parallel: 2 ranks"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(two + "/out/rank-1.log"));
  const auto w1 = dp::weights(one + "/out/checkpoints/last.pt");
  const auto w2 = dp::weights(two + "/out/checkpoints/last.pt");
  // Stated tolerance: float sums in another order over 8 Adam steps (measured 1.2e-6).
  EXPECT_LT(dp::maxDiff(w1, w2), 1e-5);
  EXPECT_GT(dp::maxDiff(w1, dp::weights(two + "/out/checkpoints/epoch-0001.pt")), 1e-4);
  // Two ranks started by hand under torchrun's variables: the same job, bit for bit.
  const int port = dist::freeLoopbackPort();
  const std::string cfg = dp::writeConfig(envr);
  ASSERT_EQ(test::runCommand(
                "(" + dp::env(2, 1, port) + dp::kCli + " train predictor --quiet --config " + cfg +
                    " & " + dp::env(2, 0, port) + dp::kCli + " train predictor --quiet --config " +
                    cfg + "; r=$?; wait; " + "exit $r)",
                &out),
            0)
      << out;
  EXPECT_EQ(dp::maxDiff(w2, dp::weights(envr + "/out/checkpoints/last.pt")), 0.0);
  // Killed after epoch 1 of 2 on two ranks, resumed on one: the two-rank result again.
  const std::string rcfg = dp::writeConfig(res);
  ASSERT_EQ(
      test::runCommand("OPENBLAS_NUM_THREADS=1 " + dp::kCli +
                           " train predictor --quiet --nproc 2 --stop-after 1 --config " + rcfg,
                       &out),
      0)
      << out;
  ASSERT_EQ(test::runCommand("OPENBLAS_NUM_THREADS=1 " + dp::kCli +
                                 " train predictor --quiet --resume --config " + rcfg,
                             &out),
            0)
      << out;
  EXPECT_LT(dp::maxDiff(w2, dp::weights(res + "/out/checkpoints/last.pt")), 1e-5);
  EXPECT_EQ(valColumn(res + "/out/log.csv", "val_loss").size(), 2u);
}

TEST(DataParallel, AMissingOrDeadRankEndsTheJobWithAnError) {
  const std::string dir = test::scratchDir("dp_dead");
  const std::string cfg = dp::writeConfig(dir, 400);
  std::string out;
  // Rank 1 never comes: rank 0 gives up after the timeout with a message, no hang.
  const int port = dist::freeLoopbackPort();
  EXPECT_NE(test::runCommand(dp::env(2, 0, port) + "GAMMA_DIST_TIMEOUT=3 timeout 60 " + dp::kCli +
                                 " train predictor --quiet --config " + cfg,
                             &out),
            0);
  EXPECT_NE(out.find("rank 0 of 2"), std::string::npos) << out;
  EXPECT_NE(out.find("3 s"), std::string::npos) << out;
  EXPECT_EQ(out.find("frame #"), std::string::npos) << out;  // no C++ backtrace for users
  // Rank 1 killed mid-run: rank 0 stops with an error well inside its timeout.
  const int port2 = dist::freeLoopbackPort();
  const std::string script =
      "(" + dp::env(2, 1, port2) + "GAMMA_DIST_TIMEOUT=60 " + dp::kCli +
      " train predictor --quiet --config " + cfg + " > " + dir + "/r1.log 2>&1 & p1=$!; " +
      dp::env(2, 0, port2) + "GAMMA_DIST_TIMEOUT=60 timeout 120 " + dp::kCli +
      " train predictor --config " + cfg + " > " + dir + "/r0.log 2>&1 & p0=$!; " +
      "for i in $(seq 1 600); do grep -q 'epoch 1/' " + dir +
      "/r0.log 2>/dev/null && break; sleep 0.1; done; kill -9 $p1; wait $p0; r=$?; cat " + dir +
      "/r0.log; exit $r)";
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_NE(test::runCommand(script, &out), 0);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 100);
  EXPECT_NE(out.find("failed on rank 0 of 2"), std::string::npos) << out;
  // --nproc: a rank that fails takes the job down, the launcher names it.
  std::ofstream(dir + "/bad.yaml")
      << "data:\n  train: " << dir << "/missing.h5\n  val: x.h5\noutput_dir: " << dir << "/o\n";
  EXPECT_EQ(
      test::runCommand(
          dp::kCli + " train predictor --quiet --nproc 2 --config " + dir + "/bad.yaml", &out),
      1);
  EXPECT_NE(out.find("failed"), std::string::npos) << out;
  EXPECT_NE(out.find("missing.h5"), std::string::npos) << out;
}

}  // namespace
}  // namespace gm
