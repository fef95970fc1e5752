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
      v.finish();
      c.variants.push_back(r);
    }
  }
  s.finish();
  if (c.variants.empty()) s.fail("variants", "at least one variant");
  if (c.output_dir.empty()) s.fail("output_dir", "a folder for the scores and plots");
  return c;
}

namespace {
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
  const SearchConfig& q = c.search;
  e << YAML::Key << "search" << YAML::Value << YAML::BeginMap;
  kv(e, "children", q.children);
  kv(e, "keep", q.keep);
  kv(e, "floor_slack", q.floor_slack);
  kv(e, "speed_slack", q.speed_slack);
  kv(e, "weight_floor", q.weight_floor);
  kv(e, "weight_skate", q.weight_skate);
  kv(e, "weight_goal", q.weight_goal);
  kv(e, "weight_facing", q.weight_facing);
  e << YAML::EndMap;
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
    e << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace gm
