#include "body/body_config.h"

#include <filesystem>

#include "core/config_section.h"

namespace gm {
using namespace config_detail;

namespace fs = std::filesystem;

void readBodyModel(Section s, BodyModelConfig& c) {
  s.path("model_dir", c.model_dir, "folder holding SMPLX_{MALE,FEMALE,NEUTRAL}.npz");
  s.number("num_betas", c.num_betas, 1, 300, "count", "shape components used (GAMMA: 10)");
  s.number("num_pca_comps", c.num_pca_comps, 1, 45, "count per hand",
           "hand PCA coefficients per hand (GAMMA: 12)");
  s.boolean("flat_hand_mean", c.flat_hand_mean,
            "false adds the model's mean hand pose (the smplx default)");
  s.finish();
  s.require(!c.model_dir.empty(), s.full("model_dir"), "a path to a folder of SMPLX_*.npz files");
}

void readMarkers(Section& s, std::string& markers, const BodyModelConfig& body) {
  s.path("markers", markers, "marker-set JSON; empty: <body.model_dir>/markers_ssm2_67.json");
  if (markers.empty()) markers = body.model_dir + "/markers_ssm2_67.json";
}

namespace {

const char* kMarkersDoc = "marker-set JSON; empty: <body.model_dir>/markers_ssm2_67.json";

void describeBodyDemo(Section& s, BodyDemoConfig& c) {
  readBodyModel(s.sub("body"), c.body);
  s.path("markers", c.markers, kMarkersDoc);
  s.number("num_bodies", c.num_bodies, 1, 100, "count", "bodies written side by side");
  s.number("seed", c.seed, 0, 1.8e19, "", "random seed of shapes, genders and poses");
  s.choice("gender", c.gender, {"random", "male", "female", "neutral"}, "body model of each body");
  s.number("betas_std", c.betas_std, 0, 3, "standard deviations", "spread of sampled betas");
  s.number("pose_std", c.pose_std, 0, 1, "radians", "std-dev of random body-joint rotations");
  s.number("spacing", c.spacing, 0.1, 10, "metres", "distance between bodies along x");
  s.path("output", c.output, "OBJ file to write (markers go to <stem>_markers.obj)");
  s.finish();
  s.require(!c.output.empty(), "output", "a path for the OBJ file to write");
  if (c.markers.empty()) c.markers = (fs::path(c.body.model_dir) / "markers_ssm2_67.json").string();
}

}  // namespace

BodyDemoConfig loadBodyDemoConfig(const std::string& path) {
  return readYaml<BodyDemoConfig>(loadYamlFile(path), path, describeBodyDemo);
}
std::string toYaml(const BodyDemoConfig& c) {
  return emitYaml(c, describeBodyDemo);
}

}  // namespace gm
