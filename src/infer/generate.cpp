#include "infer/generate.h"

#include <torch/torch.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "core/fs.h"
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
  const int64_t step = Synthesizer::kFrames - (use_2frame ? 2 : 1);
  if (frames <= Synthesizer::kFrames) return 1;
  return 1 + (frames - Synthesizer::kFrames + step - 1) / step;
}

SynthesisRun synthesizeRandom(InferenceModels& models, const SynthesisConfig& syn,
                              const SearchConfig& search, const StartConfig& start, int64_t n,
                              double duration, int64_t batch, uint64_t seed, bool record_markers,
                              Progress* progress) {
  SynthesisRun r;
  const int64_t P = primitivesFor(duration, syn.use_2frame);
  int64_t done = 0;
  for (int64_t first = 0, bi = 0; first < n; first += batch, ++bi) {
    const int64_t nb = std::min(batch, n - first);
    StartBodies sb = makeStartBodies(models, start, seed, first, nb);
    const auto t0 = std::chrono::steady_clock::now();
    Synthesizer synth(models, syn, search, record_markers);
    synth.start(sb);
    GaussianLatent z(seed * 7919ull + static_cast<uint64_t>(bi) + 1);
    for (int64_t p = 0; p < P; ++p) {
      synth.step(z);
      if (progress) progress->update(done + (p + 1) * nb, r.body_seconds + (p + 1) * nb * 0.2);
    }
    auto seqs = synth.finish();
    r.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto& t = synth.timing();
    r.timing.predictor += t.predictor;
    r.timing.regressor += t.regressor;
    r.timing.body += t.body;
    r.timing.blend += t.blend;
    r.timing.search += t.search;
    for (auto& s : seqs) {
      r.body_seconds += s.params.size(0) / Synthesizer::kFps;
      r.sequences.push_back(std::move(s));
    }
    done += P * nb;
  }
  return r;
}

GenerateResult runGenerate(const GenerateConfig& c, bool quiet) {
  torch::NoGradGuard ng;
  InferenceModels models =
      InferenceModels::load(c.models, c.body, c.markers, c.start.source == "pose_prior");
  ensureDirectory(c.output_dir);
  const std::string yaml = toYaml(c);
  writeFileAtomic(c.output_dir + "/config.yaml", yaml);
  const int64_t P = primitivesFor(c.duration, c.synthesis.use_2frame);
  Progress prog("generate", P * c.num_sequences, "body-s");
  GenerateResult g;
  g.run = synthesizeRandom(models, c.synthesis, c.search, c.start, c.num_sequences, c.duration,
                           c.batch, c.seed, true, quiet ? nullptr : &prog);
  if (!quiet) prog.finish();

  nlohmann::json seqs = nlohmann::json::array();
  ContactOptions co;
  for (size_t i = 0; i < g.run.sequences.size(); ++i) {
    const auto& s = g.run.sequences[i];
    char stem[64];
    std::snprintf(stem, sizeof(stem), "seq_%04zu", i);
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
    seqs.push_back({{"name", stem},
                    {"gender", genderName(s.gender)},
                    {"frames", s.params.size(0)},
                    {"seconds", s.params.size(0) / Synthesizer::kFps},
                    {"primitives", s.prim_params.size(0)},
                    {"contact_median", q.median},
                    {"final_pelvis_xyz",
                     {s.params[-1][0].item<double>(), s.params[-1][1].item<double>(),
                      s.params[-1][2].item<double>()}}});
  }
  nlohmann::json j;
  j["sequences"] = seqs;
  j["wall_seconds"] = g.run.seconds;
  j["body_seconds"] = g.run.body_seconds;
  j["body_seconds_per_second"] = g.run.seconds > 0 ? g.run.body_seconds / g.run.seconds : 0;
  j["stage_seconds"] = {{"predictor", g.run.timing.predictor},
                        {"regressor", g.run.timing.regressor},
                        {"body_model", g.run.timing.body},
                        {"blend_canonicalize", g.run.timing.blend},
                        {"search", g.run.timing.search}};
  g.summary_json = j.dump(2);
  writeFileAtomic(c.output_dir + "/summary.json", g.summary_json + "\n");
  g.files.push_back(c.output_dir + "/summary.json");
  return g;
}

}  // namespace gm
