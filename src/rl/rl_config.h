#pragma once
// The configs of `gamma train policy` and `gamma evaluate control` (Table 1); read,
// emitted and documented by the Section calls in rl_config.cpp (core/config_section.h).
#include <cstdint>
#include <string>
#include <vector>

#include "infer/infer_config.h"

namespace gm {

// Reward of Eq. 4 as a weighted sum of named terms, each in [0, 1]; weight 0 = off.
struct RewardConfig {
  double weight_path = 1.0;
  double weight_ori = 0.5;
  double weight_contact = 1.0;
  double weight_vposer = 1.0;
  double weight_goal = 1.0;
  double weight_collision = 0;  // DIMOS's exp(-2 N), training in rooms
  double weight_progress = 0;   // ours: pay for closing on the goal fast (not in the paper)
  double progress_speed = 2.5;  // [m/s] the closing speed that earns the full term
  double weight_arrive = 0;     // ours: pay for coming to rest near the goal (not in the paper)
  double arrive_radius = 1.0;   // [m] pelvis this near the goal at a primitive's end
  double arrive_speed = 0.3;    // [m/s] pelvis speed at which the term falls to 1/e
  double rest_radius = 0;       // [m] ours: within it, path and progress pay the arrive term
  bool rest_graded = false;     // ours: ... scaled by 1 - d / rest_radius
};

// The simulated ground world (section `env:`).
struct PolicyEnvConfig {
  double area = 20;
  double goal_thresh = 0.75;
  double goal_min = 0;
  double goal_max = 0;
  int max_depth = 60;
  int clones = 32;
  int episodes = 8;
  double betas_std = 1.0;
  double bonus_range = 10;
};

// Training in furnished rooms (section `rooms:`; scene/room_world.h): each epoch's episodes
// in one room of `scenes`, starts and goals on its navmesh, the goal the next waypoint.
struct PolicyRoomsConfig {
  std::vector<std::string> scenes;  // OBJs or folders of them (empty: the open ground)
  double min_path = 1.0;            // [m]
  double waypoint_thresh = 0.5;     // [m]
  double agent_radius = 0.2;        // [m] of the navmesh bake
};

// `gamma train policy --config`: PPO in the CVAE latent space (Eq. 10).
struct TrainPolicyConfig {
  BodyModelConfig body;
  std::string markers;
  ModelsConfig models;
  SynthesisConfig synthesis;
  PolicyEnvConfig env;
  RewardConfig reward;
  PolicyRoomsConfig rooms;
  int h_dim = 512;
  int n_blocks = 2;
  int map_cells = 0;        // DIMOS's walkability map input (0: blind)
  double map_extent = 1.6;  // [m]
  double map_margin = 0;    // [m] cells walkable this far inside the walkable area
  double min_logvar = -2.5;
  double max_logvar = 2.5;
  double discount = 0.99;
  double clip = 0.2;
  double kld_weight = 10.0;
  double target_kl = 0.02;
  bool stop_at_goal = false;
  std::string advantage_norm = "per_step";
  int passes = 3;
  int minibatch = 1024;
  double learning_rate = 3e-4;
  int num_epochs = 500;
  int patience = 0;  // [epochs] 0: run all num_epochs
  int save_every = 25;
  uint64_t seed = 0;
  std::string output_dir;
};

// One row of Table 1.
struct ControlRow {
  std::string name;
  std::string latent = "policy";
  std::string policy;
  std::string predictor_1f, predictor_2f;
  int keep = 0;
  bool policy_mean = false;
  // Search rows: the last round(fast_share * children) children of every node from this
  // second policy (infer/latent.h, MixedLatent; scene configs' fast_policy).
  std::string fast_policy;
  double fast_share = 0.25;
  // The top-level synthesis keys, each overridable per row (a policy runs best on the
  // synthesis it was trained with, e.g. the floor anchor).
  SynthesisConfig synthesis;
  // The top-level search keys, each overridable per row (a row's own arrival term leaves
  // the paper's rows on the official cost); children and keep come from keep and env.clones.
  SearchConfig search;
};

// `gamma evaluate control --config`: the Table-1 protocol.
struct EvaluateControlConfig {
  BodyModelConfig body;
  std::string markers;
  ModelsConfig models;
  SynthesisConfig synthesis;
  PolicyEnvConfig env;
  SearchConfig search;
  std::vector<ControlRow> rows;
  int batch_episodes = 10;
  uint64_t seed = 0;
  std::string output_dir;
};

TrainPolicyConfig loadTrainPolicyConfig(const std::string& path);
EvaluateControlConfig loadEvaluateControlConfig(const std::string& path);
std::string toYaml(const TrainPolicyConfig& c);
std::string toYaml(const EvaluateControlConfig& c);

struct GammaPolicyOptions;

// The policy network's options a training config gives.
GammaPolicyOptions policyOptionsFor(const TrainPolicyConfig& c, int64_t num_markers, int64_t z_dim);

}  // namespace gm
