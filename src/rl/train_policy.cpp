#include "rl/train_policy.h"

#include <torch/optim/adam.h>
#include <torch/torch.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>

#include "core/dist.h"
#include "core/error.h"
#include "core/fs.h"
#include "core/plot.h"
#include "infer/models.h"
#include "models/load.h"
#include "rl/episode_world.h"
#include "rl/episodes.h"
#include "rl/policy_latent.h"
#include "rl/ppo.h"
#include "train/grad_reducer.h"
#include "train/trainer.h"

namespace gm {

GammaPolicy buildPolicy(const TrainPolicyConfig& c, int64_t K, int64_t z_dim) {
  return GammaPolicy(policyOptionsFor(c, K, z_dim));
}

namespace {

using Clock = std::chrono::steady_clock;

std::string csvHeader() {
  return "epoch,success,mean_reward,worst_reward,mean_dist,worst_dist,collect_s,update_s,"
         "env_steps_per_s,policy_loss,value_loss,kld\n";
}

std::string csvRow(const PolicyEpochLog& l) {
  char b[512];
  std::snprintf(b, sizeof(b), "%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.4g,%.4g,%.6g,%.6g,%.6g,%.6g\n",
                l.epoch, l.success, l.mean_reward, l.worst_reward, l.mean_dist, l.worst_dist,
                l.collect_s, l.update_s, l.env_steps_per_s, l.policy_loss, l.value_loss, l.kld);
  return b;
}

void plotCurves(const std::string& path, const std::vector<PolicyEpochLog>& rows) {
  PlotSeries s{"SUCCESS", {}, {}}, r{"MEAN REWARD / 5", {}, {}}, d{"MEAN DIST / 10 M", {}, {}};
  for (const auto& l : rows) {
    s.x.push_back(l.epoch), s.y.push_back(l.success);
    r.x.push_back(l.epoch), r.y.push_back(l.mean_reward / 5);
    d.x.push_back(l.epoch), d.y.push_back(l.mean_dist / 10);
  }
  PlotOptions o;
  o.title = "POLICY TRAINING";
  o.xlabel = "EPOCH";
  writeLinePlot(path, {s, r, d}, o);
}

// Per-clone rewards, reach, distances and env-steps/s of one collection, reduced over the
// clones of all ranks (sums and extremes, then divided).
void summarizeRollout(const Rollout& ro_out, int64_t clones_here, PolicyEpochLog& l) {
  auto rsum = at::zeros({clones_here}), rcnt = at::zeros_like(rsum);
  double steps = 0;
  for (int64_t d = 0; d < ro_out.steps; ++d) {
    auto a = ro_out.alive[d].to(at::kFloat);
    rsum += ro_out.reward[d] * a;
    rcnt += a;
    steps += a.sum().item<double>();
  }
  auto per_clone = rsum / rcnt.clamp_min(1);
  // Over the clones of all ranks: sums and extremes reduced, then divided.
  auto sums = at::zeros({5}, at::kDouble);
  sums[0] = per_clone.sum().item<double>();
  sums[1] = (ro_out.reached_step >= 0).sum().item<double>();
  sums[2] = ro_out.final_dist.sum().item<double>();
  sums[3] = steps;
  sums[4] = static_cast<double>(per_clone.numel());
  auto ext = at::zeros({2}, at::kDouble);  // max of -reward (worst reward), max dist
  ext[0] = -per_clone.min().item<double>();
  ext[1] = ro_out.final_dist.max().item<double>();
  dist::allreduceSum(sums);
  dist::allreduceMax(ext);
  const double clones = sums[4].item<double>();
  l.mean_reward = sums[0].item<double>() / clones;
  l.worst_reward = -ext[0].item<double>();
  l.success = sums[1].item<double>() / clones;
  l.mean_dist = sums[2].item<double>() / clones;
  l.worst_dist = ext[1].item<double>();
  l.env_steps_per_s = sums[3].item<double>() / std::max(1e-9, l.collect_s);
}

// PPO on the 1-frame pool (first primitives), then the 2-frame pool; the log keeps the
// losses of the last pool that had samples.
void updatePools(GammaPolicy& policy, torch::optim::Adam& opt, const PolicyLatent& latent,
                 const std::vector<at::Tensor>& returns, const Rollout& ro_out, int64_t episodes,
                 AdvantageNorm norm, const PpoSettings& ps, std::mt19937_64& rng,
                 GradientReducer* reducer, PolicyEpochLog& l) {
  for (int t : {1, 2}) {
    std::vector<at::Tensor> s, z, lp, v, R, al;
    for (size_t d = 0; d < latent.steps.size(); ++d) {
      if (latent.steps[d].t_his != t) continue;
      s.push_back(latent.steps[d].states);
      z.push_back(latent.steps[d].z);
      lp.push_back(latent.steps[d].logp);
      v.push_back(latent.steps[d].value);
      R.push_back(returns[d]);
      al.push_back(ro_out.alive[d]);
    }
    PpoStats st =
        ppoUpdate(policy, opt, makePool({s, z, lp, v, R, al}, episodes, norm), ps, rng, reducer);
    if (t == 2 || st.samples > 0) {
      l.policy_loss = st.policy_loss;
      l.value_loss = st.value_loss;
      l.kld = st.kld;
    }
  }
}

// The epochs of the log CSV (success, rewards, distance) for the curves.
std::vector<PolicyEpochLog> readCurves(const std::string& csv) {
  std::vector<PolicyEpochLog> all;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    PolicyEpochLog l;
    std::sscanf(line.c_str(), "%d,%lf,%lf,%lf,%lf", &l.epoch, &l.success, &l.mean_reward,
                &l.worst_reward, &l.mean_dist);
    all.push_back(l);
  }
  return all;
}

// The best training success of a run so far (ppo.patience, checkpoints/best.pt).
struct BestEpoch {
  double success = -1;
  int epoch = 0;
  // True when `l` beats the best so far, and is the best from now on.
  bool offer(const PolicyEpochLog& l) {
    if (l.success <= success) return false;
    success = l.success;
    epoch = l.epoch;
    return true;
  }
};

}  // namespace

PolicyTrainResult trainPolicy(const TrainPolicyConfig& c, const TrainFlags& f,
                              EpisodeWorld* world) {
  if (!c.rooms.scenes.empty() && !world)
    throw ConfigError(
        "rooms.scenes: training in rooms needs their world (gamma train policy "
        "builds it; scene/room_world.h)");
  InferenceModels models = InferenceModels::load(c.models, c.body, c.markers, true);
  const int64_t K = models.numMarkers();
  torch::manual_seed(c.seed);
  GammaPolicy policy = buildPolicy(c, K, models.zDim());
  torch::optim::Adam opt(policy->parameters(), torch::optim::AdamOptions(c.learning_rate));
  const std::string ck = c.output_dir + "/checkpoints";
  ensureDirectory(ck);
  const std::string yaml = toYaml(c);
  // Data parallel: rank 0 writes and prints; every rank collects its share of the episodes.
  const bool lead = dist::rank() == 0;
  const bool quiet = f.quiet || !lead;
  if (lead) writeFileAtomic(c.output_dir + "/config.yaml", yaml);
  PolicyTrainResult res;
  res.log_csv = c.output_dir + "/log.csv";
  res.plot_png = c.output_dir + "/training.png";
  int start = 0;
  std::vector<PolicyEpochLog> history;
  std::string csv = csvHeader();
  if (f.resume) {
    start = loadCheckpoint(ck + "/last.pt", *policy, &opt, "policy").epoch;
    // Keep the earlier log rows up to the checkpoint.
    std::ifstream in(res.log_csv);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      if (std::stoi(line.substr(0, line.find(','))) > start) break;
      csv += line + "\n";
    }
  } else if (!f.init_from.empty()) {
    loadCheckpoint(f.init_from, *policy, nullptr, "policy");
  }
  broadcastModule(*policy);
  // Data parallel: gradient sums overlapped with backward (one reducer for the run).
  std::unique_ptr<GradientReducer> reducer;
  if (dist::active()) reducer = std::make_unique<GradientReducer>(*policy);
  if (c.env.episodes < dist::world())
    throw ConfigError("env.episodes " + std::to_string(c.env.episodes) +
                      " are split across ranks: at least the number of ranks (" +
                      std::to_string(dist::world()) + ")");
  const dist::Shard share = dist::shardOf(c.env.episodes);
  // Rank 0 draws what one process draws; the others their own streams.
  const uint64_t rank_seed = 7919ull * static_cast<uint64_t>(dist::rank());
  dist::resetStats();
  PpoSettings ps;
  ps.clip = c.clip;
  ps.kld_weight = c.kld_weight;
  ps.target_kl = c.target_kl;
  ps.passes = c.passes;
  ps.minibatch = c.minibatch;
  // Official: every clone runs the whole horizon; reaching pays through the bonus.
  RolloutOptions ro = rolloutOptions(
      c.env, c.stop_at_goal ? RolloutOptions::Stop::CloneAtGoal : RolloutOptions::Stop::Never,
      c.reward);
  ro.world = world;
  ro.feet = models.markers().footIndices();
  const AdvantageNorm norm =
      c.advantage_norm == "pool" ? AdvantageNorm::Pool : AdvantageNorm::PerStep;
  PosePrior* prior = &models.posePrior();
  BestEpoch best;  // a resumed run's earlier epochs count too
  for (const PolicyEpochLog& l : readCurves(csv)) best.offer(l);
  const bool converged_before = c.patience > 0 && start > 0 && start - best.epoch >= c.patience;
  const int end = converged_before   ? start
                  : f.stop_after > 0 ? std::min(c.num_epochs, start + f.stop_after)
                                     : c.num_epochs;
  res.converged = converged_before;
  if (converged_before) res.checkpoint = ck + "/last.pt";  // the converged run's, kept as is
  int ran = 0;
  const auto t_run = Clock::now();
  for (int epoch = start; epoch < end; ++epoch) {
    // Collect.
    auto t0 = Clock::now();
    const uint64_t es = c.seed * 1000003ull + static_cast<uint64_t>(epoch);
    Episodes ep = makeEpisodes(models, c.env, es, share.begin, share.size, world);
    policy->eval();
    Synthesizer synth(models, c.synthesis, SearchConfig{}, false);
    synth.start(ep.bodies);
    PolicyLatent latent(policy, es + 17 + rank_seed, false, true, world ? world->floor() : nullptr);
    Rollout ro_out = runEpisodes(synth, latent, ep, ro, prior);
    auto returns = discountedReturns(ro_out.reward, ro_out.alive, c.discount);
    PolicyEpochLog l;
    l.epoch = epoch + 1;
    l.collect_s = std::chrono::duration<double>(Clock::now() - t0).count();
    summarizeRollout(ro_out, ep.bodies.params.size(0), l);
    // Update: the 1-frame pool (first primitives), then the 2-frame pool.
    t0 = Clock::now();
    policy->train();
    std::mt19937_64 rng(es + 99 + rank_seed);
    updatePools(policy, opt, latent, returns, ro_out, ep.episodes, norm, ps, rng, reducer.get(), l);
    l.update_s = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!std::isfinite(l.policy_loss) || !std::isfinite(l.value_loss))
      throw CheckError("policy epoch " + std::to_string(l.epoch) +
                       ": non-finite loss; nothing was checkpointed for this epoch");
    history.push_back(l);
    csv += csvRow(l);
    if (lead) writeFileAtomic(res.log_csv, csv);
    if (!quiet) {
      const double el = std::chrono::duration<double>(Clock::now() - t_run).count();
      const double eta = el / (epoch + 1 - start) * (end - epoch - 1);
      std::fprintf(stderr,
                   "policy epoch %d/%d  success %.3f  reward %.3f (worst %.3f)  dist %.2f m "
                   "(worst %.2f)  collect %.1f s  update %.1f s  %.0f env-steps/s  ETA %.0f s\n",
                   l.epoch, c.num_epochs, l.success, l.mean_reward, l.worst_reward, l.mean_dist,
                   l.worst_dist, l.collect_s, l.update_s, l.env_steps_per_s, eta);
    }
    ++ran;
    auto save = [&](const std::string& name) {
      if (lead)
        saveCheckpoint(ck + name, "policy", *policy, &opt, epoch + 1, c.seed, yaml,
                       optionsYaml(policy->options));
    };
    if (best.offer(l)) save("/best.pt");
    // Converged: no better training success for `patience` epochs (then best.pt is the run).
    const bool converged = c.patience > 0 && l.epoch - best.epoch >= c.patience;
    const bool last = epoch + 1 == end || converged;
    if ((epoch + 1) % c.save_every == 0 || last || epoch + 1 == c.num_epochs) {
      char name[64];
      std::snprintf(name, sizeof(name), "/epoch-%04d.pt", epoch + 1);
      save(name);
      save("/last.pt");
      res.checkpoint = ck + "/last.pt";
    }
    if (converged) {
      res.converged = true;
      if (!quiet)
        std::fprintf(stderr,
                     "policy: training success %.3f at epoch %d not beaten in %d epochs: "
                     "stopping (ppo.patience); best.pt holds epoch %d\n",
                     best.success, best.epoch, c.patience, best.epoch);
      break;
    }
  }
  res.best = ck + "/best.pt";
  res.best_epoch = best.epoch;
  // The curves of the whole run (earlier rows of a resumed run included).
  const std::vector<PolicyEpochLog> all = readCurves(csv);
  if (lead) plotCurves(res.plot_png, all);
  dist::barrier();  // rank 0's last checkpoint is on disk before any rank leaves
  res.epochs_run = ran;
  res.ranks = dist::world();
  res.collective_seconds = dist::stats().seconds;
  res.collective_bytes = dist::stats().bytes;
  res.log = history;
  return res;
}

}  // namespace gm
