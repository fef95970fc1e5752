// Loaders of the inference configs (generate, evaluate); the structs and the units and
// ranges of every field are in config.h.
#include <yaml-cpp/yaml.h>

#include "core/config.h"
#include "core/config_section.h"

namespace gm {
using namespace config_detail;

namespace {

void readModels(Section s, ModelsConfig& m) {
  s.path("predictor_1f", m.predictor_1f);
  s.path("predictor_2f", m.predictor_2f);
  s.path("regressor_male", m.regressor_male);
  s.path("regressor_female", m.regressor_female);
  s.path("regressor_neutral", m.regressor_neutral);
  s.path("pose_prior", m.pose_prior);
  s.finish();
}

void readSynthesisKeys(Section& s, SynthesisConfig& c) {
  s.number("reproj_factor", c.reproj_factor, 0, 1, "weight of reprojected markers");
  s.boolean("blend_params", c.blend_params);
  s.boolean("use_2frame", c.use_2frame);
  s.boolean("floor_anchor", c.floor_anchor);
}

void readSearch(Section s, SearchConfig& c) {
  s.number("children", c.children, 1, 1024, "count");
  s.number("keep", c.keep, 1, 64, "count");
  s.number("floor_slack", c.floor_slack, 0, 1, "m");
  s.number("speed_slack", c.speed_slack, 0, 10, "m/s");
  s.number("weight_floor", c.weight_floor, 0, 1e3, "1/m");
  s.number("weight_skate", c.weight_skate, 0, 1e3, "s/m");
  s.number("weight_goal", c.weight_goal, 0, 1e3, "1/m");
  s.number("weight_facing", c.weight_facing, 0, 1e3, "");
  s.choice("contact_markers", c.contact_markers, {"all", "feet"});
  s.finish();
}

void readStart(Section s, StartConfig& c) {
  s.choice("source", c.source, {"pose_prior", "dataset"});
  s.path("dataset", c.dataset);
  s.choice("gender", c.gender, {"random", "male", "female"});
  s.number("betas_std", c.betas_std, 0, 3, "std-devs");
  s.number("spacing", c.spacing, 0, 100, "m");
  s.finish();
  if (c.source == "dataset" && c.dataset.empty())
    s.fail(s.full("dataset"), "a prepared .h5 file when start.source is dataset");
}

void readMarkers(Section& s, std::string& markers, const BodyModelConfig& body) {
  s.path("markers", markers);
  if (markers.empty()) markers = body.model_dir + "/markers_ssm2_67.json";
}

void readEnv(Section s, PolicyEnvConfig& c) {
  s.number("area", c.area, 1, 1000, "m");
  s.number("goal_thresh", c.goal_thresh, 0.05, 10, "m");
  s.number("goal_min", c.goal_min, 0, 1000, "m");
  s.number("goal_max", c.goal_max, 0, 1000, "m");
  s.number("max_depth", c.max_depth, 1, 10000, "primitives");
  s.number("clones", c.clones, 1, 1024, "count");
  s.number("episodes", c.episodes, 1, 100000, "count");
  s.number("betas_std", c.betas_std, 0, 3, "std-devs");
  s.number("bonus_range", c.bonus_range, 1, 1000, "m");
  s.finish();
  if (c.goal_max > 0 && c.goal_max < c.goal_min)
    s.fail(s.full("goal_max"), "a value >= goal_min (or 0)");
}

void readReward(Section s, RewardConfig& c) {
  s.number("weight_path", c.weight_path, 0, 100, "");
  s.number("weight_ori", c.weight_ori, 0, 100, "");
  s.number("weight_contact", c.weight_contact, 0, 100, "");
  s.number("weight_vposer", c.weight_vposer, 0, 100, "");
  s.number("weight_goal", c.weight_goal, 0, 100, "");
  s.finish();
}

TrainPolicyConfig parsePolicy(const YAML::Node& root, const std::string& path) {
  TrainPolicyConfig c;
  Section s(root, path, "");
  readBodyModel(s.sub("body"), c.body);
  readMarkers(s, c.markers, c.body);
  readModels(s.sub("models"), c.models);
  Section syn = s.sub("synthesis");
  readSynthesisKeys(syn, c.synthesis);
  syn.finish();
  readEnv(s.sub("env"), c.env);
  readReward(s.sub("reward"), c.reward);
  Section m = s.sub("model");
  m.number("h_dim", c.h_dim, 8, 4096, "");
  m.number("n_blocks", c.n_blocks, 1, 20, "count");
  m.number("min_logvar", c.min_logvar, -20, 0, "");
  m.number("max_logvar", c.max_logvar, 0, 20, "");
  m.finish();
  Section p = s.sub("ppo");
  p.number("discount", c.discount, 0, 1, "");
  p.number("clip", c.clip, 0, 1, "");
  p.number("kld_weight", c.kld_weight, 0, 1e4, "alpha of Eq. 10");
  p.number("target_kl", c.target_kl, 0, 10, "");
  p.boolean("stop_at_goal", c.stop_at_goal);
  p.choice("advantage_norm", c.advantage_norm, {"per_step", "pool"});
  p.number("passes", c.passes, 1, 100, "count");
  p.number("minibatch", c.minibatch, 1, 1e6, "samples");
  p.number("learning_rate", c.learning_rate, 1e-7, 1, "");
  p.number("num_epochs", c.num_epochs, 1, 1e6, "epochs");
  p.number("save_every", c.save_every, 1, 1e6, "epochs");
  p.number("seed", c.seed, 0, 1e18, "");
  p.finish();
  s.path("output_dir", c.output_dir);
  s.finish();
  if (c.output_dir.empty()) s.fail("output_dir", "a folder for checkpoints and logs");
  return c;
}

}  // namespace

GenerateConfig loadGenerateConfig(const std::string& path) {
  GenerateConfig c;
  Section s(loadYamlFile(path), path, "");
  readBodyModel(s.sub("body"), c.body);
  readMarkers(s, c.markers, c.body);
  readModels(s.sub("models"), c.models);
  Section syn = s.sub("synthesis");
  readSynthesisKeys(syn, c.synthesis);
  syn.finish();
  readSearch(s.sub("search"), c.search);
  readStart(s.sub("start"), c.start);
  s.number("num_sequences", c.num_sequences, 1, 100000, "bodies");
  s.number("duration", c.duration, 0.25, 36000, "s");
  s.number("batch", c.batch, 1, 4096, "bodies");
  s.number("seed", c.seed, 0, 1e18, "");
  s.path("output_dir", c.output_dir);
  Section w = s.sub("write");
  w.boolean("npz", c.write_npz);
  w.boolean("details", c.write_details);
  w.boolean("glb", c.write_glb);
  w.finish();
  s.finish();
  if (c.output_dir.empty()) s.fail("output_dir", "a folder for the generated motion");
  return c;
}

EvaluateRealismConfig loadEvaluateRealismConfig(const std::string& path) {
  EvaluateRealismConfig c;
  Section s(loadYamlFile(path), path, "");
  readBodyModel(s.sub("body"), c.body);
  readMarkers(s, c.markers, c.body);
  readModels(s.sub("models"), c.models);
  readStart(s.sub("start"), c.start);
  s.number("num_sequences", c.num_sequences, 1, 100000, "per variant");
  s.number("duration", c.duration, 0.25, 3600, "s");
  s.number("batch", c.batch, 1, 4096, "bodies");
  s.number("seed", c.seed, 0, 1e18, "");
  s.path("real_data", c.real_data);
  s.number("real_primitives", c.real_primitives, 1, 1e7, "count");
  s.choice("contact_markers", c.contact_markers, {"all", "feet"});
  s.path("output_dir", c.output_dir);
  s.note("variants", "a list of {name, predictor_1f, predictor_2f, synthesis, search}");
  YAML::Node vs = s.take("variants");
  if (vs) {
    if (!vs.IsSequence()) s.fail("variants", "a list of mappings with a 'name' each");
    for (size_t i = 0; i < vs.size(); ++i) {
      Section v(vs[i], path, "variants[" + std::to_string(i) + "]");
      RealismVariant r;
      v.string("name", r.name);
      if (r.name.empty()) v.fail(v.full("name"), "a non-empty name for the plot and tables");
      v.path("predictor_1f", r.predictor_1f);
      v.path("predictor_2f", r.predictor_2f);
      readSynthesisKeys(v, r.synthesis);
      readSearch(v.sub("search"), r.search);
      v.finish();
      c.variants.push_back(r);
    }
  }
  s.finish();
  if (c.variants.empty()) s.fail("variants", "at least one variant");
  if (c.output_dir.empty()) s.fail("output_dir", "a folder for the scores and plots");
  return c;
}

TrainPolicyConfig loadTrainPolicyConfig(const std::string& path) {
  return parsePolicy(loadYamlFile(path), path);
}

TrainPolicyConfig loadTrainPolicyConfigText(const std::string& text, const std::string& origin) {
  return parsePolicy(parseYamlText(text, origin), origin);
}

EvaluateControlConfig loadEvaluateControlConfig(const std::string& path) {
  EvaluateControlConfig c;
  c.env.episodes = 100;
  Section s(loadYamlFile(path), path, "");
  readBodyModel(s.sub("body"), c.body);
  readMarkers(s, c.markers, c.body);
  readModels(s.sub("models"), c.models);
  Section syn = s.sub("synthesis");
  readSynthesisKeys(syn, c.synthesis);
  syn.finish();
  readEnv(s.sub("env"), c.env);
  readSearch(s.sub("search"), c.search);
  s.number("batch_episodes", c.batch_episodes, 1, 1000, "count");
  s.number("seed", c.seed, 0, 1e18, "");
  s.path("output_dir", c.output_dir);
  s.note("rows", "a list of {name, method, policy, ...} (docs/inference.md)");
  YAML::Node rs = s.take("rows");
  if (rs) {
    if (!rs.IsSequence()) s.fail("rows", "a list of mappings with a 'name' each");
    for (size_t i = 0; i < rs.size(); ++i) {
      Section r(rs[i], path, "rows[" + std::to_string(i) + "]");
      ControlRow row;
      r.string("name", row.name);
      if (row.name.empty()) r.fail(r.full("name"), "a non-empty row name");
      r.choice("latent", row.latent, {"policy", "gaussian"});
      r.path("policy", row.policy);
      r.path("predictor_1f", row.predictor_1f);
      r.path("predictor_2f", row.predictor_2f);
      r.number("keep", row.keep, 0, 64, "count, 0 = no search");
      r.boolean("policy_mean", row.policy_mean);
      r.finish();
      if (row.latent == "policy" && row.policy.empty())
        r.fail(r.full("policy"), "a policy checkpoint when latent is policy");
      c.rows.push_back(row);
    }
  }
  s.finish();
  if (c.rows.empty()) s.fail("rows", "at least one row");
  if (c.output_dir.empty()) s.fail("output_dir", "a folder for the table");
  return c;
}

namespace {
void emitSearch(YAML::Emitter& e, const SearchConfig& q) {
  e << YAML::Key << "search" << YAML::Value << YAML::BeginMap;
  kv(e, "children", q.children);
  kv(e, "keep", q.keep);
  kv(e, "floor_slack", q.floor_slack);
  kv(e, "speed_slack", q.speed_slack);
  kv(e, "weight_floor", q.weight_floor);
  kv(e, "weight_skate", q.weight_skate);
  kv(e, "weight_goal", q.weight_goal);
  kv(e, "weight_facing", q.weight_facing);
  kv(e, "contact_markers", q.contact_markers);
  e << YAML::EndMap;
}

void emitModels(YAML::Emitter& e, const ModelsConfig& m) {
  e << YAML::Key << "models" << YAML::Value << YAML::BeginMap;
  kv(e, "predictor_1f", m.predictor_1f);
  kv(e, "predictor_2f", m.predictor_2f);
  kv(e, "regressor_male", m.regressor_male);
  kv(e, "regressor_female", m.regressor_female);
  kv(e, "regressor_neutral", m.regressor_neutral);
  kv(e, "pose_prior", m.pose_prior);
  e << YAML::EndMap;
}
void emitSynthesisKeys(YAML::Emitter& e, const SynthesisConfig& c) {
  kv(e, "reproj_factor", c.reproj_factor);
  kv(e, "blend_params", c.blend_params);
  kv(e, "use_2frame", c.use_2frame);
  kv(e, "floor_anchor", c.floor_anchor);
}
void emitStart(YAML::Emitter& e, const StartConfig& c) {
  e << YAML::Key << "start" << YAML::Value << YAML::BeginMap;
  kv(e, "source", c.source);
  kv(e, "dataset", c.dataset);
  kv(e, "gender", c.gender);
  kv(e, "betas_std", c.betas_std);
  kv(e, "spacing", c.spacing);
  e << YAML::EndMap;
}
}  // namespace

std::string toYaml(const GenerateConfig& c) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  emitBody(e, c.body);
  kv(e, "markers", c.markers);
  emitModels(e, c.models);
  e << YAML::Key << "synthesis" << YAML::Value << YAML::BeginMap;
  emitSynthesisKeys(e, c.synthesis);
  e << YAML::EndMap;
  emitSearch(e, c.search);
  emitStart(e, c.start);
  kv(e, "num_sequences", c.num_sequences);
  kv(e, "duration", c.duration);
  kv(e, "batch", c.batch);
  kv(e, "seed", c.seed);
  kv(e, "output_dir", c.output_dir);
  e << YAML::Key << "write" << YAML::Value << YAML::BeginMap;
  kv(e, "npz", c.write_npz);
  kv(e, "details", c.write_details);
  kv(e, "glb", c.write_glb);
  e << YAML::EndMap << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

std::string toYaml(const EvaluateRealismConfig& c) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  emitBody(e, c.body);
  kv(e, "markers", c.markers);
  emitModels(e, c.models);
  emitStart(e, c.start);
  kv(e, "num_sequences", c.num_sequences);
  kv(e, "duration", c.duration);
  kv(e, "batch", c.batch);
  kv(e, "seed", c.seed);
  kv(e, "real_data", c.real_data);
  kv(e, "real_primitives", c.real_primitives);
  kv(e, "contact_markers", c.contact_markers);
  kv(e, "output_dir", c.output_dir);
  e << YAML::Key << "variants" << YAML::Value << YAML::BeginSeq;
  for (const auto& v : c.variants) {
    e << YAML::BeginMap;
    kv(e, "name", v.name);
    kv(e, "predictor_1f", v.predictor_1f);
    kv(e, "predictor_2f", v.predictor_2f);
    emitSynthesisKeys(e, v.synthesis);
    emitSearch(e, v.search);
    e << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

namespace {
void emitEnv(YAML::Emitter& e, const PolicyEnvConfig& c) {
  e << YAML::Key << "env" << YAML::Value << YAML::BeginMap;
  kv(e, "area", c.area);
  kv(e, "goal_thresh", c.goal_thresh);
  kv(e, "goal_min", c.goal_min);
  kv(e, "goal_max", c.goal_max);
  kv(e, "max_depth", c.max_depth);
  kv(e, "clones", c.clones);
  kv(e, "episodes", c.episodes);
  kv(e, "betas_std", c.betas_std);
  kv(e, "bonus_range", c.bonus_range);
  e << YAML::EndMap;
}
}  // namespace

std::string toYaml(const TrainPolicyConfig& c) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  emitBody(e, c.body);
  kv(e, "markers", c.markers);
  emitModels(e, c.models);
  e << YAML::Key << "synthesis" << YAML::Value << YAML::BeginMap;
  emitSynthesisKeys(e, c.synthesis);
  e << YAML::EndMap;
  emitEnv(e, c.env);
  e << YAML::Key << "reward" << YAML::Value << YAML::BeginMap;
  kv(e, "weight_path", c.reward.weight_path);
  kv(e, "weight_ori", c.reward.weight_ori);
  kv(e, "weight_contact", c.reward.weight_contact);
  kv(e, "weight_vposer", c.reward.weight_vposer);
  kv(e, "weight_goal", c.reward.weight_goal);
  e << YAML::EndMap;
  e << YAML::Key << "model" << YAML::Value << YAML::BeginMap;
  kv(e, "h_dim", c.h_dim);
  kv(e, "n_blocks", c.n_blocks);
  kv(e, "min_logvar", c.min_logvar);
  kv(e, "max_logvar", c.max_logvar);
  e << YAML::EndMap;
  e << YAML::Key << "ppo" << YAML::Value << YAML::BeginMap;
  kv(e, "discount", c.discount);
  kv(e, "clip", c.clip);
  kv(e, "kld_weight", c.kld_weight);
  kv(e, "target_kl", c.target_kl);
  kv(e, "stop_at_goal", c.stop_at_goal);
  kv(e, "advantage_norm", c.advantage_norm);
  kv(e, "passes", c.passes);
  kv(e, "minibatch", c.minibatch);
  kv(e, "learning_rate", c.learning_rate);
  kv(e, "num_epochs", c.num_epochs);
  kv(e, "save_every", c.save_every);
  kv(e, "seed", c.seed);
  e << YAML::EndMap;
  kv(e, "output_dir", c.output_dir);
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

std::string toYaml(const EvaluateControlConfig& c) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  emitBody(e, c.body);
  kv(e, "markers", c.markers);
  emitModels(e, c.models);
  e << YAML::Key << "synthesis" << YAML::Value << YAML::BeginMap;
  emitSynthesisKeys(e, c.synthesis);
  e << YAML::EndMap;
  emitEnv(e, c.env);
  emitSearch(e, c.search);
  kv(e, "batch_episodes", c.batch_episodes);
  kv(e, "seed", c.seed);
  kv(e, "output_dir", c.output_dir);
  e << YAML::Key << "rows" << YAML::Value << YAML::BeginSeq;
  for (const auto& r : c.rows) {
    e << YAML::BeginMap;
    kv(e, "name", r.name);
    kv(e, "latent", r.latent);
    kv(e, "policy", r.policy);
    kv(e, "predictor_1f", r.predictor_1f);
    kv(e, "predictor_2f", r.predictor_2f);
    kv(e, "keep", r.keep);
    kv(e, "policy_mean", r.policy_mean);
    e << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

namespace {

void readAvoid(Section s, AvoidConfig& c) {
  s.boolean("enabled", c.enabled);
  s.number("map_cell", c.map_cell, 0.01, 1, "m");
  s.number("penetration_slack", c.penetration_slack, 0, 1, "m");
  s.number("walkable_slack", c.walkable_slack, 0, 1, "m");
  s.number("weight_off_navmesh", c.weight_off_navmesh, 0, 1e4, "1/m");
  s.number("clearance", c.clearance, 0, 2, "m");
  s.number("weight_clearance", c.weight_clearance, 0, 1e4, "1/m");
  s.number("min_separation", c.min_separation, 0, 10, "m");
  s.number("resample", c.resample, 0, 100, "count");
  s.finish();
}

void emitAvoid(YAML::Emitter& e, const AvoidConfig& c) {
  e << YAML::Key << "avoid" << YAML::Value << YAML::BeginMap;
  kv(e, "enabled", c.enabled);
  kv(e, "map_cell", c.map_cell);
  kv(e, "penetration_slack", c.penetration_slack);
  kv(e, "walkable_slack", c.walkable_slack);
  kv(e, "weight_off_navmesh", c.weight_off_navmesh);
  kv(e, "clearance", c.clearance);
  kv(e, "weight_clearance", c.weight_clearance);
  kv(e, "min_separation", c.min_separation);
  kv(e, "resample", c.resample);
  e << YAML::EndMap;
}

// The populate keys of section s (the caller finishes s).
void readPopulate(Section& s, const std::string& path, PopulateConfig& c) {
  c.search.children = 8;
  readBodyModel(s.sub("body"), c.body);
  readMarkers(s, c.markers, c.body);
  readModels(s.sub("models"), c.models);
  s.path("policy", c.policy);
  Section syn = s.sub("synthesis");
  readSynthesisKeys(syn, c.synthesis);
  syn.finish();
  readSearch(s.sub("search"), c.search);
  Section sc = s.sub("scene");
  sc.path("mesh", c.scene.mesh);
  sc.boolean("y_up", c.scene.y_up);
  sc.path("navmesh", c.scene.navmesh);
  Section b = sc.sub("bake");
  b.number("cell_size", c.scene.bake.cell_size, 0.01, 1, "m");
  b.number("cell_height", c.scene.bake.cell_height, 0.005, 1, "m");
  b.number("agent_radius", c.scene.bake.agent_radius, 0, 5, "m");
  b.number("agent_height", c.scene.bake.agent_height, 0.1, 5, "m");
  b.number("max_climb", c.scene.bake.max_climb, 0, 5, "m");
  b.number("max_slope", c.scene.bake.max_slope, 0, 89, "deg");
  b.number("min_region", c.scene.bake.min_region, 0, 1e4, "m^2");
  b.finish();
  sc.finish();
  if (c.scene.mesh.empty()) sc.fail(sc.full("mesh"), "a path to the scene OBJ");
  s.number("num_bodies", c.num_bodies, 1, 10000, "count");
  for (auto* pts : {&c.starts, &c.goals}) {
    const char* key = pts == &c.starts ? "starts" : "goals";
    const std::string expect = "a list of [x, y] points in metres";
    s.note(key, expect + ", one per body (empty: random)");
    YAML::Node n = s.take(key);
    if (!n) continue;
    if (!n.IsSequence()) s.fail(key, expect);
    for (const auto& p : n) {
      if (!p.IsSequence() || p.size() != 2) s.fail(key, expect);
      try {
        pts->push_back({p[0].as<double>(), p[1].as<double>()});
      } catch (const YAML::Exception&) {
        s.fail(key, expect);
      }
    }
  }
  s.number("min_path", c.min_path, 0, 1000, "m");
  s.number("max_seconds", c.max_seconds, 1, 36000, "s");
  s.number("waypoint_thresh", c.waypoint_thresh, 0.05, 10, "m");
  s.number("goal_thresh", c.goal_thresh, 0.05, 10, "m");
  s.boolean("lookahead", c.lookahead);
  readAvoid(s.sub("avoid"), c.avoid);
  s.number("betas_std", c.betas_std, 0, 3, "std-devs");
  s.number("batch", c.batch, 1, 4096, "bodies");
  s.number("seed", c.seed, 0, 1e18, "");
  s.path("output_dir", c.output_dir);
  Section w = s.sub("write");
  w.boolean("npz", c.write_npz);
  w.boolean("details", c.write_details);
  w.boolean("glb", c.write_glb);
  w.finish();
  if (!c.starts.empty() && static_cast<int>(c.starts.size()) != c.num_bodies)
    s.fail("starts", "one point per body (num_bodies = " + std::to_string(c.num_bodies) + ")");
  if (!c.goals.empty() && static_cast<int>(c.goals.size()) != c.num_bodies)
    s.fail("goals", "one point per body (num_bodies = " + std::to_string(c.num_bodies) + ")");
  if (c.output_dir.empty()) s.fail("output_dir", "a folder for the population");
}

}  // namespace

PopulateConfig loadPopulateConfig(const std::string& path) {
  PopulateConfig c;
  Section s(loadYamlFile(path), path, "");
  readPopulate(s, path, c);
  s.finish();
  return c;
}

EvaluateSceneConfig loadEvaluateSceneConfig(const std::string& path) {
  EvaluateSceneConfig c;
  Section s(loadYamlFile(path), path, "");
  s.note("variants", "a list of {name, avoid, search, lookahead, goal_thresh} overrides");
  YAML::Node vs = s.take("variants");
  readPopulate(s, path, c.base);
  s.finish();
  auto fromBase = [&](const std::string& name) {
    SceneVariant v;
    v.name = name;
    v.avoid = c.base.avoid;
    v.search = c.base.search;
    v.lookahead = c.base.lookahead;
    v.goal_thresh = c.base.goal_thresh;
    return v;
  };
  if (!vs) {
    c.variants.push_back(fromBase("scene_aware"));
    return c;
  }
  if (!vs.IsSequence() || vs.size() == 0)
    s.fail("variants", "a list of variants, each {name, avoid, search, lookahead, goal_thresh}");
  for (size_t i = 0; i < vs.size(); ++i) {
    Section v(vs[i], path, "variants[" + std::to_string(i) + "]");
    std::string name;
    v.string("name", name);
    if (name.empty() || name.find_first_of("/\\ ") != std::string::npos)
      v.fail(v.full("name"), "a name without spaces or slashes (it names a folder)");
    for (const auto& o : c.variants)
      if (o.name == name) v.fail(v.full("name"), "a name not used by another variant");
    SceneVariant sv = fromBase(name);
    readAvoid(v.sub("avoid"), sv.avoid);
    readSearch(v.sub("search"), sv.search);
    v.boolean("lookahead", sv.lookahead);
    v.number("goal_thresh", sv.goal_thresh, 0.05, 10, "m");
    v.finish();
    c.variants.push_back(sv);
  }
  return c;
}

std::string toYaml(const EvaluateSceneConfig& c) {
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "variants" << YAML::Value << YAML::BeginSeq;
  for (const auto& v : c.variants) {
    e << YAML::BeginMap;
    kv(e, "name", v.name);
    emitAvoid(e, v.avoid);
    emitSearch(e, v.search);
    kv(e, "lookahead", v.lookahead);
    kv(e, "goal_thresh", v.goal_thresh);
    e << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
  return toYaml(c.base) + e.c_str() + "\n";
}

std::string toYaml(const PopulateConfig& c) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  emitBody(e, c.body);
  kv(e, "markers", c.markers);
  emitModels(e, c.models);
  kv(e, "policy", c.policy);
  e << YAML::Key << "synthesis" << YAML::Value << YAML::BeginMap;
  emitSynthesisKeys(e, c.synthesis);
  e << YAML::EndMap;
  emitSearch(e, c.search);
  e << YAML::Key << "scene" << YAML::Value << YAML::BeginMap;
  kv(e, "mesh", c.scene.mesh);
  kv(e, "y_up", c.scene.y_up);
  kv(e, "navmesh", c.scene.navmesh);
  const NavmeshConfig& n = c.scene.bake;
  e << YAML::Key << "bake" << YAML::Value << YAML::BeginMap;
  kv(e, "cell_size", n.cell_size);
  kv(e, "cell_height", n.cell_height);
  kv(e, "agent_radius", n.agent_radius);
  kv(e, "agent_height", n.agent_height);
  kv(e, "max_climb", n.max_climb);
  kv(e, "max_slope", n.max_slope);
  kv(e, "min_region", n.min_region);
  e << YAML::EndMap << YAML::EndMap;
  kv(e, "num_bodies", c.num_bodies);
  for (const auto* pts : {&c.starts, &c.goals}) {
    if (pts->empty()) continue;
    e << YAML::Key << (pts == &c.starts ? "starts" : "goals") << YAML::Value << YAML::BeginSeq;
    for (const auto& p : *pts) e << YAML::Flow << YAML::BeginSeq << p[0] << p[1] << YAML::EndSeq;
    e << YAML::EndSeq;
  }
  kv(e, "min_path", c.min_path);
  kv(e, "max_seconds", c.max_seconds);
  kv(e, "waypoint_thresh", c.waypoint_thresh);
  kv(e, "goal_thresh", c.goal_thresh);
  kv(e, "lookahead", c.lookahead);
  emitAvoid(e, c.avoid);
  kv(e, "betas_std", c.betas_std);
  kv(e, "batch", c.batch);
  kv(e, "seed", c.seed);
  kv(e, "output_dir", c.output_dir);
  e << YAML::Key << "write" << YAML::Value << YAML::BeginMap;
  kv(e, "npz", c.write_npz);
  kv(e, "details", c.write_details);
  kv(e, "glb", c.write_glb);
  e << YAML::EndMap << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace gm
