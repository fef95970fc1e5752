#include "infer/infer_config.h"

#include "core/config_section.h"

namespace gm {
using namespace config_detail;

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
           "threads the candidates of each level are split over, by body, and a body's "
           "nodes over several threads while fewer bodies than threads walk (one intra-op "
           "thread each; OpenBLAS then runs single-threaded); another count rounds the "
           "products differently, which can change later choices of the search; the same "
           "count gives the same result");
  s.number("latent_std", c.latent_std, 0.05, 5, "std-devs",
           "spread of sampled latents, z ~ N(0, latent_std^2 I) (random z rows, generate, "
           "populate without a policy; a policy chooses its own); 1 = the paper's prior");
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
  s.number("goal_near", c.goal_near, 0, 100, "m",
           "within this distance of the goal the goal term pulls harder (weight_goal_near)");
  s.number("weight_goal_near", c.weight_goal_near, 0, 1e3, "1/m",
           "extra cost per metre of the last pelvis from the goal, up to goal_near: the "
           "search steps onto the goal instead of beside it, where the other terms outweigh "
           "a few centimetres of weight_goal (0 = off, the official cost)");
  s.choice("contact_markers", c.contact_markers, {"all", "feet"},
           "markers the floor and skate terms read: all = the official cost (lowest marker, "
           "slowest marker of all), feet = the six foot markers, skate per frame as the "
           "skating ratio counts it (docs/inference.md)");
  s.finish();
}

void readStart(Section s, StartConfig& c) {
  s.choice("source", c.source, {"pose_prior", "dataset", "dataset_moving"},
           "start poses from the pose prior, static poses of a prepared split, or its "
           "motion (dataset_moving: the first two frames of a primitive, pose and velocity, "
           "continued by the 2-frame model from the first primitive on)");
  s.path("dataset", c.dataset, "prepared .h5 when source is dataset or dataset_moving");
  s.choice("gender", c.gender, {"random", "male", "female"},
           "body model of each body (dataset: the data's own)");
  s.number("betas_std", c.betas_std, 0, 3, "std-devs", "spread of sampled betas (pose_prior)");
  s.number("spacing", c.spacing, 0, 100, "m", "bodies start on a grid of this pitch");
  s.finish();
  s.require(c.source == "pose_prior" || !c.dataset.empty(), s.full("dataset"),
            "a prepared .h5 file when start.source is dataset or dataset_moving");
}

void readSynthesis(Section& s, SynthesisConfig& c) {
  Section syn = s.sub("synthesis");
  readSynthesisKeys(syn, c);
  syn.finish();
}

void readWrite(Section s, bool& npz, bool& details, bool& glb) {
  s.boolean("npz", npz, "AMASS-format SMPL-X npz per body");
  s.boolean("details", details, "primitive-level HDF5 per body");
  s.boolean("glb", glb, "animated skinned mesh per body");
  s.finish();
}

namespace {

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
  s.number("run_speed", c.run_speed, 0.1, 20, "m/s",
           "a window at least this fast runs (run persistence: the share of running windows "
           "followed by another, real windows paired within their clip)");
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

}  // namespace gm
