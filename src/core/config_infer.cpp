// Loaders and emitters of the inference configs (generate, evaluate, policy, populate):
// every field is described once, in the describe* functions below (key, member, range,
// unit, meaning); the same calls read the file, write the resolved config and generate
// docs/configs.md (core/config_section.h).
#include <yaml-cpp/yaml.h>

#include "core/config.h"
#include "core/config_section.h"

namespace gm {
using namespace config_detail;

namespace {

void readModels(Section s, ModelsConfig& m) {
  s.path("predictor_1f", m.predictor_1f, "`gamma train predictor` checkpoint with t_his 1");
  s.path("predictor_2f", m.predictor_2f, "checkpoint with t_his 2");
  s.path("regressor_male", m.regressor_male, "`gamma train regressor` checkpoint, male");
  s.path("regressor_female", m.regressor_female, "regressor checkpoint, female");
  s.path("regressor_neutral", m.regressor_neutral, "regressor checkpoint (neutral bodies only)");
  s.path("pose_prior", m.pose_prior, "`gamma train poseprior` checkpoint");
  s.finish();
}

void readSynthesisKeys(Section& s, SynthesisConfig& c) {
  s.number("reproj_factor", c.reproj_factor, 0, 1, "weight of reprojected markers",
           "share of the body-fitted markers in the next primitive's seed (paper 3.3)");
  s.boolean("blend_params", c.blend_params,
            "the official _blend_params (first two new frames averaged with their "
            "neighbours); off by default, unlike the official code: it adds foot skating "
            "and jerk here (docs/benchmarks.md)");
  s.boolean("use_2frame", c.use_2frame,
            "the 2-frame model after the first primitive (false: 1-frame only)");
  s.boolean("floor_anchor", c.floor_anchor,
            "not in the paper: keep each primitive's lowest marker at the start pose's "
            "height (the regressed translation drifts ~1-2 mm per primitive); false = official");
  s.number("workers", c.workers, 1, 64, "threads",
           "threads the candidates of each level are split over, by body (one intra-op "
           "thread each; OpenBLAS then runs single-threaded); another count rounds the "
           "products differently, which can change later choices of the search; the same "
           "count gives the same result");
}

void readSearch(Section s, SearchConfig& c) {
  s.number("children", c.children, 1, 1024, "count",
           "candidates drawn per kept node and level (1 = no search)");
  s.number("keep", c.keep, 1, 64, "count", "nodes kept per level (K; 1 = greedy)");
  s.number("floor_slack", c.floor_slack, 0, 1, "m",
           "tolerated lowest-marker distance to the floor");
  s.number("speed_slack", c.speed_slack, 0, 10, "m/s", "tolerated speed of the slowest marker");
  s.number("weight_floor", c.weight_floor, 0, 1e3, "1/m", "cost of the floor term");
  s.number("weight_skate", c.weight_skate, 0, 1e3, "s/m", "cost of the skate term");
  s.number("weight_goal", c.weight_goal, 0, 1e3, "1/m",
           "cost per metre of the last pelvis from the goal (xy)");
  s.number("weight_facing", c.weight_facing, 0, 1e3, "",
           "cost times (1 - cos) of the facing against the goal direction");
  s.choice("contact_markers", c.contact_markers, {"all", "feet"},
           "markers the floor and skate terms read: all = the official cost (lowest marker, "
           "slowest marker of all), feet = the six foot markers, skate per frame as the "
           "skating ratio counts it (docs/inference.md)");
  s.finish();
}

void readStart(Section s, StartConfig& c) {
  s.choice("source", c.source, {"pose_prior", "dataset"},
           "start poses from the pose prior or static poses of a prepared split");
  s.path("dataset", c.dataset, "prepared .h5 when source is dataset");
  s.choice("gender", c.gender, {"random", "male", "female"},
           "body model of each body (dataset: the data's own)");
  s.number("betas_std", c.betas_std, 0, 3, "std-devs", "spread of sampled betas (pose_prior)");
  s.number("spacing", c.spacing, 0, 100, "m", "bodies start on a grid of this pitch");
  s.finish();
  s.require(c.source != "dataset" || !c.dataset.empty(), s.full("dataset"),
            "a prepared .h5 file when start.source is dataset");
}

void readMarkers(Section& s, std::string& markers, const BodyModelConfig& body) {
  s.path("markers", markers, "marker-set JSON; empty: <body.model_dir>/markers_ssm2_67.json");
  if (markers.empty()) markers = body.model_dir + "/markers_ssm2_67.json";
}

void readSynthesis(Section& s, SynthesisConfig& c) {
  Section syn = s.sub("synthesis");
  readSynthesisKeys(syn, c);
  syn.finish();
}

void readEnv(Section s, PolicyEnvConfig& c) {
  s.number("area", c.area, 1, 1000, "m", "side of the square area; bodies start at its centre");
  s.number("goal_thresh", c.goal_thresh, 0.05, 10, "m",
           "horizontal pelvis distance that counts as reached");
  s.number("goal_min", c.goal_min, 0, 1000, "m", "goals at least this far (0 = anywhere)");
  s.number("goal_max", c.goal_max, 0, 1000, "m",
           "goals at most this far (0 = anywhere in the area)");
  s.number("max_depth", c.max_depth, 1, 10000, "primitives", "length of an episode");
  s.number("clones", c.clones, 1, 1024, "count", "copies of each start body");
  s.number("episodes", c.episodes, 1, 100000, "count",
           "per epoch (training) or in all (evaluation: character-goal pairs)");
  s.number("betas_std", c.betas_std, 0, 3, "std-devs", "spread of sampled betas");
  s.number("bonus_range", c.bonus_range, 1, 1000, "m",
           "L of the Eq. 9 goal bonus ((L - d*) / L)+ (official goal_disturb_sigma 10)");
  s.finish();
  s.require(c.goal_max == 0 || c.goal_max >= c.goal_min, s.full("goal_max"),
            "a value >= goal_min (or 0)");
}

void readReward(Section s, RewardConfig& c) {
  s.number("weight_path", c.weight_path, 0, 100, "", "Eq. 5");
  s.number("weight_ori", c.weight_ori, 0, 100, "", "Eq. 6 (official body_ori_weight)");
  s.number("weight_contact", c.weight_contact, 0, 100, "", "Eq. 7");
  s.number("weight_vposer", c.weight_vposer, 0, 100, "", "Eq. 8 (needs models.pose_prior)");
  s.number("weight_goal", c.weight_goal, 0, 100, "", "Eq. 9, added to every step of an episode");
  s.number("weight_collision", c.weight_collision, 0, 100, "",
           "DIMOS's exp(-2 N), N blocked floor cells (0.1 m) under the feet (training in rooms)");
  s.finish();
}

void readWrite(Section s, bool& npz, bool& details, bool& glb) {
  s.boolean("npz", npz, "AMASS-format SMPL-X npz per body");
  s.boolean("details", details, "primitive-level HDF5 per body");
  s.boolean("glb", glb, "animated skinned mesh per body");
  s.finish();
}

void describePolicy(Section& s, TrainPolicyConfig& c) {
  readBodyModel(s.sub("body"), c.body);
  readMarkers(s, c.markers, c.body);
  readModels(s.sub("models"), c.models);
  readSynthesis(s, c.synthesis);
  readEnv(s.sub("env"), c.env);
  readReward(s.sub("reward"), c.reward);
  Section rm = s.sub("rooms");
  rm.pathList("scenes", c.rooms.scenes,
              "episodes in these rooms (OBJs, or folders as `gamma scene rooms` writes); empty: "
              "the open ground of env.area");
  rm.number("min_path", c.rooms.min_path, 0, 100, "m", "start-goal pairs at least this far apart");
  rm.number("waypoint_thresh", c.rooms.waypoint_thresh, 0.05, 10, "m",
            "the policy's goal moves to the next navmesh waypoint within this");
  rm.number("agent_radius", c.rooms.agent_radius, 0.05, 1, "m", "the rooms' navmesh bake");
  rm.finish();
  Section m = s.sub("model");
  m.number("h_dim", c.h_dim, 8, 4096, "", "hidden width of actor and critic");
  m.number("n_blocks", c.n_blocks, 1, 20, "count", "residual blocks");
  m.number("map_cells", c.map_cells, 0, 64, "cells",
           "side of DIMOS's walkability map in the state (0: blind; 16 in DIMOS; needs rooms)");
  m.number("map_extent", c.map_extent, 0.2, 10, "m", "side of the map, centred on the pelvis");
  m.number("min_logvar", c.min_logvar, -20, 0, "", "lower clamp of the action log-variance");
  m.number("max_logvar", c.max_logvar, 0, 20, "", "upper clamp of the action log-variance");
  m.finish();
  Section p = s.sub("ppo");
  p.number("discount", c.discount, 0, 1, "", "reward discount");
  p.number("clip", c.clip, 0, 1, "", "PPO ratio clip");
  p.number("kld_weight", c.kld_weight, 0, 1e4, "alpha of Eq. 10",
           "weight of the KL term to N(0, I)");
  p.number("target_kl", c.target_kl, 0, 10, "",
           "stop the passes of an epoch beyond this approximate KL");
  p.boolean("stop_at_goal", c.stop_at_goal,
            "end a clone at the goal (false: the whole horizon, official use_early_stop "
            "false)");
  p.choice("advantage_norm", c.advantage_norm, {"per_step", "pool"},
           "advantages normalised per rollout and step (official) or over the pool");
  p.number("passes", c.passes, 1, 100, "count", "passes over each pool per epoch");
  p.number("minibatch", c.minibatch, 1, 1e6, "samples", "minibatch size");
  p.number("learning_rate", c.learning_rate, 1e-7, 1, "", "Adam learning rate");
  p.number("num_epochs", c.num_epochs, 1, 1e6, "epochs", "length of the training");
  p.number("save_every", c.save_every, 1, 1e6, "epochs", "checkpoint period");
  p.number("seed", c.seed, 0, 1e18, "", "random seed of bodies, goals and sampling");
  p.finish();
  s.path("output_dir", c.output_dir, "checkpoints, log.csv, plots and config.yaml go here");
  s.finish();
  s.require(!c.output_dir.empty(), "output_dir", "a folder for checkpoints and logs");
  s.require(c.map_cells == 0 || !c.rooms.scenes.empty(), "model.map_cells",
            "0 without rooms.scenes (a map needs a floor to see)");
}

void describeGenerate(Section& s, GenerateConfig& c) {
  readBodyModel(s.sub("body"), c.body);
  readMarkers(s, c.markers, c.body);
  readModels(s.sub("models"), c.models);
  readSynthesis(s, c.synthesis);
  readSearch(s.sub("search"), c.search);
  readStart(s.sub("start"), c.start);
  s.number("num_sequences", c.num_sequences, 1, 100000, "bodies", "sequences generated");
  s.number("duration", c.duration, 0.25, 36000, "s", "length of each sequence");
  s.number("batch", c.batch, 1, 4096, "bodies", "generated together");
  s.number("seed", c.seed, 0, 1e18, "", "random seed of bodies and latents");
  s.path("output_dir", c.output_dir, "folder for the generated motion");
  readWrite(s.sub("write"), c.write_npz, c.write_details, c.write_glb);
  s.finish();
  s.require(!c.output_dir.empty(), "output_dir", "a folder for the generated motion");
}

void describeRealism(Section& s, EvaluateRealismConfig& c) {
  readBodyModel(s.sub("body"), c.body);
  readMarkers(s, c.markers, c.body);
  readModels(s.sub("models"), c.models);
  readStart(s.sub("start"), c.start);
  s.number("num_sequences", c.num_sequences, 1, 100000, "per variant", "sequences scored");
  s.number("duration", c.duration, 0.25, 3600, "s", "length of each sequence");
  s.number("batch", c.batch, 1, 4096, "bodies", "generated together");
  s.number("seed", c.seed, 0, 1e18, "", "random seed (the same for every variant)");
  s.path("real_data", c.real_data, "held-out prepared .h5 scored as \"real\" (empty = none)");
  s.number("real_primitives", c.real_primitives, 1, 1e7, "count", "primitives of real data scored");
  s.choice("contact_markers", c.contact_markers, {"all", "feet"},
           "markers of the contact score: all, or the six DIMOS foot markers");
  s.path("output_dir", c.output_dir, "folder for the scores and plots");
  s.items("variants", c.variants, RealismVariant{}, ItemStyle{},
          "a list of mappings with a 'name' each",
          "columns of the box plot: {name, predictor_1f, predictor_2f, the synthesis keys, "
          "search} (empty model paths: the models: ones)",
          [](Section& v, RealismVariant& r) {
            v.string("name", r.name, "column label");
            v.require(!r.name.empty(), v.full("name"), "a non-empty name for the plot and tables");
            v.path("predictor_1f", r.predictor_1f, "overrides models.predictor_1f");
            v.path("predictor_2f", r.predictor_2f, "overrides models.predictor_2f");
            readSynthesisKeys(v, r.synthesis);
            readSearch(v.sub("search"), r.search);
            v.finish();
          });
  s.finish();
  s.require(!c.variants.empty(), "variants", "at least one variant");
  s.require(!c.output_dir.empty(), "output_dir", "a folder for the scores and plots");
}

void describeControl(Section& s, EvaluateControlConfig& c) {
  readBodyModel(s.sub("body"), c.body);
  readMarkers(s, c.markers, c.body);
  readModels(s.sub("models"), c.models);
  readSynthesis(s, c.synthesis);
  readEnv(s.sub("env"), c.env);
  readSearch(s.sub("search"), c.search);
  s.number("batch_episodes", c.batch_episodes, 1, 1000, "count", "episodes simulated together");
  s.number("seed", c.seed, 0, 1e18, "", "random seed of bodies and goals (the same per row)");
  s.path("output_dir", c.output_dir, "folder for the table");
  s.items("rows", c.rows, ControlRow{}, ItemStyle{}, "a list of mappings with a 'name' each",
          "rows of Table 1: {name, latent, policy, predictor_1f, predictor_2f, keep, "
          "policy_mean} (docs/inference.md)",
          [](Section& r, ControlRow& row) {
            r.string("name", row.name, "row label");
            r.require(!row.name.empty(), r.full("name"), "a non-empty row name");
            r.choice("latent", row.latent, {"policy", "gaussian"},
                     "latents from the policy or N(0, I) (the g-CVAE and random baselines)");
            r.path("policy", row.policy, "policy checkpoint (latent policy)");
            r.path("predictor_1f", row.predictor_1f, "overrides models.predictor_1f");
            r.path("predictor_2f", row.predictor_2f, "overrides models.predictor_2f");
            r.number("keep", row.keep, 0, 64, "count, 0 = no search",
                     "top-K search over the clones (0: independent clones)");
            r.boolean("policy_mean", row.policy_mean, "the policy mean instead of a sample");
            r.finish();
            r.require(row.latent != "policy" || !row.policy.empty(), r.full("policy"),
                      "a policy checkpoint when latent is policy");
          });
  s.finish();
  s.require(!c.rows.empty(), "rows", "at least one row");
  s.require(!c.output_dir.empty(), "output_dir", "a folder for the table");
}

}  // namespace

GenerateConfig loadGenerateConfig(const std::string& path) {
  return readYaml<GenerateConfig>(loadYamlFile(path), path, describeGenerate);
}
std::string toYaml(const GenerateConfig& c) {
  return emitYaml(c, describeGenerate);
}

EvaluateRealismConfig loadEvaluateRealismConfig(const std::string& path) {
  return readYaml<EvaluateRealismConfig>(loadYamlFile(path), path, describeRealism);
}
std::string toYaml(const EvaluateRealismConfig& c) {
  return emitYaml(c, describeRealism);
}

TrainPolicyConfig loadTrainPolicyConfig(const std::string& path) {
  return readYaml<TrainPolicyConfig>(loadYamlFile(path), path, describePolicy);
}
TrainPolicyConfig loadTrainPolicyConfigText(const std::string& text, const std::string& origin) {
  return readYaml<TrainPolicyConfig>(parseYamlText(text, origin), origin, describePolicy);
}
std::string toYaml(const TrainPolicyConfig& c) {
  return emitYaml(c, describePolicy);
}

EvaluateControlConfig loadEvaluateControlConfig(const std::string& path) {
  EvaluateControlConfig c;
  c.env.episodes = 100;  // the paper's 100 character-goal pairs
  return readYaml(loadYamlFile(path), path, describeControl, c);
}
std::string toYaml(const EvaluateControlConfig& c) {
  return emitYaml(c, describeControl);
}

namespace {

void readAvoid(Section s, AvoidConfig& c) {
  s.boolean("enabled", c.enabled,
            "judge candidates against the scene map and the other bodies (off: only the "
            "pelvis-off-navmesh cost)");
  s.number("map_cell", c.map_cell, 0.01, 1, "m", "grid cell of the obstacle and walkable maps");
  s.number("penetration_slack", c.penetration_slack, 0, 1, "m",
           "a marker this far inside an obstacle rejects its candidate");
  s.number("walkable_slack", c.walkable_slack, 0, 1, "m",
           "a foot marker this far off the walkable area rejects its candidate");
  s.number("weight_off_navmesh", c.weight_off_navmesh, 0, 1e4, "1/m",
           "cost per metre the pelvis ends a primitive off the navmesh");
  s.number("clearance", c.clearance, 0, 2, "m", "marker distance to obstacles wanted");
  s.number("weight_clearance", c.weight_clearance, 0, 1e4, "1/m",
           "cost per metre a marker is nearer than clearance");
  s.number("min_separation", c.min_separation, 0, 10, "m",
           "pelvis distance kept between bodies (0: off)");
  s.number("resample", c.resample, 0, 100, "count",
           "re-draws before a body whose candidates are all rejected stands");
  s.number("limb_radius", c.limb_radius, 0, 0.2, "m",
           "capsules of this radius along the limbs between markers are judged too (0: the "
           "markers only)");
  s.finish();
}

void readCrowd(Section s, CrowdConfig& c) {
  s.boolean("enabled", c.enabled,
            "bodies follow a crowd of DetourCrowd agents with a cooperative plan (off: each "
            "body follows its navmesh waypoints, src/scene/path_follow.h)");
  s.number("radius_margin", c.radius_margin, 0, 1, "m",
           "added to half of avoid.min_separation for each agent's disc");
  s.boolean("radius_from_body", c.radius_from_body,
            "the disc holds the body's start pose instead (its farthest marker from the "
            "pelvis, plus radius_margin), when that is larger");
  s.number("max_speed", c.max_speed, 0.1, 5, "m/s",
           "fastest planned walk (the shipped models walk 1.0-1.3 m/s)");
  s.number("max_acceleration", c.max_acceleration, 0.1, 50, "m/s^2",
           "largest change of planned velocity");
  s.number("avoidance_quality", c.avoidance_quality, -1, 3, "level",
           "DetourCrowd's velocity-sampling avoidance on top of the plan: -1 off, 0 low .. 3 "
           "high (Recast's presets)");
  s.number("separation_weight", c.separation_weight, 0, 100, "",
           "DetourCrowd's push away from neighbours closer than the agents' discs (0: off)");
  s.number("lead", c.lead, 0.1, 10, "m",
           "the goal of the policy and the search: the point of the agent's plan this far "
           "(at max_speed) after the primitive's end");
  s.number("stand_speed", c.stand_speed, 0, 5, "m/s",
           "a planned speed below this makes the body stand for the primitive (it waits)");
  s.number("substep", c.substep, 0.005, 0.25, "s", "crowd update step within a primitive");
  s.number("plan_cell", c.plan_cell, 0.05, 1, "m", "grid cell of the cooperative plan");
  s.number("plan_window", c.plan_window, 0.5, 60, "s",
           "time the cooperative plan looks ahead (planned again every primitive)");
  s.finish();
}

void readScene(Section sc, SceneConfig& c, bool mesh_required = true) {
  sc.path("mesh", c.mesh, "OBJ of the scene");
  sc.boolean("y_up", c.y_up, "the OBJ is Y-up (default: Z-up, as AMASS)");
  sc.path("navmesh", c.navmesh, "baked navmesh file; baked and saved here when missing");
  Section b = sc.sub("bake");
  NavmeshConfig& n = c.bake;
  b.number("cell_size", n.cell_size, 0.01, 1, "m", "horizontal voxel size");
  b.number("cell_height", n.cell_height, 0.005, 1, "m", "vertical voxel size");
  b.number("agent_radius", n.agent_radius, 0, 5, "m", "clearance kept from walls and obstacles");
  b.number("agent_height", n.agent_height, 0.1, 5, "m", "headroom needed");
  b.number("max_climb", n.max_climb, 0, 5, "m", "highest step walked up");
  b.number("max_slope", n.max_slope, 0, 89, "deg", "steepest walkable slope");
  b.number("min_region", n.min_region, 0, 1e4, "m^2", "smaller walkable islands are dropped");
  b.finish();
  sc.finish();
  sc.require(!c.mesh.empty() || !mesh_required, sc.full("mesh"), "a path to the scene OBJ");
}

// The populate keys of section s (the caller finishes s).
void readPopulate(Section& s, PopulateConfig& c, bool mesh_required = true) {
  readBodyModel(s.sub("body"), c.body);
  readMarkers(s, c.markers, c.body);
  readModels(s.sub("models"), c.models);
  s.path("policy", c.policy, "policy checkpoint (empty: z ~ N(0, I) with the search)");
  readSynthesis(s, c.synthesis);
  readSearch(s.sub("search"), c.search);
  readScene(s.sub("scene"), c.scene, mesh_required);
  s.number("num_bodies", c.num_bodies, 1, 10000, "count", "bodies in the scene");
  s.points("starts", c.starts, "start of each body, one per body (empty: random)");
  s.points("goals", c.goals, "goal of each body, one per body (empty: random)");
  s.number("min_path", c.min_path, 0, 1000, "m", "random start-goal pairs at least this far apart");
  s.number("max_seconds", c.max_seconds, 1, 36000, "s", "motion per body at most");
  s.number("waypoint_thresh", c.waypoint_thresh, 0.05, 10, "m",
           "advance to the next waypoint within this (waypoint follower)");
  s.number("goal_thresh", c.goal_thresh, 0.05, 10, "m",
           "pelvis this close to the goal: reached, and the body stands");
  s.boolean("lookahead", c.lookahead,
            "head for the farthest waypoint in a straight walkable line (waypoint follower)");
  readCrowd(s.sub("crowd"), c.crowd);
  readAvoid(s.sub("avoid"), c.avoid);
  s.number("betas_std", c.betas_std, 0, 3, "std-devs", "spread of sampled betas");
  s.number("batch", c.batch, 1, 4096, "bodies", "simulated together");
  s.number("seed", c.seed, 0, 1e18, "", "random seed of bodies, plans and latents");
  s.boolean("interact", c.interact,
            "bodies see each other (separation, stepping aside); false: each as if alone");
  s.path("output_dir", c.output_dir, "folder for the population");
  readWrite(s.sub("write"), c.write_npz, c.write_details, c.write_glb);
  const std::string n = std::to_string(c.num_bodies);
  s.require(c.starts.empty() || static_cast<int>(c.starts.size()) == c.num_bodies, "starts",
            "one point per body (num_bodies = " + n + ")");
  s.require(c.goals.empty() || static_cast<int>(c.goals.size()) == c.num_bodies, "goals",
            "one point per body (num_bodies = " + n + ")");
  s.require(!c.output_dir.empty(), "output_dir", "a folder for the population");
  s.require(c.interact || !c.crowd.enabled, "interact",
            "true with crowd.enabled (a crowd's agents always see each other)");
}

void describePopulate(Section& s, PopulateConfig& c) {
  readPopulate(s, c);
  s.finish();
}

void describeEvaluateScene(Section& s, EvaluateSceneConfig& c) {
  s.choice("protocol", c.protocol, {"population", "single"},
           "population: num_bodies bodies together in scene.mesh; single: DIMOS's protocol, "
           "pairs_per_scene start-goal pairs per scene of `scenes`, each body as if alone "
           "(docs/inference.md)");
  const bool single = c.protocol == "single";
  readPopulate(s, c.base, !single);
  s.pathList("scenes", c.scenes,
             "protocol single: scene OBJs, or folders whose *.obj are scenes (e.g. `gamma scene "
             "rooms` output); a navmesh NAME.nav.bin beside NAME.obj baked for scene.bake is used");
  s.number("pairs_per_scene", c.pairs_per_scene, 1, 100000, "pairs",
           "protocol single: random start-goal pairs (min_path apart) per scene");
  s.integers("seeds", c.seeds, 0, 1e18,
             "seeds every variant runs on, one population each (default: [seed])");
  SceneVariant proto;
  proto.avoid = c.base.avoid;
  proto.crowd = c.base.crowd;
  proto.search = c.base.search;
  proto.goal_thresh = c.base.goal_thresh;
  const std::string expect =
      "a list of variants, each {name, avoid, crowd, search, goal_thresh, policy}";
  const bool given = s.items(
      "variants", c.variants, proto, ItemStyle{}, expect,
      "populations compared on the same plans: a name and overrides of the keys above "
      "(default: one, scene_aware, with the keys above)",
      [&c](Section& v, SceneVariant& sv) {
        v.string("name", sv.name, "variant label; names its folder");
        v.require(!sv.name.empty() && sv.name.find_first_of("/\\ ") == std::string::npos,
                  v.full("name"), "a name without spaces or slashes (it names a folder)");
        for (const auto& o : c.variants)
          v.require(o.name != sv.name, v.full("name"), "a name not used by another variant");
        readAvoid(v.sub("avoid"), sv.avoid);
        readCrowd(v.sub("crowd"), sv.crowd);
        readSearch(v.sub("search"), sv.search);
        v.number("goal_thresh", sv.goal_thresh, 0.05, 10, "m", "overrides goal_thresh");
        v.path("policy", sv.policy, "overrides policy (empty: the policy above)");
        if (sv.policy.empty()) sv.policy = c.base.policy;
        v.finish();
      });
  s.finish();
  s.require(!given || !c.variants.empty(), "variants", expect);
  s.require(!single || !c.scenes.empty(), "scenes", "at least one OBJ or folder (protocol single)");
  s.require(!single || c.base.scene.mesh.empty(), "scene.mesh",
            "no mesh with protocol single (its scenes are listed under scenes:)");
  s.require(single || c.scenes.empty(), "scenes", "no scenes with protocol population");
  s.require(!single || (c.base.starts.empty() && c.base.goals.empty()), "starts",
            "no given starts or goals with protocol single (its pairs are random)");
  s.require(!single || c.seeds.size() <= 1, "seeds",
            "one seed with protocol single (the pairs of every scene come from it)");
  for (const auto& v : c.variants)
    s.require(!single || !v.crowd.enabled, "variants",
              "no crowd with protocol single (its bodies do not interact): " + v.name);
  if (!given && s.reading()) {
    proto.name = "scene_aware";
    c.variants.push_back(proto);
  }
}

}  // namespace

PopulateConfig loadPopulateConfig(const std::string& path) {
  PopulateConfig c;
  c.search.children = 8;
  return readYaml(loadYamlFile(path), path, describePopulate, c);
}
std::string toYaml(const PopulateConfig& c) {
  return emitYaml(c, describePopulate);
}

EvaluateSceneConfig loadEvaluateSceneConfig(const std::string& path) {
  EvaluateSceneConfig c;
  c.base.search.children = 8;
  return readYaml(loadYamlFile(path), path, describeEvaluateScene, c);
}
std::string toYaml(const EvaluateSceneConfig& c) {
  return emitYaml(c, describeEvaluateScene);
}

}  // namespace gm
