// Synthesis throughput: body-seconds of motion per wall second for B bodies, without
// search and with the 32-child greedy (K = 1) search, and the share of time per stage.
// Networks have the paper's architecture (weights do not change the cost) on the
// default synthetic body. Run: build/gamma_bench --benchmark_filter=Synth
#include <ATen/ATen.h>
#include <ATen/Parallel.h>
#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include <filesystem>
#include <memory>

#include "body/body_config.h"
#include "body/marker_set.h"
#include "body/synth_body.h"
#include "core/npy.h"
#include "infer/infer_config.h"
#include "infer/latent.h"
#include "infer/models.h"
#include "infer/start.h"
#include "infer/synthesizer.h"
#include "train/train_config.h"
#include "train/trainers.h"

namespace {

gm::InferenceModels& models() {
  static std::unique_ptr<gm::InferenceModels> m = [] {
    at::set_num_threads(1);
    auto dir = std::filesystem::temp_directory_path() / "gamma_bench_synth";
    std::filesystem::create_directories(dir);
    const std::string d = dir.string();
    gm::SynthBodyOptions o;  // default: about 10,000 vertices
    gm::writeNpz(d + "/SMPLX_MALE.npz", gm::makeSynthBody(gm::Gender::Male, o).arrays, false);
    gm::saveMarkerSet(d + "/markers.json", gm::synthMarkerSet(o));
    torch::manual_seed(0);
    gm::ModelsConfig mc;
    for (int t : {1, 2}) {
      gm::TrainPredictorConfig c;  // paper defaults
      c.t_his = t;
      c.data.train = d + "/unused.h5";
      c.data.val = d + "/unused.h5";
      c.output_dir = d;
      auto p = gm::buildPredictor(c, 67, 10);
      const std::string path = d + "/p" + std::to_string(t) + ".pt";
      gm::saveCheckpoint(path, "predictor", *p, nullptr, 0, 0, gm::toYaml(c));
      (t == 1 ? mc.predictor_1f : mc.predictor_2f) = path;
    }
    gm::TrainRegressorConfig rc;
    rc.data.train = d + "/unused.h5";
    rc.data.val = d + "/unused.h5";
    rc.body.model_dir = d;
    rc.output_dir = d;
    auto r = gm::buildRegressor(rc, 67);
    mc.regressor_male = d + "/r.pt";
    gm::saveCheckpoint(mc.regressor_male, "regressor", *r, nullptr, 0, 0, gm::toYaml(rc));
    gm::TrainPosePriorConfig pc;
    pc.data = rc.data;
    pc.output_dir = d;
    auto pp = gm::buildPosePrior(pc);
    pp->setNormalization(at::zeros({63}), at::full({63}, 0.1));
    mc.pose_prior = d + "/prior.pt";
    gm::saveCheckpoint(mc.pose_prior, "poseprior", *pp, nullptr, 0, 0, gm::toYaml(pc));
    gm::BodyModelConfig bc;
    bc.model_dir = d;
    return std::make_unique<gm::InferenceModels>(
        gm::InferenceModels::load(mc, bc, d + "/markers.json", true));
  }();
  return *m;
}

// Arguments: bodies, children per node (1 = no search), synthesis workers.
void BM_Synth(benchmark::State& st) {
  auto& m = models();
  const int64_t B = st.range(0);
  gm::SearchConfig search;
  search.children = static_cast<int>(st.range(1));
  gm::StartBodies sb = gm::makeStartBodies(m, gm::StartConfig{}, 0, 0, B);
  gm::SynthesisConfig syn;
  syn.workers = static_cast<int>(st.range(2));
  gm::Synthesizer s(m, syn, search, /*record_markers=*/false);
  s.start(sb);
  gm::GaussianLatent z(0);
  auto goal = at::zeros({B, 3});
  goal.select(1, 0).fill_(10.0);
  s.step(z, goal);  // the first (1-frame) primitive, outside the timing
  const auto t0 = s.timing();
  int64_t steps = 0;
  for (auto _ : st) {
    s.step(z, search.children > 1 ? goal : at::Tensor());
    ++steps;
  }
  const auto& t = s.timing();
  const double total = (t.predictor - t0.predictor) + (t.regressor - t0.regressor) +
                       (t.body - t0.body) + (t.blend - t0.blend) + (t.search - t0.search);
  // Each 2-frame primitive adds 8 frames = 0.2 s of motion per body.
  st.counters["body_s/s"] = benchmark::Counter(static_cast<double>(B) * 0.2,
                                               benchmark::Counter::kIsIterationInvariantRate);
  st.counters["pred%"] = 100 * (t.predictor - t0.predictor) / total;
  st.counters["regr%"] = 100 * (t.regressor - t0.regressor) / total;
  st.counters["body%"] = 100 * (t.body - t0.body) / total;
  st.counters["blend%"] = 100 * (t.blend - t0.blend) / total;
  st.counters["search%"] = 100 * (t.search - t0.search) / total;
}

}  // namespace

BENCHMARK(BM_Synth)
    ->ArgsProduct({{1, 8, 32, 128}, {1, 32}, {1}})
    ->Args({10, 32, 1})  // the scene population: 10 bodies, 16 children x 2 kept nodes
    ->Args({10, 32, 2})
    ->ArgNames({"bodies", "children", "workers"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);
