#pragma once
// `gamma train policy`: PPO in the CVAE latent space (paper 3.3.1, Eq. 10) in the
// simulated ground world. Per epoch: `env.episodes` episodes of `env.clones` clones are
// collected with the current policy, then the 1-frame and 2-frame pools are updated.
// Logs (CSV + PNG), atomic checkpoints, resume, and the resolved config as the other
// trainers.
#include <string>
#include <vector>

#include "models/gamma_policy.h"
#include "rl/rl_config.h"
#include "train/trainer.h"

namespace gm {

GammaPolicy buildPolicy(const TrainPolicyConfig& c, int64_t num_markers, int64_t z_dim);

struct PolicyEpochLog {
  int epoch = 0;
  double success = 0;  // share of clones that reached the goal
  double mean_reward = 0, worst_reward = 0, mean_dist = 0, worst_dist = 0;
  double collect_s = 0, update_s = 0, env_steps_per_s = 0;
  double policy_loss = 0, value_loss = 0, kld = 0;
};

struct PolicyTrainResult {
  int epochs_run = 0;
  std::vector<PolicyEpochLog> log;  // epochs of this call
  std::string checkpoint, log_csv, plot_png;
  std::string best;        // checkpoints/best.pt: the epoch of the best training success
  int best_epoch = 0;      // its epoch (of the whole run, a resumed one's earlier rows included)
  bool converged = false;  // stopped by ppo.patience before num_epochs
  int ranks = 1;           // data-parallel group size
  double collective_seconds = 0;  // all-reduces and broadcasts of this call (0 for one rank)
  int64_t collective_bytes = 0;
};

class EpisodeWorld;
// `world`: the rooms of c.rooms (scene/room_world.h builds it; required when c.rooms.scenes
// is set, ConfigError otherwise).
PolicyTrainResult trainPolicy(const TrainPolicyConfig& c, const TrainFlags& f = {},
                              EpisodeWorld* world = nullptr);

}  // namespace gm
