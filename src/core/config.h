#pragma once
// Every YAML config of the project is a plain struct declared here and parsed in
// config.cpp (one place). Each field states its unit and valid range; unknown keys,
// wrong types and out-of-range values are ConfigError naming file, key and expectation.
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
  std::string model_dir;        // path: folder holding SMPLX_{MALE,FEMALE,NEUTRAL}.npz
  int num_betas = 10;           // [count] 1..300, shape components used (GAMMA: 10)
  int num_pca_comps = 12;       // [count] 1..45, hand PCA coefficients per hand (GAMMA: 12)
  bool flat_hand_mean = false;  // smplx default: add the mean hand pose
};

// `gamma body demo --config`: a few random bodies written as one OBJ.
struct BodyDemoConfig {
  BodyModelConfig body;
  std::string markers;            // path: marker-set JSON; empty = <model_dir>/markers_ssm2_67.json
  int num_bodies = 5;             // [count] 1..100
  uint64_t seed = 0;              // [-] any non-negative integer
  std::string gender = "random";  // one of random, male, female, neutral
  double betas_std = 1.0;         // [std-devs] 0..3, spread of sampled betas
  double pose_std = 0.15;         // [rad] 0..1, std-dev of random body-joint rotations
  double spacing = 1.6;           // [m] 0.1..10, distance between bodies along x
  std::string output;             // path: OBJ file to write (markers go to <stem>_markers.obj)
};

// `gamma data synth --config`: procedural locomotion as AMASS-format SMPL-X npz files.
struct DataSynthConfig {
  BodyModelConfig body;
  std::string markers;  // path: marker JSON (statistics); empty = <model_dir>/markers_ssm2_67.json
  std::string output_dir;  // path: sequences go to <output_dir>/<subset>/seq_NNNN.npz
  std::vector<std::pair<std::string, int>> subsets;  // subset name -> sequences, 1..100000 each
  double duration = 20;                              // [s] 2..600, length of each sequence
  double fps = 120;               // [Hz] 10..500, rate the sequences are written at
  uint64_t seed = 0;              // [-] >= 0
  std::string gender = "random";  // random | male | female | neutral
  double betas_std = 1.0;         // [std-devs] 0..3
  double speed_min = 0.5;         // [m/s] 0.1..3, slowest walking speed
  double speed_max = 1.8;         // [m/s] 0.1..3, fastest walking speed (>= speed_min)
  int workers = 2;                // [threads] 1..64
};

// `gamma data prepare --config`: AMASS-format sequences -> canonical 40 fps HDF5 datasets.
struct DataPrepareConfig {
  BodyModelConfig body;
  std::string markers;     // path: marker JSON; empty = <model_dir>/markers_ssm2_67.json
  std::string input_dir;   // path: folder whose sub-folders are subsets (CMU/, KIT/, ...)
  std::string output_dir;  // path: <split>.h5 files are written here
  std::vector<std::pair<std::string, std::vector<std::string>>> splits;  // split -> subsets
  double fps = 40;            // [Hz] 1..500, target rate (GAMMA: 40)
  int primitive_frames = 10;  // [frames] 2..100, frames per motion primitive (GAMMA: 10)
  int clip_primitives = 10;   // [count] 1..100, primitives per rollout clip (GAMMA: 10)
  int max_sequences = 0;      // [count] 0..1e9 per split, 0 = all
  int workers = 2;            // [threads] 1..64
};

// `gamma data import-bvh --skeleton FILE.yaml`: which BVH joint drives each SMPL-X body
// joint, and the file's units and axes. Built-in maps: bandai, cmu (retarget.cpp).
struct SkeletonMapConfig {
  std::string name;           // label written into reports
  double unit = 0.01;         // [m per file unit] 1e-4..100 (cm: 0.01; CMU: 0.056444)
  std::string up_axis = "y";  // y | z: the file's vertical axis (y is rotated to z)
  int skip_frames = 0;        // [frames] 0..1e6, leading frames dropped (CMU: 1, a T-pose)
  // SMPL-X body joint name (pelvis, left_hip, ... right_wrist) -> BVH joint name. pelvis,
  // both hips, knees and ankles are required; an unmapped joint follows its neighbours.
  std::vector<std::pair<std::string, std::string>> joints;
};

// Optimisation settings shared by the trainers (section `optim:`).
struct OptimConfig {
  double learning_rate = 5e-4;  // [-] 1e-7..1, Adam step size
  int batch_size = 64;          // [windows] 1..65536
  int num_epochs = 300;         // [epochs] 1..100000
  int num_epochs_fix = 60;      // [epochs] 0..num_epochs: constant rate, then linear decay
  double grad_clip = 0;         // [L2 norm] 0..1e6, 0 = off
  int save_every = 30;          // [epochs] 1..100000, checkpoint period (and the last epoch)
  uint64_t seed = 0;            // [-] >= 0; batches and noise are derived from (seed, epoch)
};

// Prepared datasets a trainer reads (section `data:`).
struct TrainDataConfig {
  std::string train;  // path: <split>.h5 from `gamma data prepare`
  std::string val;    // path: validation split
  // Further training files mixed in (`mix: [{file: F, weight: W}]`): each epoch draws
  // round(W x size) rows of F beside every row of `train` once (W < 1: an evenly spaced
  // subset, W > 1: rows repeated). Empty: `train` alone.
  struct Mix {
    std::string file;   // path: a prepared .h5 with the same markers
    double weight = 1;  // [-] 0.001..100
  };
  std::vector<Mix> mix;
};

// `gamma train predictor`: the marker-predictor CVAE (paper Eq. 1).
struct TrainPredictorConfig {
  TrainDataConfig data;
  std::string output_dir;  // path: checkpoints, log.csv, losses.png, config.yaml
  int t_his = 1;           // [frames] 1 or 2 (the 1-frame and 2-frame models)
  int h_dim = 256;         // [-] 8..4096
  int z_dim = 128;         // [-] 1..1024
  bool residual = true;
  double weight_rec = 1.0;  // [-] 0..1e3, L1 reconstruction
  double weight_td = 3.0;   // [-] 0..1e3, L1 of temporal differences (lambda in Eq. 1)
  double weight_kld = 1.0;  // [-] 0..1e3
  bool robust_kld = true;   // Psi(s) = sqrt(1 + s^2) - 1
  bool rollout = false;     // fine-tune over chained primitives of the 100-frame clips
  int max_rollout = 8;      // [primitives] 1..100
  // g-CVAE (the Table-1 baseline): the seed encoder also sees the Eq. 3 goal features
  // (unit vectors from every seed marker to a goal on the floor). Training goals come from
  // the data's own future: on the ray from the first to the last pelvis of the primitive,
  // at a distance uniform in [its length, goal_max_distance] (the future pelvis itself
  // for primitives that move less than 5 cm).
  bool goal_cond = false;
  double goal_max_distance = 10;  // [m] 0..100
  OptimConfig optim;
};

// `gamma train regressor`: markers -> body parameters with the FK loss (paper Eq. 2).
struct TrainRegressorConfig {
  TrainDataConfig data;
  BodyModelConfig body;
  std::string gender = "male";  // male | female | neutral
  std::string output_dir;
  int h_dim = 128;            // [-] 8..4096
  int n_blocks = 10;          // [count] 1..100
  int n_recur = 3;            // [count] 1..20
  double weight_rec = 1.0;    // [-] 0..1e3, L1 marker term
  double weight_hand = 0.01;  // [-] 0..1e3, hand-PCA L2 (alpha in Eq. 2)
  OptimConfig optim{3e-4, 16, 100, 20, 0, 10, 0};
};

// `gamma train poseprior`: the VAE over body poses (VPoser's role).
struct TrainPosePriorConfig {
  TrainDataConfig data;
  std::string output_dir;
  int h_dim = 512;            // [-] 8..4096
  int z_dim = 32;             // [-] 1..512
  double weight_kld = 0.005;  // [-] 0..1e3
  OptimConfig optim{1e-3, 64, 100, 20, 0, 10, 0};
};

// ---- inference ----------------------------------------------------------------

// Trained checkpoints an inference run loads (section `models:`). Empty = not used;
// a run that needs a missing one says which key to set.
struct ModelsConfig {
  std::string predictor_1f;       // path: `gamma train predictor` checkpoint, t_his 1
  std::string predictor_2f;       // path: checkpoint with t_his 2
  std::string regressor_male;     // path: `gamma train regressor` checkpoint (gender male)
  std::string regressor_female;   // path
  std::string regressor_neutral;  // path (optional: neutral bodies only)
  std::string pose_prior;         // path: `gamma train poseprior` checkpoint
};

// How primitives are chained (section `synthesis:`; paper 3.3, official GenOP).
struct SynthesisConfig {
  double reproj_factor = 0.5;  // [-] 0..1, weight of the reprojected markers in the next seed
  // The official `_blend_params` (pose of the first two new frames averaged with their
  // neighbours). Off by default, unlike the official code: on both our model families it
  // adds foot skating and jerk (shipped defaults: skating 0.559 -> 0.622, jerk 208 ->
  // 275 m/s^3; docs/benchmarks.md).
  bool blend_params = false;
  bool use_2frame = true;  // 2-frame model after the first primitive (false: 1-frame only)
  // Not in the paper: keep each new primitive's lowest marker at the start pose's height
  // above the floor. The regressed translation has a small vertical bias (~1-2 mm per
  // primitive here) that adds up to metres over minutes; false = the official behaviour.
  bool floor_anchor = false;
};

// Tree-based search (section `search:`; paper 3.3.2). children 1 = no search.
struct SearchConfig {
  int children = 1;            // [count] 1..1024, candidates drawn per kept node and level
  int keep = 1;                // [count] 1..64, nodes kept per level (K; 1 = greedy)
  double floor_slack = 0.05;   // [m] 0..1, tolerated lowest-marker distance to the floor
  double speed_slack = 0.075;  // [m/s] 0..10, tolerated speed of the slowest marker
  double weight_floor = 1.0;   // [1/m] 0..1e3
  double weight_skate = 1.0;   // [s/m] 0..1e3
  double weight_goal = 0.05;   // [1/m] 0..1e3, xy distance of the last pelvis to the goal
  double weight_facing = 0.1;  // [-] 0..1e3, times (1 - cos) of facing vs goal direction
  // Not in the paper: which markers the floor and skate terms read. all = the official
  // cost (lowest marker; slowest marker over all markers and frames, which some marker
  // almost always satisfies); feet = the six foot markers, skate per frame as the skating
  // ratio counts it: mean over frames with a foot marker within floor_slack of the floor
  // of (slowest such marker's speed - speed_slack)+ (docs/inference.md).
  std::string contact_markers = "all";  // all | feet
};

// Start bodies (section `start:`).
struct StartConfig {
  std::string source = "pose_prior";  // pose_prior | dataset (static poses of a prepared split)
  std::string dataset;                // path: prepared .h5 when source is dataset
  std::string gender = "random";      // random | male | female (dataset: the data's own)
  double betas_std = 1.0;             // [std-devs] 0..3 (pose_prior source)
  double spacing = 3.0;               // [m] 0..100, bodies start on a grid of this pitch
};

// `gamma generate --config`: random long-term motion (paper 4.1).
struct GenerateConfig {
  BodyModelConfig body;
  std::string markers;  // path: marker JSON; empty = <model_dir>/markers_ssm2_67.json
  ModelsConfig models;
  SynthesisConfig synthesis;
  SearchConfig search;
  StartConfig start;
  int num_sequences = 4;  // [count] 1..100000 bodies
  double duration = 10;   // [s] 0.25..36000 per sequence
  int batch = 128;        // [bodies] 1..4096 generated together
  uint64_t seed = 0;      // [-] >= 0
  std::string output_dir;
  bool write_npz = true;      // AMASS-format SMPL-X npz per sequence
  bool write_details = true;  // primitive-level HDF5 per sequence
  bool write_glb = true;      // animated skinned mesh per sequence
};

// One column of the realism box plot: models and synthesis switches.
struct RealismVariant {
  std::string name;
  std::string predictor_1f, predictor_2f;  // path: empty = the `models:` ones
  SynthesisConfig synthesis;
  SearchConfig search;  // section `search:`; default children 1 = no search
};

// `gamma evaluate realism --config`: contact score (Eq. 11) and friends (paper Fig. 3).
struct EvaluateRealismConfig {
  BodyModelConfig body;
  std::string markers;
  ModelsConfig models;
  std::vector<RealismVariant> variants;
  StartConfig start;
  int num_sequences = 100;     // [count] 1..100000 per variant
  double duration = 10;        // [s] 0.25..3600
  int batch = 128;             // [bodies] 1..4096
  uint64_t seed = 0;           // [-] >= 0
  std::string real_data;       // path: held-out prepared .h5 scored as "real" (empty = none)
  int real_primitives = 2000;  // [count] 1..1e7, primitives of real data scored
  std::string contact_markers = "all";  // all | feet (the six DIMOS foot markers)
  std::string output_dir;
};

// ---- goal-driven policy (paper 3.3.1, 4.2) ----------------------------------------

// Reward of Eq. 4 as a weighted sum of named terms, each in [0, 1]; weight 0 = off.
struct RewardConfig {
  double weight_path = 1.0;     // [-] 0..100, Eq. 5
  double weight_ori = 0.5;      // [-] 0..100, Eq. 6 (official body_ori_weight)
  double weight_contact = 1.0;  // [-] 0..100, Eq. 7
  double weight_vposer = 1.0;   // [-] 0..100, Eq. 8 (needs models.pose_prior)
  double weight_goal = 1.0;     // [-] 0..100, Eq. 9, added to every step of an episode
};

// The simulated ground world (section `env:`).
struct PolicyEnvConfig {
  double area = 20;           // [m] 1..1000, side of the square area, start at its centre
  double goal_thresh = 0.75;  // [m] 0.05..10, horizontal pelvis distance that counts as reached
  double goal_min = 0;        // [m] 0..1000, goals are at least this far (0 = anywhere)
  double goal_max = 0;        // [m] 0..1000, and at most this far (0 = anywhere in the area)
  int max_depth = 60;         // [primitives] 1..10000 per episode
  int clones = 32;            // [count] 1..1024 copies of each start body
  int episodes = 8;           // [count] 1..100000 per epoch (training) or in all (evaluation)
  double betas_std = 1.0;     // [std-devs] 0..3
  // [m] 1..1000, L of the Eq. 9 goal bonus ((L - d*) / L)+ (official goal_disturb_sigma 10)
  double bonus_range = 10;
};

// `gamma train policy --config`: PPO in the CVAE latent space (Eq. 10).
struct TrainPolicyConfig {
  BodyModelConfig body;
  std::string markers;
  ModelsConfig models;
  SynthesisConfig synthesis;
  PolicyEnvConfig env;
  RewardConfig reward;
  int h_dim = 512;           // [-] 8..4096
  int n_blocks = 2;          // [count] 1..20
  double min_logvar = -2.5;  // [-] -20..0
  double max_logvar = 2.5;   // [-] 0..20
  double discount = 0.99;    // [-] 0..1
  double clip = 0.2;         // [-] 0..1, PPO ratio clip
  double kld_weight = 10.0;  // [-] 0..1e4, alpha of Eq. 10
  double target_kl = 0.02;   // [-] 0..10, stop the passes of an epoch beyond this approx. KL
  // Training episodes run every clone for max_depth primitives (official use_early_stop
  // false); true ends a clone at the goal (this project's earlier rule, for ablations).
  bool stop_at_goal = false;
  std::string advantage_norm = "per_step";  // per_step (official, per rollout) | pool
  int passes = 3;                           // [count] 1..100 over each pool per epoch
  int minibatch = 1024;                     // [samples] 1..1e6
  double learning_rate = 3e-4;              // [-] 1e-7..1
  int num_epochs = 500;                     // [epochs] 1..1e6
  int save_every = 25;                      // [epochs] 1..1e6
  uint64_t seed = 0;
  std::string output_dir;
};

// One row of Table 1.
struct ControlRow {
  std::string name;
  std::string latent = "policy";           // policy | gaussian (the g-CVAE and random baselines)
  std::string policy;                      // path: policy checkpoint (latent policy)
  std::string predictor_1f, predictor_2f;  // path: override the models (e.g. g-CVAE)
  int keep = 0;              // [count] 0..64: 0 = no search (independent clones), else top-K
  bool policy_mean = false;  // use the policy mean instead of sampling
};

// `gamma evaluate control --config`: the Table-1 protocol.
struct EvaluateControlConfig {
  BodyModelConfig body;
  std::string markers;
  ModelsConfig models;
  SynthesisConfig synthesis;
  PolicyEnvConfig env;  // episodes = character-goal pairs (100 in the paper)
  SearchConfig search;  // cost weights of the top-K rows (children = clones / keep)
  std::vector<ControlRow> rows;
  int batch_episodes = 10;  // [count] 1..1000 simulated together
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
  double cell_size = 0.05;     // [m] 0.01..1, horizontal voxel size
  double cell_height = 0.02;   // [m] 0.005..1, vertical voxel size
  double agent_radius = 0.25;  // [m] 0..5, clearance kept from walls and obstacles
  double agent_height = 1.8;   // [m] 0.1..5, headroom needed
  double max_climb = 0.2;      // [m] 0..5, highest step walked up
  double max_slope = 45;       // [deg] 0..89, steepest walkable slope
  double min_region = 0.5;     // [m^2] 0..1e4, smaller islands are dropped
};

struct SceneConfig {
  std::string mesh;     // path: OBJ of the scene
  bool y_up = false;    // the OBJ is Y-up (default: Z-up, as AMASS)
  std::string navmesh;  // path: baked navmesh file; baked and saved here when missing
  NavmeshConfig bake;
};

// Scene terms of the populate search (section `avoid:`): every candidate primitive is
// judged against the scene map (src/scene/scene_map.h) and the other bodies of its batch.
struct AvoidConfig {
  bool enabled = true;              // off: only the pelvis-off-navmesh cost (the search before #17)
  double map_cell = 0.05;           // [m] 0.01..1, grid cell of the obstacle and walkable maps
  double penetration_slack = 0.02;  // [m] 0..1, a marker this far inside an obstacle rejects
  double walkable_slack = 0.05;    // [m] 0..1, a foot marker this far off the walkable area rejects
  double weight_off_navmesh = 10;  // [1/m] 0..1e4, cost per metre the pelvis ends off the navmesh
  double clearance = 0.35;         // [m] 0..2, marker distance to obstacles wanted
  double weight_clearance = 20;    // [1/m] 0..1e4, cost per metre a marker is nearer than that
  double min_separation = 0.6;     // [m] 0..10, pelvis distance kept between bodies (0: off)
  int resample = 1;                // [count] 0..100, re-draws before a rejected body stands
};

// `gamma populate --config`: bodies walking navmesh paths with the policy and search.
struct PopulateConfig {
  BodyModelConfig body;
  std::string markers;
  ModelsConfig models;
  std::string policy;  // path: policy checkpoint (empty: z ~ N(0, I) with the search)
  SynthesisConfig synthesis;
  SearchConfig search;
  SceneConfig scene;
  int num_bodies = 10;                             // [count] 1..10000
  std::vector<std::vector<double>> starts, goals;  // [[x, y], ...] optional; else random
  double min_path = 3;            // [m] 0..1000, random start-goal pairs at least this far apart
  double max_seconds = 60;        // [s] 1..36000 of motion per body at most
  double waypoint_thresh = 0.75;  // [m] 0.05..10, advance to the next waypoint within this
  double goal_thresh = 0.5;       // [m] 0.05..10, pelvis this close to the goal: reached, stands
  bool lookahead = true;          // head for the farthest waypoint in a straight walkable line
  AvoidConfig avoid;
  double betas_std = 1.0;  // [std-devs] 0..3
  int batch = 64;          // [bodies] 1..4096 simulated together
  uint64_t seed = 0;
  std::string output_dir;
  bool write_npz = true, write_details = true, write_glb = true;
};

PopulateConfig loadPopulateConfig(const std::string& path);
std::string toYaml(const PopulateConfig& c);

// `gamma evaluate scene --config`: the populate keys at the top level (scene, models,
// bodies, seeds) plus `variants:`, each a name and overrides of `avoid`, `search`,
// `lookahead` and `goal_thresh`; every variant populates the same plans.
struct SceneVariant {
  std::string name;
  AvoidConfig avoid;
  SearchConfig search;
  bool lookahead = true;
  double goal_thresh = 0.5;
};
struct EvaluateSceneConfig {
  PopulateConfig base;                 // output_dir: the evaluation folder
  std::vector<SceneVariant> variants;  // default: one, "scene_aware", the base's settings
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
