#include "rl/rl_config.h"

#include "core/config_section.h"
#include "models/gamma_policy.h"

namespace gm {
using namespace config_detail;

namespace {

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
  s.number("weight_progress", c.weight_progress, 0, 100, "",
           "ours, not the paper's: (d_first - d_last) / (progress_speed * duration) clamped to "
           "[0, 1], the pelvis's closing speed on the goal over the primitive (0: off)");
  s.number("progress_speed", c.progress_speed, 0.1, 20, "m/s",
           "closing speed that earns the whole progress term (real runs reach 2.5)");
  s.number("weight_arrive", c.weight_arrive, 0, 100, "",
           "ours, not the paper's: exp(-v / arrive_speed) for a pelvis within arrive_radius of "
           "the goal at the primitive's end, v its horizontal speed over the last two frames, "
           "so that a body stops at its goal instead of running through it (0: off)");
  s.number("arrive_radius", c.arrive_radius, 0.05, 20, "m",
           "pelvis-goal distance within which the arrive term pays");
  s.number("arrive_speed", c.arrive_speed, 0.01, 10, "m/s",
           "pelvis speed at which the arrive term falls to 1/e");
  s.number("rest_radius", c.rest_radius, 0, 20, "m",
           "ours, not the paper's: a primitive that starts with the pelvis this near the goal "
           "earns exp(-v / arrive_speed) in place of the path (Eq. 5) and progress terms, which "
           "pay for travel a body at its goal should not do (0: off)");
  s.boolean("rest_graded", c.rest_graded,
            "scale that rest term by 1 - d / rest_radius, d the pelvis-goal distance at the "
            "primitive's end, so that rest nearer the goal pays more (false: the same within "
            "the radius)");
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
  m.number("map_margin", c.map_margin, 0, 1, "m",
           "map cells and the collision reward count as walkable this far inside the walkable "
           "area (0.2: DIMOS's navmesh, baked with a 0.2 m agent radius)");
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
  p.number("patience", c.patience, 0, 1e6, "epochs",
           "stop once the training success has not beaten its best for this many epochs "
           "(the best epoch is checkpoints/best.pt either way; 0: run all num_epochs)");
  p.number("save_every", c.save_every, 1, 1e6, "epochs", "checkpoint period");
  p.number("seed", c.seed, 0, 1e18, "", "random seed of bodies, goals and sampling");
  p.finish();
  s.path("output_dir", c.output_dir, "checkpoints, log.csv, plots and config.yaml go here");
  s.finish();
  s.require(!c.output_dir.empty(), "output_dir", "a folder for checkpoints and logs");
  s.require(c.map_cells == 0 || !c.rooms.scenes.empty(), "model.map_cells",
            "0 without rooms.scenes (a map needs a floor to see)");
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
  ControlRow proto;  // rows start from the top-level synthesis and search keys
  proto.synthesis = c.synthesis;
  proto.search = c.search;
  s.items("rows", c.rows, proto, ItemStyle{}, "a list of mappings with a 'name' each",
          "rows of Table 1: {name, latent, policy, predictor_1f, predictor_2f, keep, "
          "policy_mean, fast_policy, fast_share, synthesis, search} (docs/inference.md)",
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
            r.path("fast_policy", row.fast_policy,
                   "second policy drawing fast_share of every node's children (search rows)");
            r.number("fast_share", row.fast_share, 0, 1, "fraction",
                     "share of each node's children drawn from fast_policy");
            readSynthesis(r, row.synthesis);          // keys not given: the top-level synthesis'
            readSearch(r.sub("search"), row.search);  // and search's
            r.finish();
            r.require(row.fast_policy.empty() || (row.latent == "policy" && row.keep > 0),
                      r.full("fast_policy"), "a search row (keep > 0) with latent policy");
            r.require(row.latent != "policy" || !row.policy.empty(), r.full("policy"),
                      "a policy checkpoint when latent is policy");
          });
  s.finish();
  s.require(!c.rows.empty(), "rows", "at least one row");
  s.require(!c.output_dir.empty(), "output_dir", "a folder for the table");
}

}  // namespace

TrainPolicyConfig loadTrainPolicyConfig(const std::string& path) {
  return readYaml<TrainPolicyConfig>(loadYamlFile(path), path, describePolicy);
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

GammaPolicyOptions policyOptionsFor(const TrainPolicyConfig& c, int64_t K, int64_t z_dim) {
  GammaPolicyOptions o;
  o.state_dim(2 * K * 3).h_dim(c.h_dim).z_dim(z_dim).n_blocks(c.n_blocks);
  o.min_logvar(c.min_logvar).max_logvar(c.max_logvar);
  o.map_cells(c.map_cells).map_extent(c.map_extent).map_margin(c.map_margin);
  return o;
}

}  // namespace gm
