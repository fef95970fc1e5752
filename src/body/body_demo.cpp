#include "body/body_demo.h"

#include <ATen/ATen.h>

#include <filesystem>
#include <map>
#include <memory>
#include <random>

#include "body/body_loading.h"
#include "body/body_model.h"
#include "body/marker_set.h"
#include "core/error.h"
#include "core/fs.h"
#include "core/obj.h"

namespace fs = std::filesystem;

namespace gm {

BodyDemoResult runBodyDemo(const BodyDemoConfig& c) {
  std::map<Gender, std::unique_ptr<BodyModel>> models;
  auto model = [&](Gender g) -> const BodyModel& {
    auto& m = models[g];
    if (!m) m = std::make_unique<BodyModel>(loadBodyModel(c.body, g));
    return *m;
  };

  std::mt19937_64 rng(c.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  BodyDemoResult res;
  std::vector<ObjObject> meshes, markers;
  std::unique_ptr<MarkerSet> ms;
  for (int i = 0; i < c.num_bodies; ++i) {
    Gender g =
        c.gender == "random" ? (rng() % 2 ? Gender::Female : Gender::Male) : parseGender(c.gender);
    const BodyModel& m = model(g);
    if (!ms) ms = std::make_unique<MarkerSet>(loadMarkerSet(c.markers, m.numVertices()));
    std::vector<float> betas(c.body.num_betas), pose(63);
    for (auto& b : betas) b = static_cast<float>(c.betas_std * normal(rng));
    for (auto& p : pose) p = static_cast<float>(c.pose_std * normal(rng));
    BodyShape shape{at::tensor(betas).reshape({1, -1}), {}};
    BodyPose rest;
    rest.body_pose = at::zeros({1, 63});
    BodyPose posed;
    posed.body_pose = at::tensor(pose).reshape({1, 63});
    auto rest_v = m.forward(shape, rest).vertices[0];
    const double height = (rest_v.select(1, 1).max() - rest_v.select(1, 1).min()).item<double>();
    auto out = m.forward(shape, posed);
    auto v = out.vertices[0].clone();
    // Stand the body on y = 0 and line the bodies up along x.
    v.select(1, 1) -= v.select(1, 1).min();
    v.select(1, 0) += static_cast<float>((i - 0.5 * (c.num_bodies - 1)) * c.spacing);
    auto vc = v.contiguous();
    ObjObject o;
    o.name = "body" + std::to_string(i) + "_" + genderName(g);
    o.vertices.assign(vc.data_ptr<float>(), vc.data_ptr<float>() + vc.numel());
    auto f = m.faces().contiguous();
    const int64_t* fp = f.data_ptr<int64_t>();
    for (int64_t k = 0; k < f.size(0); ++k)
      o.faces.push_back({fp[3 * k], fp[3 * k + 1], fp[3 * k + 2]});
    meshes.push_back(std::move(o));
    auto mk = vc.index_select(0, at::tensor(ms->vertex_ids, at::kLong)).contiguous();
    ObjObject mo_obj;
    mo_obj.name = "markers" + std::to_string(i);
    mo_obj.vertices.assign(mk.data_ptr<float>(), mk.data_ptr<float>() + mk.numel());
    mo_obj.points = true;
    markers.push_back(std::move(mo_obj));
    res.bodies.push_back({genderName(g), height, std::vector<double>(betas.begin(), betas.end())});
  }
  res.mesh_obj = c.output;
  const fs::path out(c.output);
  res.markers_obj = (out.parent_path() / (out.stem().string() + "_markers.obj")).string();
  res.config_yaml = (out.parent_path() / (out.stem().string() + ".config.yaml")).string();
  writeObj(res.mesh_obj, meshes);
  writeObj(res.markers_obj, markers);
  writeFileAtomic(res.config_yaml, toYaml(c));
  return res;
}

}  // namespace gm
