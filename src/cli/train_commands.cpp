#include <cstdio>
#include <cstdlib>
#include <cxxopts.hpp>
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "cli/launch.h"
#include "cli/registry.h"
#include "core/dist.h"
#include "core/error.h"
#include "rl/rl_config.h"
#include "rl/train_policy.h"
#include "scene/evaluate_single.h"
#include "scene/room_world.h"
#include "train/train_config.h"
#include "train/trainers.h"

namespace gm::cli {
namespace {

struct Parsed {
  std::string config;
  TrainFlags flags;
  bool help = false;
  int nproc = 1;
};

Parsed parseTrain(int argc, char** argv, const char* name, const char* help) {
  cxxopts::Options o(name, help);
  o.add_options()("config", "YAML config", cxxopts::value<std::string>())(
      "resume", "continue from <output_dir>/checkpoints/last.pt")(
      "init-from", "start from the weights of this checkpoint (fine-tuning)",
      cxxopts::value<std::string>())(
      "stop-after", "run at most N epochs now (checkpointed; continue later with --resume)",
      cxxopts::value<int>())("quiet", "no progress lines")(
      "threads", "intra-op threads", cxxopts::value<int>()->default_value("1"))(
      "nproc", "data-parallel: run N local ranks (the config's batch is the global batch)",
      cxxopts::value<int>()->default_value("1"))(
      "dist-timeout",
      "data-parallel: seconds a rank waits for the others before the job ends with an error "
      "(default 300; or GAMMA_DIST_TIMEOUT)",
      cxxopts::value<int>())("h,help", "show help");
  auto r = o.parse(argc, argv);
  Parsed p;
  if (r.count("help")) {
    std::cout << o.help() << "\n";
    p.help = true;
    return p;
  }
  if (!r.count("config")) throw CheckError("--config FILE is required");
  applyThreads(r["threads"].as<int>());
  p.config = r["config"].as<std::string>();
  p.nproc = r["nproc"].as<int>();
  if (r.count("dist-timeout")) {
    const int t = r["dist-timeout"].as<int>();
    if (t < 1 || t > 86400) throw CheckError("--dist-timeout must be in [1, 86400] seconds");
    ::setenv("GAMMA_DIST_TIMEOUT", std::to_string(t).c_str(), 1);
  }
  p.flags.resume = r.count("resume") > 0;
  p.flags.quiet = r.count("quiet") > 0;
  if (r.count("init-from")) p.flags.init_from = r["init-from"].as<std::string>();
  if (r.count("stop-after")) {
    p.flags.stop_after = r["stop-after"].as<int>();
    if (p.flags.stop_after < 1) throw CheckError("--stop-after must be at least 1");
  }
  if (p.flags.resume && !p.flags.init_from.empty())
    throw CheckError("--resume and --init-from exclude each other");
  return p;
}

void report(const TrainResult& r) {
  std::printf("done: %d epochs, %.0f samples/s; final val", r.epochs_run, r.samples_per_s);
  for (const auto& [k, v] : r.last_val) std::printf(" %s %.5f", k.c_str(), v);
  std::printf("\ncheckpoint %s, log %s, plot %s\n", r.checkpoint.c_str(), r.log_csv.c_str(),
              r.plot_png.c_str());
  if (r.steps > 0) {
    const double k = 1e3 / r.steps;
    std::printf(
        "step (rank %d): data + forward %.2f ms, backward %.2f ms, gradient sum %.2f ms, "
        "optimizer %.2f ms\n",
        dist::rank(), k * r.phase.forward, k * r.phase.backward, k * r.phase.reduce,
        k * r.phase.update);
  }
  if (r.ranks > 1 && r.steps > 0)
    std::printf("data parallel: %d ranks; collectives %.2f ms and %.2f MB per step\n", r.ranks,
                1e3 * r.collective_seconds / r.steps, r.collective_bytes / 1e6 / r.steps);
}

}  // namespace

int trainPredictorCmd(int argc, char** argv) {
  Parsed p = parseTrain(argc, argv, "gamma train predictor",
                        "Train the marker-predictor CVAE (1- or 2-frame; optional rollout).");
  if (p.help) return 0;
  if (p.nproc > 1) return launchRanks(p.nproc);
  const auto c = loadTrainPredictorConfig(p.config);
  joinGroup(c.output_dir);
  report(trainPredictor(c, p.flags));
  return 0;
}

int trainRegressorCmd(int argc, char** argv) {
  Parsed p = parseTrain(argc, argv, "gamma train regressor",
                        "Train the body regressor of one gender with the FK marker loss.");
  if (p.help) return 0;
  if (p.nproc > 1) return launchRanks(p.nproc);
  const auto c = loadTrainRegressorConfig(p.config);
  joinGroup(c.output_dir);
  report(trainRegressor(c, p.flags));
  return 0;
}

int trainPosePriorCmd(int argc, char** argv) {
  Parsed p = parseTrain(argc, argv, "gamma train poseprior",
                        "Train the pose prior (a VAE over body poses).");
  if (p.help) return 0;
  if (p.nproc > 1) return launchRanks(p.nproc);
  const auto c = loadTrainPosePriorConfig(p.config);
  joinGroup(c.output_dir);
  report(trainPosePrior(c, p.flags));
  return 0;
}

int trainPolicyCmd(int argc, char** argv) {
  Parsed p = parseTrain(
      argc, argv, "gamma train policy",
      "PPO of the latent policy in the simulated 20 x 20 m world (Eq. 10), or in furnished "
      "rooms (section rooms:).");
  if (p.help) return 0;
  if (p.nproc > 1) return launchRanks(p.nproc);
  const auto c = loadTrainPolicyConfig(p.config);
  joinGroup(c.output_dir);
  std::unique_ptr<RoomWorld> rooms;  // episodes in furnished rooms (section rooms:)
  if (!c.rooms.scenes.empty())
    rooms = std::make_unique<RoomWorld>(expandScenes(c.rooms.scenes), c.rooms, c.map_cells,
                                        c.map_extent, c.map_margin);
  PolicyTrainResult res = trainPolicy(c, p.flags, rooms.get());
  if (!res.log.empty()) {
    const auto& l = res.log.back();
    std::printf("done: %d epochs; last success %.3f, mean reward %.3f, mean dist %.2f m\n",
                res.epochs_run, l.success, l.mean_reward, l.mean_dist);
  }
  std::printf("checkpoint %s, log %s, plot %s\n", res.checkpoint.c_str(), res.log_csv.c_str(),
              res.plot_png.c_str());
  if (res.best_epoch > 0)
    std::printf("best training success at epoch %d: %s%s\n", res.best_epoch, res.best.c_str(),
                res.converged ? " (converged: ppo.patience epochs without a better one)" : "");
  if (res.ranks > 1 && res.epochs_run > 0)
    std::printf("data parallel: %d ranks; collectives %.1f ms and %.2f MB per epoch\n", res.ranks,
                1e3 * res.collective_seconds / res.epochs_run,
                res.collective_bytes / 1e6 / res.epochs_run);
  return 0;
}

std::vector<Command> trainCommands() {
  return {
      {"train predictor", "train the marker-predictor CVAE from a YAML config", trainPredictorCmd,
       true,
       ConfigSpec{"train/predictor_1f.yaml", "predictor", resolveWith(loadTrainPredictorConfig)}},
      {"train regressor", "train the body regressor (one gender) from a YAML config",
       trainRegressorCmd, true,
       ConfigSpec{"train/regressor_male.yaml", "regressor", resolveWith(loadTrainRegressorConfig)}},
      {"train poseprior", "train the pose prior VAE from a YAML config", trainPosePriorCmd, true,
       ConfigSpec{"train/poseprior.yaml", "poseprior", resolveWith(loadTrainPosePriorConfig)}},
      {"train policy", "train the goal-reaching latent policy with PPO from a YAML config",
       trainPolicyCmd, true,
       ConfigSpec{"policy/policy.yaml", "", resolveWith(loadTrainPolicyConfig)}},
  };
}

}  // namespace gm::cli
