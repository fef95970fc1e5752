#include "rl/evaluate_control.h"

#include <torch/torch.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "core/dist.h"
#include "core/fs.h"
#include "core/progress.h"
#include "infer/latent.h"
#include "infer/models.h"
#include "models/load.h"
#include "rl/episodes.h"
#include "rl/policy_latent.h"

namespace gm {

ControlResult runEvaluateControl(const EvaluateControlConfig& c, bool quiet) {
  torch::NoGradGuard ng;
  InferenceModels models = InferenceModels::load(c.models, c.body, c.markers, true);
  ensureDirectory(c.output_dir);
  // Data parallel: each rank simulates its episode batches (dist::forOwnedBatches: the same
  // pairs and latents one process uses), the sums are reduced, rank 0 writes the table.
  const int rank = dist::rank();
  const bool show = !quiet && rank == 0;
  if (rank == 0) writeFileAtomic(c.output_dir + "/config.yaml", toYaml(c));
  ControlResult res;
  PosePrior* prior = &models.posePrior();
  for (const auto& row : c.rows) {
    const auto t0 = std::chrono::steady_clock::now();
    models.setPredictor(1, row.predictor_1f.empty() ? c.models.predictor_1f : row.predictor_1f);
    models.setPredictor(2, row.predictor_2f.empty() ? c.models.predictor_2f : row.predictor_2f);
    GammaPolicy policy{nullptr}, fast{nullptr};
    if (row.latent == "policy")
      policy = loadGammaPolicy(row.policy, models.numMarkers(), models.zDim());
    if (!row.fast_policy.empty())
      fast = loadGammaPolicy(row.fast_policy, models.numMarkers(), models.zDim());
    // Search rows: one body per pair, K kept nodes with clones/K children each.
    PolicyEnvConfig env = c.env;
    SearchConfig search = row.search;
    if (row.keep > 0) {
      env.clones = 1;
      search.keep = row.keep;
      search.children = std::max(1, c.env.clones / row.keep);
    } else {
      search.children = 1;
      search.keep = 1;
    }
    const RolloutOptions ro = rolloutOptions(c.env, RolloutOptions::Stop::EpisodeAtGoal);
    double steps_sum = 0, dist_sum = 0, contact_sum = 0;
    int64_t success = 0, nodes = 0, prims = 0;
    Progress prog("control " + row.name, c.env.episodes, "pairs");
    // One batch of episodes: the same pairs for every row (episodes depend on (seed,
    // index) only), latents seeded by the batch.
    auto batch = [&](int64_t bi, int64_t first, int64_t E) {
      Episodes ep = makeEpisodes(models, env, c.seed, first, E);
      Synthesizer synth(models, row.synthesis, search, false);
      synth.start(ep.bodies);
      const uint64_t zs = c.seed * 7919ull + static_cast<uint64_t>(bi) + 1;
      GaussianLatent gauss(zs, row.synthesis.latent_std);
      // A policy that sees the floor sees open ground here (Table 1 has no scene).
      PolicyLatents pl(policy, fast, row.fast_share, zs, row.policy_mean,
                       [](const GammaPolicyOptions& o) {
                         return std::make_unique<OpenFloorMap>(o.map_cells(), o.map_extent());
                       });
      LatentSource& lat = pl.source() ? *pl.source() : gauss;
      Rollout r = runEpisodes(synth, lat, ep, ro, prior);
      const int64_t NB = r.final_dist.size(0), per_ep = NB / E;
      for (int64_t e = 0; e < E; ++e) {
        auto rs = r.reached_step.narrow(0, e * per_ep, per_ep);
        auto hit = rs.masked_select(rs >= 0);
        if (hit.numel() > 0) {
          ++success;
          steps_sum += hit.min().item<double>();
        }
      }
      dist_sum += r.final_dist.sum().item<double>();
      nodes += NB;
      for (int64_t d = 0; d < r.steps; ++d) {
        auto a = r.alive[d];
        contact_sum += r.contact[d].masked_select(a).sum().item<double>();
        prims += a.sum().item<int64_t>();
      }
      if (show) prog.update(first + E, static_cast<double>(first + E));
    };
    dist::forOwnedBatches(c.env.episodes, c.batch_episodes, batch);
    if (show) prog.finish();
    auto sums = at::tensor({steps_sum, dist_sum, contact_sum, static_cast<double>(success),
                            static_cast<double>(nodes), static_cast<double>(prims)},
                           at::kDouble);
    dist::allreduceSum(sums);
    steps_sum = sums[0].item<double>();
    dist_sum = sums[1].item<double>();
    contact_sum = sums[2].item<double>();
    success = static_cast<int64_t>(sums[3].item<double>());
    nodes = static_cast<int64_t>(sums[4].item<double>());
    prims = static_cast<int64_t>(sums[5].item<double>());
    ControlRowResult rr;
    rr.name = row.name;
    rr.pairs = c.env.episodes;
    rr.success = static_cast<double>(success) / c.env.episodes;
    rr.steps = success ? steps_sum / success : std::numeric_limits<double>::quiet_NaN();
    rr.avg_dist = dist_sum / std::max<int64_t>(1, nodes);
    rr.contact = contact_sum / std::max<int64_t>(1, prims);
    rr.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    res.rows.push_back(rr);
  }
  std::ostringstream md, csv;
  md << "| method | steps (fewer is better) | success rate | avg. dist. [m] | contact score |\n"
     << "|---|---|---|---|---|\n";
  csv << "method,steps,success_rate,avg_dist_m,contact_score,pairs,seconds\n";
  for (const auto& r : res.rows) {
    char b[256];
    std::snprintf(b, sizeof(b), "| %s | %.1f | %.2f | %.2f | %.2f |\n", r.name.c_str(), r.steps,
                  r.success, r.avg_dist, r.contact);
    md << b;
    std::snprintf(b, sizeof(b), "%s,%.4g,%.4g,%.4g,%.4g,%lld,%.1f\n", r.name.c_str(), r.steps,
                  r.success, r.avg_dist, r.contact, static_cast<long long>(r.pairs), r.seconds);
    csv << b;
  }
  res.markdown = md.str();
  res.md_path = c.output_dir + "/table1.md";
  res.csv_path = c.output_dir + "/table1.csv";
  if (rank == 0) {
    writeFileAtomic(res.md_path, res.markdown);
    writeFileAtomic(res.csv_path, csv.str());
  }
  return res;
}

}  // namespace gm
