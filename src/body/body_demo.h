#pragma once
// `gamma body demo`: a row of random bodies (gender, betas, a mild random pose) from
// an SMPL-X-format model folder, written as one OBJ plus their markers.
#include <string>
#include <vector>

#include "body/body_config.h"

namespace gm {

struct DemoBody {
  std::string gender;
  double height_m;  // standing extent along model-space Y, rest pose with these betas
  std::vector<double> betas;
};

struct BodyDemoResult {
  std::vector<DemoBody> bodies;
  std::string mesh_obj, markers_obj, config_yaml;  // files written
};

BodyDemoResult runBodyDemo(const BodyDemoConfig& config);

}  // namespace gm
