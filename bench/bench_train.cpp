// Training-step benchmarks: one step of the body regressor's trainer (prepare the shapes,
// the regressor, the body model's marker path, L1 loss, backward, Adam) at the official
// batch of 16 primitives x 10 frames and at 8 (one rank's shard under 2-rank data
// parallelism), with the time of each phase; the second argument 0 drops the body model
// (a loss on the parameters), to tell its share. Synthetic markers: the cost does not
// depend on the values. Run: build/gamma_bench --benchmark_filter=Train
#include <ATen/ATen.h>
#include <benchmark/benchmark.h>
#include <torch/optim/adam.h>

#include <chrono>
#include <filesystem>
#include <memory>

#include "body/body_model.h"
#include "body/synth_body.h"
#include "core/npy.h"
#include "models/body_regressor.h"

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

void BM_TrainRegressorStep(benchmark::State& st) {
  at::set_num_threads(1);
  const int64_t B = st.range(0), F = 10;
  gm::SynthBodyOptions o;
  auto dir = std::filesystem::temp_directory_path() / "gamma_bench_train";
  std::filesystem::create_directories(dir);
  auto path = (dir / "SMPLX_MALE.npz").string();
  gm::writeNpz(path, gm::makeSynthBody(gm::Gender::Male, o).arrays, false);
  gm::BodyModel body = gm::BodyModel::load(path);
  auto ids = gm::synthMarkerSet(o).vertex_ids;
  const int64_t K = static_cast<int64_t>(ids.size());
  const gm::MarkerBasis basis = body.markerBasis(ids);  // once, as the trainer does
  torch::manual_seed(0);
  gm::BodyRegressor model(gm::BodyRegressorOptions().in_dim(K * 3));
  torch::optim::Adam adam(model->parameters(), torch::optim::AdamOptions(3e-4));
  auto markers = torch::randn({B * F, K * 3}) * 0.3;
  auto betas = torch::randn({B, 10});
  double t_fwd = 0, t_bwd = 0, t_opt = 0, t_prep = 0;
  for (auto _ : st) {
    auto t0 = Clock::now();
    adam.zero_grad();
    auto tp = Clock::now();
    gm::ShapeCache cache = body.prepare({betas, {}}, basis);
    t_prep += since(tp);
    auto params = model->forward(markers, betas.repeat_interleave(F, 0));
    auto loss = 0.01 * params.narrow(1, 69, 24).pow(2).mean();
    if (st.range(1)) {
      auto fk = body.forwardSelected(cache, gm::BodyPose::fromParams93(params)).vertices;
      loss = loss + (fk - markers.reshape({B * F, K, 3})).abs().mean();
    } else {
      loss = loss + params.abs().mean();
    }
    benchmark::DoNotOptimize(loss.item<double>());
    auto t1 = Clock::now();
    loss.backward();
    auto t2 = Clock::now();
    adam.step();
    t_fwd += std::chrono::duration<double>(t1 - t0).count();
    t_bwd += std::chrono::duration<double>(t2 - t1).count();
    t_opt += since(t2);
  }
  const double n = static_cast<double>(st.iterations());
  st.counters["fwd_ms"] = 1e3 * t_fwd / n;
  st.counters["prepare_ms"] = 1e3 * t_prep / n;
  st.counters["bwd_ms"] = 1e3 * t_bwd / n;
  st.counters["adam_ms"] = 1e3 * t_opt / n;
  st.counters["samples/s"] =
      benchmark::Counter(static_cast<double>(B), benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

BENCHMARK(BM_TrainRegressorStep)
    ->Args({16, 1})
    ->Args({8, 1})
    ->Args({16, 0})
    ->Args({8, 0})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3.0);
