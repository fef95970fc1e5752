#include "scene/populate.h"

#include <torch/torch.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "core/dist.h"
#include "core/error.h"
#include "core/fs.h"
#include "core/plot.h"
#include "core/progress.h"
#include "infer/export.h"
#include "infer/generate.h"
#include "infer/glb.h"
#include "infer/latent.h"
#include "infer/models.h"
#include "infer/realism.h"
#include "infer/start.h"
#include "rl/policy_latent.h"
#include "rl/train_policy.h"
#include "scene/navmesh.h"
#include "scene/scene_mesh.h"

namespace gm {

namespace {

using Clock = std::chrono::steady_clock;

struct Plan {
  Gender gender = Gender::Male;
  std::vector<float> betas, params;  // params: unplaced start pose (93)
  float start[3] = {0, 0, 0}, goal[3] = {0, 0, 0};
  NavPath path;
  float facing = 0;
};

NavMesh sceneNavmesh(const PopulateConfig& c, const SceneMesh& scene, double* bake_s) {
  *bake_s = 0;
  if (!c.scene.navmesh.empty() && fileExists(c.scene.navmesh))
    return NavMesh::load(c.scene.navmesh);
  NavMesh n = NavMesh::bake(scene, c.scene.bake);
  *bake_s = n.bakeSeconds();
  if (!c.scene.navmesh.empty()) n.save(c.scene.navmesh);
  return n;
}

}  // namespace

PopulateResult runPopulate(const PopulateConfig& c, bool quiet) {
  torch::NoGradGuard ng;
  PopulateResult res;
  InferenceModels models = InferenceModels::load(c.models, c.body, c.markers, true);
  SceneMesh scene = loadSceneObj(c.scene.mesh, c.scene.y_up);
  NavMesh nav = sceneNavmesh(c, scene, &res.bake_seconds);
  ensureDirectory(c.output_dir);
  const std::string yaml = toYaml(c);
  // Data parallel: every rank plans all bodies (cheap, seeded per body), synthesises the
  // batches b with b % world == rank (the same motion one process makes), then rank 0
  // gathers every body and writes all outputs.
  const int rank = dist::rank(), world = dist::world();
  const bool show = !quiet && rank == 0;
  if (rank == 0) writeFileAtomic(c.output_dir + "/config.yaml", yaml);
  const double max_h = c.scene.bake.max_climb + 0.05;

  // Plans: shape, pose, start, goal and the navmesh path of every body.
  std::vector<Plan> plans(c.num_bodies);
  const std::vector<Gender> have = randomGenders(models);
  const int nb = models.body(have[0]).options().num_betas;
  for (int i = 0; i < c.num_bodies; ++i) {
    Plan& p = plans[i];
    std::mt19937_64 rng(c.seed * 1000003ull + static_cast<uint64_t>(i));
    RandomBody rb = sampleRandomBody(models, have[rng() % have.size()], c.betas_std, rng);
    p.gender = rb.gender;
    p.betas = std::move(rb.betas);
    p.params = std::move(rb.params);
    const bool given = !c.starts.empty() || !c.goals.empty();
    for (int tries = 0; tries < 300; ++tries) {
      if (!c.starts.empty()) {
        p.start[0] = static_cast<float>(c.starts[i][0]),
        p.start[1] = static_cast<float>(c.starts[i][1]);
        if (!nav.heightAt(p.start[0], p.start[1], &p.start[2], 0.3f)) p.start[2] = 0;
      } else if (!nav.randomPoint(rng, p.start, max_h)) {
        throw IoError(c.scene.mesh + ": no walkable navmesh point found for starts");
      }
      if (!c.goals.empty()) {
        p.goal[0] = static_cast<float>(c.goals[i][0]),
        p.goal[1] = static_cast<float>(c.goals[i][1]);
        if (!nav.heightAt(p.goal[0], p.goal[1], &p.goal[2], 0.3f)) p.goal[2] = 0;
      } else {
        nav.randomPoint(rng, p.goal, max_h);
      }
      p.path = nav.findPath(p.start, p.goal);
      if (given || (p.path.status == PathStatus::Ok && p.path.length() >= c.min_path)) break;
    }
    if (p.path.points.size() >= 6)
      p.facing =
          std::atan2(p.path.points[4] - p.path.points[1], p.path.points[3] - p.path.points[0]);
  }

  // Synthesis in batches; bodies without a path stay out.
  std::vector<int> active;
  for (int i = 0; i < c.num_bodies; ++i)
    if (plans[i].path.status != PathStatus::NoPath) active.push_back(i);
  GammaPolicy policy{nullptr};
  if (!c.policy.empty())
    policy = loadPolicyCheckpoint(c.policy, models.numMarkers(), models.zDim());
  const int64_t P = primitivesFor(c.max_seconds, c.synthesis.use_2frame);
  std::vector<SynthesizedSequence> seqs(c.num_bodies);
  std::vector<int64_t> reach_prim(c.num_bodies, -1);
  Progress prog("populate", static_cast<int64_t>(active.size()) * P, "body-s");
  int64_t done_units = 0;
  for (size_t first = 0, bi = 0; first < active.size(); first += c.batch, ++bi) {
    if (static_cast<int>(bi % world) != rank) continue;
    const int64_t B = std::min<int64_t>(c.batch, active.size() - first);
    std::vector<Gender> g;
    std::vector<float> betas, params, xy, facing, floor, goals;
    std::vector<size_t> wp(B, 1);  // next waypoint (0 is the start)
    for (int64_t k = 0; k < B; ++k) {
      const Plan& p = plans[active[first + k]];
      g.push_back(p.gender);
      betas.insert(betas.end(), p.betas.begin(), p.betas.end());
      params.insert(params.end(), p.params.begin(), p.params.end());
      xy.insert(xy.end(), {p.start[0], p.start[1]});
      facing.push_back(p.facing);
      floor.push_back(p.start[2]);
    }
    StartBodies sb;
    sb.genders = g;
    sb.betas = at::tensor(betas).reshape({B, nb});
    sb.params = placeBodies(models, g, sb.betas, at::tensor(params).reshape({B, 93}),
                            at::tensor(xy).reshape({B, 2}), at::tensor(facing), at::tensor(floor));
    const auto t0 = Clock::now();
    Synthesizer synth(models, c.synthesis, c.search, true);
    synth.start(sb);
    GaussianLatent gauss(c.seed * 7919ull + bi + 1);
    std::unique_ptr<PolicyLatent> pl;
    if (!policy.is_empty()) pl = std::make_unique<PolicyLatent>(policy, c.seed * 7919ull + bi + 1);
    LatentSource& lat = pl ? static_cast<LatentSource&>(*pl) : gauss;
    auto goal = at::zeros({B, 3}), fl = at::tensor(floor);
    // Scene term of the search: a candidate whose pelvis ends the primitive off the
    // navmesh (walls, obstacles) costs kOffNavmesh per metre it is off, so bodies are
    // steered back onto walkable ground.
    constexpr float kOffNavmesh = 10.f;
    Synthesizer::ExtraCost offNavmesh = [&](const at::Tensor&, const at::Tensor& j) {
      auto pel = j.select(1, j.size(1) - 1).select(1, 0).contiguous();
      auto out = at::zeros({pel.size(0)});
      const float* q = pel.data_ptr<float>();
      for (int64_t n = 0; n < pel.size(0); ++n) {
        out[n] = kOffNavmesh * nav.distanceOff(q[3 * n], q[3 * n + 1]);
      }
      return out;
    };
    auto waypoint = [&](int64_t k) {
      const auto& pts = plans[active[first + k]].path.points;
      const size_t w = std::min(wp[k], pts.size() / 3 - 1);
      return &pts[3 * w];
    };
    for (int64_t d = 0; d < P; ++d) {
      for (int64_t k = 0; k < B; ++k) {
        const float* w = waypoint(k);
        goal[k] = at::tensor({w[0], w[1], w[2]});
      }
      synth.step(lat, goal, fl, offNavmesh);
      auto pel = synth.pelvis();
      const int64_t npb = synth.nodesPerBody();
      bool all = true;
      for (int64_t k = 0; k < B; ++k) {
        const int body = active[first + k];
        if (reach_prim[body] >= 0) continue;
        const float px = pel[k * npb][0].item<float>(), py = pel[k * npb][1].item<float>();
        float h;
        if (nav.heightAt(px, py, &h, 0.3f)) fl[k] = h;
        const auto& pts = plans[body].path.points;
        const size_t nw = pts.size() / 3;
        while (wp[k] < nw) {
          const float* w = &pts[3 * wp[k]];
          if (std::hypot(px - w[0], py - w[1]) >= c.waypoint_thresh) break;
          if (wp[k] + 1 == nw) {
            reach_prim[body] = d;
            break;
          }
          ++wp[k];
        }
        all = all && reach_prim[body] >= 0;
      }
      if (show) prog.update(done_units + (d + 1) * B, (done_units + (d + 1) * B) * 0.2);
      if (all) break;
    }
    auto out = synth.finish();
    res.wall_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    for (int64_t k = 0; k < B; ++k) seqs[active[first + k]] = std::move(out[k]);
    done_units += B * P;
  }
  if (show) prog.finish();
  if (world > 1) {
    // Every body from the rank that made it (its batch's owner) to all ranks.
    for (size_t j = 0; j < active.size(); ++j) {
      const int owner = static_cast<int>((j / c.batch) % world);
      SynthesizedSequence& s = seqs[active[j]];
      const bool mine = owner == rank;
      std::vector<at::Tensor*> fields = {
          &s.betas,    &s.params,   &s.markers, &s.prim_markers, &s.prim_blended, &s.prim_params,
          &s.transf_R, &s.transf_t, &s.z,       &s.cost};
      for (at::Tensor* f : fields) *f = dist::shareFrom(mine ? *f : at::Tensor(), owner);
      auto small = at::zeros({2}, at::kLong);  // gender, reached primitive
      if (mine) {
        small[0] = static_cast<int64_t>(s.gender);
        small[1] = reach_prim[active[j]];
      }
      auto th = dist::shareFrom(
          mine ? at::tensor(std::vector<int64_t>(s.t_his.begin(), s.t_his.end()), at::kLong)
               : at::Tensor(),
          owner);
      small = dist::shareFrom(small, owner);
      s.gender = static_cast<Gender>(small[0].item<int64_t>());
      reach_prim[active[j]] = small[1].item<int64_t>();
      s.t_his.assign(th.data_ptr<int64_t>(), th.data_ptr<int64_t>() + th.numel());
    }
    auto wall = at::full({1}, res.wall_seconds, at::kDouble);
    dist::allreduceMax(wall);
    res.wall_seconds = wall[0].item<double>();
    if (rank > 0) return res;  // rank 0 writes everything
  }

  // Per body: trim at the goal, write, measure.
  std::vector<GlbBody> glb_bodies;
  std::vector<TopDownLayer> layers;
  TopDownLayer navl, paths, trajs;
  for (const auto& o : nav.polygonOutlines()) {
    std::vector<double> l;
    for (size_t i = 0; i + 2 < o.size(); i += 3) l.insert(l.end(), {o[i], o[i + 1]});
    navl.polylines.push_back(l);
  }
  navl.rgb[0] = navl.rgb[1] = navl.rgb[2] = 170;
  navl.closed = true;
  paths.rgb[0] = 230, paths.rgb[1] = 120, paths.rgb[2] = 30;
  paths.endpoints = true;
  trajs.rgb[0] = 30, trajs.rgb[1] = 90, trajs.rgb[2] = 200;
  trajs.thick = 2;
  const auto feet = models.markers().footIndices();
  std::ostringstream csv;
  csv << "body,gender,path_status,reached,seconds,path_length_m,contact_median,feet_outside,"
         "feet_below,final_dist_m,note\n";
  nlohmann::json jb = nlohmann::json::array();
  for (int i = 0; i < c.num_bodies; ++i) {
    PopulatedBody pb;
    pb.index = i;
    const Plan& p = plans[i];
    pb.gender = genderName(p.gender);
    pb.path_status = pathStatusName(p.path.status);
    pb.path_length = p.path.length();
    pb.note = p.path.message;
    std::vector<double> pl;
    for (size_t k = 0; k + 2 < p.path.points.size(); k += 3)
      pl.insert(pl.end(), {p.path.points[k], p.path.points[k + 1]});
    paths.polylines.push_back(pl);
    SynthesizedSequence& s = seqs[i];
    if (s.params.defined()) {
      pb.reached = reach_prim[i] >= 0;
      if (pb.reached) {
        int64_t frames = 10;
        for (int64_t d = 1; d <= reach_prim[i]; ++d) frames += 10 - s.t_his[d];
        s.params = s.params.narrow(0, 0, frames).contiguous();
      }
      pb.seconds = s.params.size(0) / Synthesizer::kFps;
      const BodyModel& bm = models.body(s.gender);
      ShapeCache cache = bm.prepare({s.betas.reshape({1, -1}), {}}, models.markers().vertex_ids);
      BodyOutput o = bm.forwardSelected(cache, BodyPose::fromParams93(s.params));
      auto contact = contactScore(primitiveWindows(o.vertices), p.start[2], ContactOptions{});
      pb.contact = quartiles(std::vector<double>(contact.data_ptr<float>(),
                                                 contact.data_ptr<float>() + contact.numel()))
                       .median;
      auto fm = o.vertices.index_select(1, at::tensor(feet, at::kLong)).contiguous();
      const float* f = fm.data_ptr<float>();
      const int64_t T = fm.size(0);
      int64_t outside = 0, below = 0;
      for (int64_t t = 0; t < T; ++t) {
        bool off = false, under = false;
        for (size_t k = 0; k < feet.size(); ++k) {
          const float* q = f + (t * feet.size() + k) * 3;
          float h;
          if (!nav.heightAt(q[0], q[1], &h, 0.05f))
            off = true;
          else if (q[2] < h - 0.03f)
            under = true;
        }
        outside += off;
        below += under;
      }
      pb.feet_outside = T ? static_cast<double>(outside) / T : 0;
      pb.feet_below = T ? static_cast<double>(below) / T : 0;
      const auto last = o.joints[-1][0];
      pb.final_dist =
          std::hypot(last[0].item<double>() - p.goal[0], last[1].item<double>() - p.goal[1]);
      std::vector<double> tr;
      auto pel = o.joints.select(1, 0).contiguous();
      for (int64_t t = 0; t < T; ++t)
        tr.insert(tr.end(), {pel[t][0].item<double>(), pel[t][1].item<double>()});
      trajs.polylines.push_back(tr);
      char stem[64];
      std::snprintf(stem, sizeof(stem), "body_%03d", i);
      const std::string base = c.output_dir + "/" + stem;
      if (c.write_npz) writeAmassSmplx(base + ".npz", toMotionSequence(s, bm, base + ".npz"));
      if (c.write_details) writeSequenceDetails(base + "_primitives.h5", s, models.markers(), yaml);
      glb_bodies.push_back({&bm, s.betas, s.params, stem});
      res.body_seconds += pb.seconds;
    }
    char line[512];
    std::snprintf(line, sizeof(line), "%d,%s,%s,%d,%.2f,%.2f,%.3f,%.3f,%.3f,%.2f,\"%s\"\n", i,
                  pb.gender.c_str(), pb.path_status.c_str(), pb.reached ? 1 : 0, pb.seconds,
                  pb.path_length, pb.contact, pb.feet_outside, pb.feet_below, pb.final_dist,
                  pb.note.c_str());
    csv << line;
    jb.push_back({{"body", i},
                  {"gender", pb.gender},
                  {"path_status", pb.path_status},
                  {"reached", pb.reached},
                  {"seconds", pb.seconds},
                  {"path_length_m", pb.path_length},
                  {"contact_median", pb.contact},
                  {"feet_outside_navmesh", pb.feet_outside},
                  {"feet_below_floor", pb.feet_below},
                  {"final_dist_m", pb.final_dist},
                  {"start", {p.start[0], p.start[1], p.start[2]}},
                  {"goal", {p.goal[0], p.goal[1], p.goal[2]}},
                  {"note", pb.note}});
    res.bodies.push_back(pb);
  }
  layers = {navl, paths, trajs};
  res.png = c.output_dir + "/topdown.png";
  writeTopDown(res.png, layers, "NAVMESH (GREY), PATHS (ORANGE), PELVIS TRAJECTORIES (BLUE)");
  if (c.write_glb) {
    GlbMesh sm;
    sm.vertices = scene.vertices;
    sm.faces.assign(scene.triangles.begin(), scene.triangles.end());
    sm.name = "scene";
    res.glb = c.output_dir + "/scene.glb";
    writeGlb(res.glb, glb_bodies, {sm}, Synthesizer::kFps);
  }
  int reached = 0;
  for (const auto& b : res.bodies) reached += b.reached;
  nlohmann::json j;
  j["bodies"] = jb;
  j["reached"] = reached;
  j["num_bodies"] = c.num_bodies;
  j["navmesh_polygons"] = nav.numPolygons();
  j["navmesh_bake_seconds"] = res.bake_seconds;
  j["synthesis_wall_seconds"] = res.wall_seconds;
  j["body_seconds"] = res.body_seconds;
  j["body_seconds_per_second"] = res.wall_seconds > 0 ? res.body_seconds / res.wall_seconds : 0;
  res.summary_json = c.output_dir + "/summary.json";
  writeFileAtomic(res.summary_json, j.dump(2) + "\n");
  writeFileAtomic(c.output_dir + "/summary.csv", csv.str());
  return res;
}

}  // namespace gm
