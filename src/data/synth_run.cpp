// `gamma data synth`: runs the procedural generator over the configured subsets, in
// parallel, and reports the foot-contact statistics of what it wrote.
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "body/body_loading.h"
#include "core/error.h"
#include "core/fs.h"
#include "core/progress.h"
#include "data/procedural.h"

namespace fs = std::filesystem;

namespace gm {

SynthReport runDataSynth(const DataSynthConfig& c) {
  std::map<Gender, std::unique_ptr<BodyModel>> models;
  for (Gender g : {Gender::Male, Gender::Female, Gender::Neutral}) {
    const bool wanted = c.gender == "random" ? g != Gender::Neutral : parseGender(c.gender) == g;
    if (wanted) models[g] = std::make_unique<BodyModel>(loadBodyModel(c.body, g));
  }
  const MarkerSet markers = loadMarkerSet(c.markers, models.begin()->second->numVertices());

  struct Job {
    std::string subset, file;
    uint64_t seed;
  };
  std::vector<Job> jobs;
  for (size_t si = 0; si < c.subsets.size(); ++si) {
    const auto& [name, count] = c.subsets[si];
    ensureDirectory((fs::path(c.output_dir) / name).string());
    for (int k = 0; k < count; ++k) {
      char fn[32];
      std::snprintf(fn, sizeof(fn), "seq_%05d.npz", k);
      // One RNG stream per sequence: results do not depend on the worker count.
      std::seed_seq ss{c.seed, static_cast<uint64_t>(si), static_cast<uint64_t>(k)};
      std::mt19937_64 r(ss);
      jobs.push_back({name, (fs::path(c.output_dir) / name / fn).string(), r()});
    }
  }
  const int64_t N = static_cast<int64_t>(jobs.size());
  std::vector<GaitStats> stats(N);
  std::atomic<int64_t> next{0}, done{0}, frames{0};
  std::mutex mu;
  std::string error;
  LocomotionOptions lo;
  lo.duration = c.duration;
  lo.fps = c.fps;
  lo.speed_min = c.speed_min;
  lo.speed_max = c.speed_max;
  Progress progress("synth", N, "frames");
  auto work = [&] {
    for (int64_t i; (i = next++) < N;) {
      try {
        std::mt19937_64 rng(jobs[i].seed);
        Gender g = c.gender == "random" ? (rng() % 2 ? Gender::Female : Gender::Male)
                                        : parseGender(c.gender);
        std::normal_distribution<float> n(0.f, 1.f);
        std::vector<float> betas(c.body.num_betas);
        for (auto& b : betas) b = std::clamp(static_cast<float>(c.betas_std) * n(rng), -2.5f, 2.5f);
        Locomotion loco = synthesizeLocomotion(*models.at(g), g, betas, lo, rng);
        loco.seq.source = jobs[i].file;
        loco.seq.subset = jobs[i].subset;
        writeAmassSmplx(jobs[i].file, loco.seq);
        stats[i] = measureGait(*models.at(g), loco, markers);
        stats[i].stance_speeds.shrink_to_fit();
        frames += loco.seq.frames;
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lk(mu);
        if (error.empty()) error = jobs[i].file + ": " + e.what();
      }
      int64_t d = ++done;
      std::lock_guard<std::mutex> lk(mu);
      progress.update(d, static_cast<double>(frames));
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < c.workers; ++t) pool.emplace_back(work);
  for (auto& t : pool) t.join();
  progress.finish();
  if (!error.empty()) throw IoError(error);

  SynthReport rep;
  rep.sequences = N;
  rep.frames = frames;
  rep.stats = mergeGait(stats);
  rep.output_dir = c.output_dir;
  rep.seconds = progress.elapsedSeconds();
  rep.report_json = (fs::path(c.output_dir) / "synth_report.json").string();
  rep.config_yaml = (fs::path(c.output_dir) / "synth.config.yaml").string();
  const GaitStats& g = rep.stats;
  nlohmann::json j = {{"sequences", rep.sequences},
                      {"frames", rep.frames},
                      {"fps", c.fps},
                      {"stance_foot_marker_speed_mps",
                       {{"mean", g.stance_speed_mean},
                        {"p95", g.stance_speed_p95},
                        {"max", g.stance_speed_max},
                        {"samples", g.stance_samples}}},
                      {"lowest_foot_marker_height_m",
                       {{"mean", g.lowest_mean}, {"min", g.lowest_min}, {"max", g.lowest_max}}},
                      {"pelvis_height_m", {{"min", g.pelvis_min}, {"max", g.pelvis_max}}},
                      {"max_leg_extension", g.max_leg_extension},
                      {"min_pelvis_height_ratio", g.min_pelvis_ratio},
                      {"seconds", rep.seconds}};
  writeFileAtomic(rep.report_json, j.dump(2) + "\n");
  writeFileAtomic(rep.config_yaml, toYaml(c));
  return rep;
}

std::string formatSynthReport(const SynthReport& r) {
  const GaitStats& g = r.stats;
  char buf[1024];
  std::snprintf(buf, sizeof(buf),
                "wrote %lld sequences (%lld frames) to %s in %.1f s\n"
                "  stance-foot marker speed [m/s]: mean %.4f, p95 %.4f, max %.4f (%lld samples)\n"
                "  lowest foot marker height [m]:  mean %.4f, min %.4f, max %.4f\n"
                "  pelvis height [m]: %.3f..%.3f (lowest %.2f of straight-leg height); max leg "
                "extension %.3f of leg length\n"
                "report %s, resolved config %s\n",
                static_cast<long long>(r.sequences), static_cast<long long>(r.frames),
                r.output_dir.c_str(), r.seconds, g.stance_speed_mean, g.stance_speed_p95,
                g.stance_speed_max, static_cast<long long>(g.stance_samples), g.lowest_mean,
                g.lowest_min, g.lowest_max, g.pelvis_min, g.pelvis_max, g.min_pelvis_ratio,
                g.max_leg_extension, r.report_json.c_str(), r.config_yaml.c_str());
  return buf;
}

}  // namespace gm
