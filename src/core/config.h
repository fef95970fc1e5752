#pragma once
// Every YAML config of the project is a plain struct declared here. Each field is
// described once, by its reader call in config.cpp / config_infer.cpp (key, range, unit,
// meaning; default = the initialiser here): the same calls parse the file (unknown keys,
// wrong types and out-of-range values are ConfigError naming file, key and expectation),
// write the resolved config next to every output, and generate docs/configs.md, where
// every field's meaning, range and default can be read.
//
// Paths: a relative path resolves against the directory of the config file; a path
// starting with "${GAMMA_DATA}" or "$GAMMA_DATA" resolves against that environment
// variable. Absolute paths are accepted but never used in shipped configs.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace gm {

// Options of the SMPL-X-format body model (section `body:` of larger configs).
struct BodyModelConfig {
  std::string model_dir;
  int num_betas = 10;
  int num_pca_comps = 12;
  bool flat_hand_mean = false;
};

// `gamma body demo --config`: a few random bodies written as one OBJ.
struct BodyDemoConfig {
  BodyModelConfig body;
  std::string markers;
  int num_bodies = 5;
  uint64_t seed = 0;
  std::string gender = "random";
  double betas_std = 1.0;
  double pose_std = 0.15;
  double spacing = 1.6;
  std::string output;
};

// `gamma data synth --config`: procedural locomotion as AMASS-format SMPL-X npz files.
struct DataSynthConfig {
  BodyModelConfig body;
  std::string markers;
  std::string output_dir;
  std::vector<std::pair<std::string, int>> subsets;
  double duration = 20;
  double fps = 120;
  uint64_t seed = 0;
  std::string gender = "random";
  double betas_std = 1.0;
  double speed_min = 0.5;
  double speed_max = 1.8;
  int workers = 2;
};

// `gamma data prepare --config`: AMASS-format sequences -> canonical 40 fps HDF5 datasets.
struct DataPrepareConfig {
  BodyModelConfig body;
  std::string markers;
  std::string input_dir;
  std::string output_dir;
  std::vector<std::pair<std::string, std::vector<std::string>>> splits;
  double fps = 40;
  int primitive_frames = 10;
  int clip_primitives = 10;
  int max_sequences = 0;
  int workers = 2;
};

// `gamma data import-bvh --skeleton FILE.yaml`: which BVH joint drives each SMPL-X body
// joint, and the file's units and axes. Built-in maps: bandai, cmu (retarget.cpp).
struct SkeletonMapConfig {
  std::string name;
  double unit = 0.01;
  std::string up_axis = "y";
  int skip_frames = 0;
  std::vector<std::pair<std::string, std::string>> joints;
};

// Optimisation settings shared by the trainers (section `optim:`).
struct OptimConfig {
  double learning_rate = 5e-4;
  int batch_size = 64;
  int num_epochs = 300;
  int num_epochs_fix = 60;
  double grad_clip = 0;
  int save_every = 30;
  uint64_t seed = 0;
};

// Prepared datasets a trainer reads (section `data:`).
struct TrainDataConfig {
  std::string train;
  std::string val;
  struct Mix {
    std::string file;
    double weight = 1;
  };
  std::vector<Mix> mix;
};

// `gamma train predictor`: the marker-predictor CVAE (paper Eq. 1).
struct TrainPredictorConfig {
  TrainDataConfig data;
  std::string output_dir;
  int t_his = 1;
  int h_dim = 256;
  int z_dim = 128;
  bool residual = true;
  double weight_rec = 1.0;
  double weight_td = 3.0;
  double weight_kld = 1.0;
  bool robust_kld = true;
  bool rollout = false;
  int max_rollout = 8;
  bool goal_cond = false;
  double goal_max_distance = 10;
  OptimConfig optim;
};

// `gamma train regressor`: markers -> body parameters with the FK loss (paper Eq. 2).
struct TrainRegressorConfig {
  TrainDataConfig data;
  BodyModelConfig body;
  std::string gender = "male";
  std::string output_dir;
  int h_dim = 128;
  int n_blocks = 10;
  int n_recur = 3;
  double weight_rec = 1.0;
  double weight_hand = 0.01;
  OptimConfig optim{3e-4, 16, 100, 20, 0, 10, 0};
};

// `gamma train poseprior`: the VAE over body poses (VPoser's role).
struct TrainPosePriorConfig {
  TrainDataConfig data;
  std::string output_dir;
  int h_dim = 512;
  int z_dim = 32;
  double weight_kld = 0.005;
  OptimConfig optim{1e-3, 64, 100, 20, 0, 10, 0};
};

// ---- inference ----------------------------------------------------------------

// Trained checkpoints an inference run loads (section `models:`). Empty = not used;
// a run that needs a missing one says which key to set.
struct ModelsConfig {
  std::string predictor_1f;
  std::string predictor_2f;
  std::string regressor_male;
  std::string regressor_female;
  std::string regressor_neutral;
  std::string pose_prior;
};

// How primitives are chained (section `synthesis:`; paper 3.3, official GenOP).
struct SynthesisConfig {
  double reproj_factor = 0.5;
  bool blend_params = false;
  bool use_2frame = true;
  bool floor_anchor = false;
  int workers = 1;
};

// Tree-based search (section `search:`; paper 3.3.2). children 1 = no search.
struct SearchConfig {
  int children = 1;
  int keep = 1;
  double floor_slack = 0.05;
  double speed_slack = 0.075;
  double weight_floor = 1.0;
  double weight_skate = 1.0;
  double weight_goal = 0.05;
  double weight_facing = 0.1;
  std::string contact_markers = "all";
};

// Start bodies (section `start:`).
struct StartConfig {
  std::string source = "pose_prior";
  std::string dataset;
  std::string gender = "random";
  double betas_std = 1.0;
  double spacing = 3.0;
};

// `gamma generate --config`: random long-term motion (paper 4.1).
struct GenerateConfig {
  BodyModelConfig body;
  std::string markers;
  ModelsConfig models;
  SynthesisConfig synthesis;
  SearchConfig search;
  StartConfig start;
  int num_sequences = 4;
  double duration = 10;
  int batch = 128;
  uint64_t seed = 0;
  std::string output_dir;
  bool write_npz = true;
  bool write_details = true;
  bool write_glb = true;
};

// One column of the realism box plot: models and synthesis switches.
struct RealismVariant {
  std::string name;
  std::string predictor_1f, predictor_2f;
  SynthesisConfig synthesis;
  SearchConfig search;
};

// `gamma evaluate realism --config`: contact score (Eq. 11) and friends (paper Fig. 3).
struct EvaluateRealismConfig {
  BodyModelConfig body;
  std::string markers;
  ModelsConfig models;
  std::vector<RealismVariant> variants;
  StartConfig start;
  int num_sequences = 100;
  double duration = 10;
  int batch = 128;
  uint64_t seed = 0;
  std::string real_data;
  int real_primitives = 2000;
  std::string contact_markers = "all";
  std::string output_dir;
};

// ---- goal-driven policy (paper 3.3.1, 4.2) ----------------------------------------

// Reward of Eq. 4 as a weighted sum of named terms, each in [0, 1]; weight 0 = off.
struct RewardConfig {
  double weight_path = 1.0;
  double weight_ori = 0.5;
  double weight_contact = 1.0;
  double weight_vposer = 1.0;
  double weight_goal = 1.0;
  double weight_collision = 0;  // DIMOS's exp(-2 N), training in rooms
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
TrainPolicyConfig loadTrainPolicyConfigText(const std::string& text, const std::string& origin);
EvaluateControlConfig loadEvaluateControlConfig(const std::string& path);
std::string toYaml(const TrainPolicyConfig& c);
std::string toYaml(const EvaluateControlConfig& c);

// ---- scenes and population (paper 5, Fig. 1) ----------------------------------------

// Recast navmesh baking (section `navmesh:`), in metres and degrees.
struct NavmeshConfig {
  double cell_size = 0.05;
  double cell_height = 0.02;
  double agent_radius = 0.25;
  double agent_height = 1.8;
  double max_climb = 0.2;
  double max_slope = 45;
  double min_region = 0.5;
};

struct SceneConfig {
  std::string mesh;
  bool y_up = false;
  std::string navmesh;
  NavmeshConfig bake;
};

// Scene terms of the populate search (section `avoid:`): every candidate primitive is
// judged against the scene map (src/scene/scene_map.h) and the other bodies of its batch.
struct AvoidConfig {
  bool enabled = true;
  double map_cell = 0.05;
  double penetration_slack = 0.02;
  double walkable_slack = 0.05;
  double weight_off_navmesh = 10;
  double clearance = 0.35;
  double weight_clearance = 20;
  double min_separation = 0.6;
  int resample = 1;
  double limb_radius = 0;
};

// The crowd that leads the bodies (section `crowd:`, src/scene/crowd.h; opt-in): every
// body is a DetourCrowd agent; the crowd plans each primitive for all agents together and
// the policy and search follow each agent's plan. Off: the waypoint follower
// (src/scene/path_follow.h).
struct CrowdConfig {
  bool enabled = false;
  double radius_margin = 0.08;
  bool radius_from_body = false;
  double max_speed = 1.2;
  double max_acceleration = 3.0;
  int avoidance_quality = -1;
  double separation_weight = 0;
  double lead = 1.0;
  double stand_speed = 0.15;
  double substep = 0.05;
  double plan_cell = 0.1;
  double plan_window = 6.0;
};

// `gamma populate --config`: bodies walking navmesh paths with the policy and search.
struct PopulateConfig {
  BodyModelConfig body;
  std::string markers;
  ModelsConfig models;
  std::string policy;
  SynthesisConfig synthesis;
  SearchConfig search;
  SceneConfig scene;
  int num_bodies = 10;
  std::vector<std::vector<double>> starts, goals;
  double min_path = 3;
  double max_seconds = 60;
  double waypoint_thresh = 0.75;
  double goal_thresh = 0.5;
  bool lookahead = true;
  CrowdConfig crowd;
  AvoidConfig avoid;
  double betas_std = 1.0;
  int batch = 64;
  uint64_t seed = 0;
  bool interact = true;  // false: every body as if alone in the scene
  std::string output_dir;
  bool write_npz = true, write_details = true, write_glb = true;
};

PopulateConfig loadPopulateConfig(const std::string& path);
std::string toYaml(const PopulateConfig& c);

// `gamma evaluate scene --config`: the populate keys at the top level (scene, models,
// bodies) plus `seeds:` (every variant runs on each seed; default: the one `seed`) and
// `variants:`, each a name and overrides of `avoid`, `crowd`, `search`, `goal_thresh` and `policy`;
// every variant populates the same plans of a seed.
struct SceneVariant {
  std::string name;
  AvoidConfig avoid;
  CrowdConfig crowd;
  SearchConfig search;
  double goal_thresh = 0.5;
  std::string policy;
};
struct EvaluateSceneConfig {
  PopulateConfig base;
  std::vector<uint64_t> seeds;
  std::vector<SceneVariant> variants;
  // protocol "single" (DIMOS's; scene/evaluate_single.h): pairs_per_scene bodies per scene,
  // each as if alone, in every OBJ of `scenes` (files, or folders of OBJs).
  std::string protocol = "population";
  std::vector<std::string> scenes;
  int pairs_per_scene = 100;
};
EvaluateSceneConfig loadEvaluateSceneConfig(const std::string& path);
std::string toYaml(const EvaluateSceneConfig& c);

GenerateConfig loadGenerateConfig(const std::string& path);
EvaluateRealismConfig loadEvaluateRealismConfig(const std::string& path);
std::string toYaml(const GenerateConfig& c);
std::string toYaml(const EvaluateRealismConfig& c);

TrainPredictorConfig loadTrainPredictorConfig(const std::string& path);
TrainRegressorConfig loadTrainRegressorConfig(const std::string& path);
TrainPosePriorConfig loadTrainPosePriorConfig(const std::string& path);
// The same from YAML text (e.g. the config stored in a checkpoint); `origin` names it
// in errors and anchors relative paths.
TrainPredictorConfig loadTrainPredictorConfigText(const std::string& text,
                                                  const std::string& origin);
TrainRegressorConfig loadTrainRegressorConfigText(const std::string& text,
                                                  const std::string& origin);
TrainPosePriorConfig loadTrainPosePriorConfigText(const std::string& text,
                                                  const std::string& origin);
std::string toYaml(const TrainPredictorConfig& c);
std::string toYaml(const TrainRegressorConfig& c);
std::string toYaml(const TrainPosePriorConfig& c);

DataSynthConfig loadDataSynthConfig(const std::string& path);
DataPrepareConfig loadDataPrepareConfig(const std::string& path);
std::string toYaml(const DataSynthConfig& c);
std::string toYaml(const DataPrepareConfig& c);

BodyDemoConfig loadBodyDemoConfig(const std::string& path);

SkeletonMapConfig loadSkeletonMapConfig(const std::string& path);
SkeletonMapConfig loadSkeletonMapConfigText(const std::string& text, const std::string& origin);
std::string toYaml(const SkeletonMapConfig& c);

// Resolves a config path value as described above. `key` is used in errors.
std::string resolveConfigPath(const std::string& value, const std::string& config_file,
                              const std::string& key);

// The resolved config as YAML text (written next to every output).
std::string toYaml(const BodyDemoConfig& c);

}  // namespace gm
