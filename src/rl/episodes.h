#pragma once
// The simulated 20 x 20 m ground world (paper 3.3.1): episodes of a random body at the
// centre with a random facing and a uniform goal; clones of each body synthesized in
// parallel with independent latents; rewards per primitive; stop at the goal or after
// max_depth primitives.
#include <ATen/core/Tensor.h>

#include <vector>

#include "infer/synthesizer.h"
#include "models/pose_prior.h"
#include "rl/rl_config.h"

namespace gm {

class InferenceModels;
class LatentSource;
class EpisodeWorld;

struct Episodes {
  StartBodies bodies;  // E * clones bodies, episode-major
  at::Tensor goals;    // [E*clones,3] world
  int64_t episodes = 0, clones = 0;
};

// Episodes first..first+E-1: the same (seed, index) gives the same body and goal. With a
// world, its placement (start, facing, floor, goal) instead of the open ground's.
Episodes makeEpisodes(InferenceModels& models, const PolicyEnvConfig& env, uint64_t seed,
                      int64_t first, int64_t E, EpisodeWorld* world = nullptr);

struct RolloutOptions {
  RewardConfig reward;
  double goal_thresh = 0.75;
  double area = 20;
  double bonus_range = 10;  // [m] L of the Eq. 9 bonus
  int max_depth = 60;
  // Stop a clone once it reached the goal (training), or the whole episode once any
  // clone did (Table-1 protocol); otherwise run max_depth primitives.
  enum class Stop { Never, CloneAtGoal, EpisodeAtGoal } stop = Stop::CloneAtGoal;
  // Rooms (rl/episode_world.h): the policy heads for the world's waypoints, the path and
  // orientation rewards follow them, reaching is judged at the final goal, and
  // reward.weight_collision pays the world's collision term on the `feet` markers.
  EpisodeWorld* world = nullptr;
  std::vector<int64_t> feet;
};

// The rollout settings of an environment config (threshold, area, bonus range, horizon).
RolloutOptions rolloutOptions(const PolicyEnvConfig& env, RolloutOptions::Stop stop,
                              const RewardConfig& reward = {});

struct Rollout {
  // Per step d and node n (the synthesizer's kept nodes): rewards and masks.
  std::vector<at::Tensor> reward;   // [nodes] total incl. goal bonus (filled at the end)
  std::vector<at::Tensor> alive;    // [nodes] bool: the step counts for this node
  std::vector<at::Tensor> contact;  // [nodes] Eq. 11 of the primitive (blended markers)
  std::vector<int> t_his;
  at::Tensor final_dist;    // [nodes] at the end of the episode
  at::Tensor min_dist;      // [nodes]
  at::Tensor reached_step;  // [nodes] int64: primitives to the goal, -1 if never
  int64_t steps = 0;        // primitives run
};

// Runs an episode batch on a started synthesizer (nodes = bodies * keep).
Rollout runEpisodes(Synthesizer& synth, LatentSource& latents, const Episodes& ep,
                    const RolloutOptions& o, PosePrior* prior);

}  // namespace gm
