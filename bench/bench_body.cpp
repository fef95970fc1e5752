// Body-model benchmarks: the full mesh vs the marker-only path at GAMMA's search
// batch (32 candidates x 10 frames = 320 body-frames) on the default synthetic body.
// Run: build/gamma_bench --benchmark_filter=Body
#include <ATen/ATen.h>
#include <ATen/Parallel.h>
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>

#include "body/body_model.h"
#include "body/synth_body.h"
#include "core/npy.h"
#include "core/runtime.h"

namespace {

struct Fixture {
  std::unique_ptr<gm::BodyModel> model;
  std::vector<int64_t> markers;
};

Fixture& fixture() {
  static Fixture f = [] {
    at::set_num_threads(1);
    gm::SynthBodyOptions o;  // default: about 10,000 vertices
    auto dir = std::filesystem::temp_directory_path() / "gamma_bench_body";
    std::filesystem::create_directories(dir);
    auto path = (dir / "SMPLX_MALE.npz").string();
    gm::writeNpz(path, gm::makeSynthBody(gm::Gender::Male, o).arrays, false);
    Fixture fx;
    fx.model = std::make_unique<gm::BodyModel>(gm::BodyModel::load(path));
    fx.markers = gm::synthMarkerSet(o).vertex_ids;
    return fx;
  }();
  return f;
}

gm::BodyPose randomPose(int64_t n) {
  at::manual_seed(0);
  gm::BodyPose p;
  p.transl = at::randn({n, 3});
  p.global_orient = at::randn({n, 3}) * 0.3;
  p.body_pose = at::randn({n, 63}) * 0.2;
  p.left_hand = at::randn({n, 12}) * 0.2;
  p.right_hand = at::randn({n, 12}) * 0.2;
  return p;
}

void BM_BodyFullMesh(benchmark::State& st) {
  auto& f = fixture();
  const int64_t n = st.range(0);
  auto pose = randomPose(n);
  gm::BodyShape shape{at::randn({1, 10}), {}};
  at::NoGradGuard ng;
  for (auto _ : st) benchmark::DoNotOptimize(f.model->forward(shape, pose).vertices);
  st.counters["vertices"] = static_cast<double>(f.model->numVertices());
  st.counters["body_frames/s"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_BodyMarkerOnly(benchmark::State& st) {
  auto& f = fixture();
  const int64_t n = st.range(0);
  auto pose = randomPose(n);
  gm::BodyShape shape{at::randn({1, 10}), {}};
  at::NoGradGuard ng;
  auto cache = f.model->prepare(shape, f.markers);  // once per body, outside the loop
  for (auto _ : st) benchmark::DoNotOptimize(f.model->forwardSelected(cache, pose).vertices);
  st.counters["body_frames/s"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

BENCHMARK(BM_BodyFullMesh)->Arg(320)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_BodyMarkerOnly)->Arg(320)->Arg(2560)->Unit(benchmark::kMillisecond)->MinTime(2.0);
// BENCHMARK_MAIN, with the BLAS kernels named in the report's context.
int main(int argc, char** argv) {
  gm::keepFreedMemory();  // as gamma's main does
  benchmark::AddCustomContext("blas_kernels", gm::blasCoreName());
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
