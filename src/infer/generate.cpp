#include "infer/generate.h"

#include <torch/torch.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "core/dist.h"
#include "core/fs.h"
#include "core/layout.h"
#include "core/progress.h"
#include "infer/export.h"
#include "infer/glb.h"
#include "infer/latent.h"
#include "infer/models.h"
#include "infer/realism.h"
#include "infer/start.h"

namespace gm {

int64_t primitivesFor(double duration, bool use_2frame) {
  const int64_t frames = static_cast<int64_t>(std::ceil(duration * Synthesizer::kFps - 1e-9));
  const int64_t step = kPrimitiveFrames - (use_2frame ? 2 : 1);
  if (frames <= kPrimitiveFrames) return 1;
  return 1 + (frames - kPrimitiveFrames + step - 1) / step;
}

SynthesisRun synthesizeRandom(InferenceModels& models, const RandomSynthesis& rs) {
  const SynthesisConfig& syn = rs.synthesis;
  const int64_t n = rs.sequences, batch = rs.batch;
  const uint64_t seed = rs.seed;
  SynthesisRun r;
  const int64_t P = primitivesFor(rs.duration, syn.use_2frame);
  int64_t done = 0;
  dist::forOwnedBatches(n, batch, [&](int64_t bi, int64_t first, int64_t nb) {
    StartBodies sb = makeStartBodies(models, rs.start, seed, first, nb);
    const auto t0 = std::chrono::steady_clock::now();
    Synthesizer synth(models, syn, rs.search, rs.record_markers);
    synth.start(sb);
    GaussianLatent z(seed * 7919ull + static_cast<uint64_t>(bi) + 1, syn.latent_std);
    for (int64_t p = 0; p < P; ++p) {
      synth.step(z);
      if (rs.progress)
        rs.progress->update(done + (p + 1) * nb, r.body_seconds + (p + 1) * nb * 0.2);
    }
    auto seqs = synth.finish();
    r.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto& t = synth.timing();
    r.timing.predictor += t.predictor;
    r.timing.regressor += t.regressor;
    r.timing.body += t.body;
    r.timing.blend += t.blend;
    r.timing.search += t.search;
    for (size_t k = 0; k < seqs.size(); ++k) {
      r.body_seconds += seqs[k].params.size(0) / Synthesizer::kFps;
      r.sequences.push_back(std::move(seqs[k]));
      r.index.push_back(first + static_cast<int64_t>(k));
    }
    done += P * nb;
  });
  return r;
}

GenerateResult runGenerate(const GenerateConfig& c, bool quiet) {
  torch::NoGradGuard ng;
  InferenceModels models =
      InferenceModels::load(c.models, c.body, c.markers, c.start.source == "pose_prior");
  ensureDirectory(c.output_dir);
  const std::string yaml = toYaml(c);
  // Data parallel: every rank makes the batches b with b % world == rank and writes their
  // sequences' files (the same files one process writes); rank 0 writes the summary.
  const int rank = dist::rank(), world = dist::world();
  if (rank == 0) writeFileAtomic(c.output_dir + "/config.yaml", yaml);
  const int64_t P = primitivesFor(c.duration, c.synthesis.use_2frame);
  Progress prog("generate", P * c.num_sequences, "body-s");
  GenerateResult g;
  g.run = synthesizeRandom(models, {.synthesis = c.synthesis,
                                    .search = c.search,
                                    .start = c.start,
                                    .sequences = c.num_sequences,
                                    .duration = c.duration,
                                    .batch = c.batch,
                                    .seed = c.seed,
                                    .record_markers = true,
                                    .progress = quiet || rank > 0 ? nullptr : &prog});
  if (!quiet && rank == 0) prog.finish();

  // Per sequence: gender, frames, primitives, contact median, final pelvis xyz (summed
  // over ranks, each filling its own rows).
  auto rows = at::zeros({c.num_sequences, 7}, at::kDouble);
  ContactOptions co;
  for (size_t i = 0; i < g.run.sequences.size(); ++i) {
    const auto& s = g.run.sequences[i];
    const int64_t idx = g.run.index[i];
    char stem[64];
    std::snprintf(stem, sizeof(stem), "seq_%04lld", static_cast<long long>(idx));
    const std::string base = c.output_dir + "/" + stem;
    const BodyModel& bm = models.body(s.gender);
    if (c.write_npz) {
      writeAmassSmplx(base + ".npz", toMotionSequence(s, bm, base + ".npz"));
      g.files.push_back(base + ".npz");
    }
    if (c.write_details) {
      writeSequenceDetails(base + "_primitives.h5", s, models.markers(), yaml);
      g.files.push_back(base + "_primitives.h5");
    }
    if (c.write_glb) {
      writeGlb(base + ".glb", {GlbBody{&bm, s.betas, s.params, stem}}, {}, Synthesizer::kFps);
      g.files.push_back(base + ".glb");
    }
    auto contact = contactScore(s.prim_blended, 0.0, co);
    const auto q = quartiles(std::vector<double>(contact.data_ptr<float>(),
                                                 contact.data_ptr<float>() + contact.numel()));
    rows[idx][0] = static_cast<double>(static_cast<int>(s.gender));
    rows[idx][1] = static_cast<double>(s.params.size(0));
    rows[idx][2] = static_cast<double>(s.prim_params.size(0));
    rows[idx][3] = q.median;
    for (int k = 0; k < 3; ++k) rows[idx][4 + k] = s.params[-1][k].item<double>();
  }
  // Totals over ranks: motion and stage times summed, wall time the slowest rank's.
  auto sums = at::tensor({g.run.body_seconds, g.run.timing.predictor, g.run.timing.regressor,
                          g.run.timing.body, g.run.timing.blend, g.run.timing.search},
                         at::kDouble);
  auto wall = at::full({1}, g.run.seconds, at::kDouble);
  dist::allreduceSum(rows);
  dist::allreduceSum(sums);
  dist::allreduceMax(wall);
  g.total_sequences = c.num_sequences;
  g.total_body_seconds = sums[0].item<double>();
  g.wall_seconds = wall[0].item<double>();
  if (rank > 0) return g;
  nlohmann::json seqs = nlohmann::json::array();
  for (int64_t i = 0; i < c.num_sequences; ++i) {
    char stem[64];
    std::snprintf(stem, sizeof(stem), "seq_%04lld", static_cast<long long>(i));
    const double frames = rows[i][1].item<double>();
    seqs.push_back(
        {{"name", stem},
         {"gender", genderName(static_cast<Gender>(static_cast<int>(rows[i][0].item<double>())))},
         {"frames", static_cast<int64_t>(frames)},
         {"seconds", frames / Synthesizer::kFps},
         {"primitives", static_cast<int64_t>(rows[i][2].item<double>())},
         {"contact_median", rows[i][3].item<double>()},
         {"final_pelvis_xyz",
          {rows[i][4].item<double>(), rows[i][5].item<double>(), rows[i][6].item<double>()}}});
  }
  nlohmann::json j;
  j["sequences"] = seqs;
  j["ranks"] = world;
  j["wall_seconds"] = g.wall_seconds;
  j["body_seconds"] = g.total_body_seconds;
  j["body_seconds_per_second"] = g.wall_seconds > 0 ? g.total_body_seconds / g.wall_seconds : 0;
  j["stage_seconds"] = {{"predictor", sums[1].item<double>()},
                        {"regressor", sums[2].item<double>()},
                        {"body_model", sums[3].item<double>()},
                        {"blend_canonicalize", sums[4].item<double>()},
                        {"search", sums[5].item<double>()}};
  g.summary_json = j.dump(2);
  writeFileAtomic(c.output_dir + "/summary.json", g.summary_json + "\n");
  g.files.push_back(c.output_dir + "/summary.json");
  return g;
}

}  // namespace gm
