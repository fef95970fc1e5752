// The measure-and-write step of `gamma populate`: every body's motion is scored against
// the scene (every vertex against the scene mesh, markers inside obstacles on the map,
// feet off the walkable area and the navmesh) and
// the other bodies (pelvis distances), then written.
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>

#include "core/fs.h"
#include "core/plot.h"
#include "data/retarget.h"
#include "infer/export.h"
#include "infer/glb.h"
#include "infer/models.h"
#include "infer/realism.h"
#include "scene/populate.h"
#include "scene/populate_detail.h"
#include "scene/scene_map.h"
#include "scene/scene_mesh.h"
#include "scene/scene_solids.h"

namespace gm::populate_detail {

namespace {

constexpr float kInsideTol = 0.02f;       // [m] a marker counts as inside beyond this depth
constexpr double kSeparationTol = 0.005;  // [m] bodies overlap when this much closer than allowed

constexpr float kMeshInsideTol = 0.02f;  // [m] a vertex this deep in the scene mesh counts

// SMPL-X's name of joint j of the body's 22, else its face or hand ("head", "left_hand",
// "right_hand"); models with other joint trees: "joint N".
std::string bodyPartName(int64_t j, int64_t joints) {
  const auto& names = smplxBodyJointNames();
  if (joints != 55) return "joint " + std::to_string(j);
  if (j < static_cast<int64_t>(names.size())) return names[j];
  return j < 25 ? "head" : j < 40 ? "left_hand" : "right_hand";
}

}  // namespace

void measureMeshPenetration(const BodyModel& bm, const SynthesizedSequence& s,
                            const SceneSolids& solids, PopulatedBody& pb) {
  std::vector<int64_t> all(bm.numVertices());
  std::iota(all.begin(), all.end(), 0);
  ShapeCache cache = bm.prepare({s.betas.reshape({1, -1}), {}}, all);
  const int64_t T = s.params.size(0), V = bm.numVertices();
  int64_t frames = 0, deepest = -1;
  for (int64_t t0 = 0; t0 < T; t0 += 64) {
    const int64_t n = std::min<int64_t>(64, T - t0);
    auto v = bm.forwardSelected(cache, BodyPose::fromParams93(s.params.narrow(0, t0, n)))
                 .vertices.contiguous();  // [n,V,3]
    const float* q = v.data_ptr<float>();
    for (int64_t t = 0; t < n; ++t) {
      bool in = false;
      for (int64_t k = 0; k < V; ++k) {
        const float* x = q + (t * V + k) * 3;
        const float d = solids.depth(x);
        in = in || d > kMeshInsideTol;
        if (d > pb.mesh_depth) {
          pb.mesh_depth = d;
          pb.mesh_deepest = {x[0], x[1], x[2]};
          pb.mesh_deepest_s = (t0 + t) / Synthesizer::kFps;
          deepest = k;
        }
      }
      frames += in;
    }
  }
  pb.mesh_inside = T > 0 ? static_cast<double>(frames) / T : 0;
  if (deepest >= 0)
    pb.mesh_deepest_part =
        bodyPartName(bm.skinningWeights()[deepest].argmax().item<int64_t>(), bm.numJoints());
}

double footJointsOffNavmesh(const NavMesh& nav, const at::Tensor& joints, int64_t frames) {
  auto j = joints.to(at::kFloat).contiguous();
  const int64_t T = std::min<int64_t>(frames, j.size(0)), NJ = j.size(1);
  if (T <= 0) return 0;
  const float* p = j.data_ptr<float>();
  int64_t off = 0;
  for (int64_t t = 0; t < T; ++t) {
    bool any = false;
    for (int64_t k : {7, 10, 8, 11}) {
      const float* f = p + (t * NJ + k) * 3;
      float h;
      any = any || !nav.heightAt(f[0], f[1], &h, 1e-3f);
    }
    off += any;
  }
  return static_cast<double>(off) / T;
}

namespace {

// Scores one body; `pelvis` gets its pelvis xy per frame.
// `feet_nav` judges the feet over a navmesh (scene.measure_radius's, or `nav` itself).
PopulatedBody measureBody(const PopulateConfig& c, InferenceModels& models, const NavMesh& nav,
                          const NavMesh& feet_nav, const SceneMap& map, const SceneSolids& solids,
                          const Plan& p, const SynthesizedSequence& s, const BodyRun& r,
                          std::vector<float>& pelvis) {
  PopulatedBody pb;
  pb.gender = genderName(p.gender);
  pb.path_status = pathStatusName(p.path.status);
  pb.path_length = p.reference_length;
  pb.wide_path = p.wide;
  pb.note = p.path.message;
  if (!s.params.defined()) {
    pb.missed = missedCause(pb, 0, 0);
    return pb;
  }
  const bool arrived = r.arrive_prim >= 0;
  pb.reached = arrived && p.path.status == PathStatus::Ok;
  pb.reached_path_end = arrived && p.path.status == PathStatus::Partial;
  pb.stood = r.stood;
  pb.stood_scene = r.stood_scene;
  pb.waited = r.waited;
  pb.correction_mean = r.syncs > 0 ? r.correction_sum / r.syncs : 0;
  pb.correction_max = r.correction_max;
  pb.big_corrections = r.big_corrections;
  const int64_t T = s.params.size(0);
  const int64_t walk_T = arrived ? std::min(T, framesThrough(s.t_his, r.arrive_prim)) : T;
  pb.seconds = T / Synthesizer::kFps;
  if (pb.reached) pb.time_to_goal = walk_T / Synthesizer::kFps;
  const BodyModel& bm = models.body(s.gender);
  ShapeCache cache = bm.prepare({s.betas.reshape({1, -1}), {}}, models.markers().vertex_ids);
  BodyOutput o = bm.forwardSelected(cache, BodyPose::fromParams93(s.params));
  auto mk = o.vertices.contiguous();  // [T,K,3]
  auto walking = mk.narrow(0, 0, std::max<int64_t>(walk_T, 3));
  // The median over the primitives of Eq. 11 on the given markers [T,K',3].
  auto contactMedian = [&](const at::Tensor& markers) {
    auto s = contactScore(primitiveWindows(markers), p.start[2], ContactOptions{}).contiguous();
    return quartiles(std::vector<double>(s.data_ptr<float>(), s.data_ptr<float>() + s.numel()))
        .median;
  };
  pb.contact = contactMedian(walking);
  const auto feet = models.markers().footIndices();
  auto fm = walking.index_select(1, at::tensor(feet, at::kLong)).contiguous();
  pb.skating = footSkatingRatio(fm, p.start[2], ContactOptions{});
  pb.contact_feet = contactMedian(fm);
  const int64_t K = mk.size(1);
  const float* m = mk.data_ptr<float>();
  auto pel = o.joints.select(1, 0).contiguous();
  const float* pj = pel.data_ptr<float>();
  pelvis.resize(2 * T);
  int64_t outside = 0, outside_path = 0, off_walk = 0, below = 0, inside = 0, in_solid = 0;
  for (int64_t t = 0; t < T; ++t) {
    const float* q = m + t * K * 3;
    pelvis[2 * t] = pj[3 * t], pelvis[2 * t + 1] = pj[3 * t + 1];
    pb.pelvis_inside += map.insideObstacle(pj[3 * t], pj[3 * t + 1], pj[3 * t + 2], kInsideTol);
    if (t >= walk_T) continue;
    bool any_inside = false, any_solid = false;
    for (int64_t k = 0; k < K && !any_inside; ++k)
      any_inside = map.insideObstacle(q[3 * k], q[3 * k + 1], q[3 * k + 2], kInsideTol);
    for (int64_t k = 0; k < K && !any_solid; ++k) any_solid = solids.depth(q + 3 * k) > kInsideTol;
    in_solid += any_solid;
    bool off = false, off_path = false, walk = false, under = false;
    for (int64_t k : feet) {
      const float* f = q + 3 * k;
      float h;
      if (!nav.heightAt(f[0], f[1], &h, 0.05f))
        off_path = true;
      else if (f[2] < h - 0.03f)
        under = true;
      off = &feet_nav == &nav ? off_path : off || !feet_nav.heightAt(f[0], f[1], &h, 0.05f);
      // Off the walkable area by more than one map cell (its edge is known to a cell:
      // Recast's voxels may move the navmesh edge by one).
      walk = walk || map.walkableDistance(f[0], f[1]) > map.cell();
    }
    inside += any_inside, outside += off, outside_path += off_path, off_walk += walk,
        below += under;
    if (t > 0) pb.walked += std::hypot(pj[3 * t] - pj[3 * t - 3], pj[3 * t + 1] - pj[3 * t - 2]);
  }
  const double n = static_cast<double>(std::max<int64_t>(walk_T, 1));
  pb.feet_outside = outside / n;
  pb.feet_outside_path_navmesh = outside_path / n;
  pb.foot_joints_outside = footJointsOffNavmesh(feet_nav, o.joints, walk_T);
  pb.feet_off_walkable = off_walk / n;
  pb.feet_below = below / n;
  pb.marker_inside = inside / n;
  pb.marker_in_solid = in_solid / n;
  measureMeshPenetration(bm, s, solids, pb);
  const float* last = pj + 3 * (T - 1);
  pb.final_dist = std::hypot(last[0] - p.goal[0], last[1] - p.goal[1]);
  pb.missed = missedCause(pb, static_cast<int64_t>(s.t_his.size()), 2 * c.goal_thresh);
  // DIMOS's last_dist (cal_metric_locomotion.py): the nearest joint to the goal, horizontally.
  auto lastj = o.joints.select(0, T - 1).contiguous();
  const float* lj = lastj.data_ptr<float>();
  pb.final_dist_joints = 1e9;
  for (int64_t j = 0; j < lastj.size(0); ++j)
    pb.final_dist_joints = std::min<double>(
        pb.final_dist_joints, std::hypot(lj[3 * j] - p.goal[0], lj[3 * j + 1] - p.goal[1]));
  return pb;
}

// Pelvis distances between bodies, frame by frame (a shorter sequence stands at its end).
void measureSeparation(const std::vector<std::vector<float>>& pelvis, double sep,
                       std::vector<PopulatedBody>& bodies) {
  const size_t n = pelvis.size();
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) {
      const auto& a = pelvis[i];
      const auto& b = pelvis[j];
      if (a.empty() || b.empty()) continue;
      const size_t T = std::max(a.size(), b.size()) / 2;
      double dmin = 1e9;
      int64_t close = 0;
      for (size_t t = 0; t < T; ++t) {
        const size_t ta = std::min(t, a.size() / 2 - 1), tb = std::min(t, b.size() / 2 - 1);
        const double d = std::hypot(a[2 * ta] - b[2 * tb], a[2 * ta + 1] - b[2 * tb + 1]);
        dmin = std::min(dmin, d);
        close += d < sep - kSeparationTol;
      }
      for (size_t k : {i, j}) {
        auto& pb = bodies[k];
        pb.min_distance = pb.min_distance < 0 ? dmin : std::min(pb.min_distance, dmin);
        pb.overlap_frames += close;
      }
    }
}

nlohmann::json bodyJson(const PopulatedBody& pb, const Plan& p) {
  nlohmann::json path = nlohmann::json::array();  // the navmesh path's corners (viewer)
  for (size_t k = 0; k + 2 < p.path.points.size(); k += 3)
    path.push_back({p.path.points[k], p.path.points[k + 1], p.path.points[k + 2]});
  return {{"body", pb.index},
          {"gender", pb.gender},
          {"path_status", pb.path_status},
          {"reached", pb.reached},
          {"reached_path_end", pb.reached_path_end},
          {"seconds", pb.seconds},
          {"time_to_goal_s", pb.time_to_goal},
          {"path_length_m", pb.path_length},
          {"wide_path", pb.wide_path},
          {"walked_m", pb.walked},
          {"contact_median", pb.contact},
          {"contact_feet_median", pb.contact_feet},
          {"skating", pb.skating},
          {"feet_outside_navmesh", pb.feet_outside},
          {"foot_joints_outside_navmesh", pb.foot_joints_outside},
          {"feet_outside_path_navmesh", pb.feet_outside_path_navmesh},
          {"feet_off_walkable", pb.feet_off_walkable},
          {"feet_below_floor", pb.feet_below},
          {"marker_inside_obstacle", pb.marker_inside},
          {"marker_inside_scene_mesh", pb.marker_in_solid},
          {"mesh_inside", pb.mesh_inside},
          {"mesh_depth_m", pb.mesh_depth},
          {"mesh_deepest", {pb.mesh_deepest[0], pb.mesh_deepest[1], pb.mesh_deepest[2]}},
          {"mesh_deepest_s", pb.mesh_deepest_s},
          {"mesh_deepest_part", pb.mesh_deepest_part},
          {"pelvis_inside_frames", pb.pelvis_inside},
          {"min_distance_m", pb.min_distance},
          {"overlap_frames", pb.overlap_frames},
          {"primitives_stood", pb.stood},
          {"primitives_stood_scene", pb.stood_scene},
          {"primitives_waited", pb.waited},
          {"crowd_correction_mean_m", pb.correction_mean},
          {"crowd_correction_max_m", pb.correction_max},
          {"crowd_big_corrections", pb.big_corrections},
          {"final_dist_m", pb.final_dist},
          {"final_dist_joints_m", pb.final_dist_joints},
          {"missed", pb.missed},
          {"start", {p.start[0], p.start[1], p.start[2]}},
          {"goal", {p.goal[0], p.goal[1], p.goal[2]}},
          {"path", path},
          {"note", pb.note}};
}

}  // namespace

void writePopulation(const Population& w, const SceneMesh& scene,
                     std::vector<SynthesizedSequence>& seqs, const std::vector<BodyRun>& runs,
                     const std::string& yaml, PopulateResult& res) {
  const PopulateConfig& c = w.c;
  InferenceModels& models = w.models;
  const NavMesh& nav = w.nav;
  const SceneMap& map = w.map;
  const std::vector<Plan>& plans = w.plans;
  std::vector<std::vector<float>> pelvis(c.num_bodies);
  const SceneSolids solids = SceneSolids::build(scene, nav.minHeight(), c.scene.bake.max_climb);
  const std::unique_ptr<NavMesh> tight = measureNavmesh(c, scene);
  const NavMesh& feet_nav = tight ? *tight : nav;
  for (int i = 0; i < c.num_bodies; ++i) {
    res.bodies.push_back(
        measureBody(c, models, nav, feet_nav, map, solids, plans[i], seqs[i], runs[i], pelvis[i]));
    res.bodies.back().index = i;
    res.redraws += runs[i].redraws;
  }
  measureSeparation(pelvis, c.avoid.min_separation, res.bodies);

  std::vector<GlbBody> glb_bodies;
  TopDownLayer navl, paths, reached, missed;  // trajectories of bodies that reached or not
  for (const auto& o : nav.polygonOutlines()) {
    std::vector<double> l;
    for (size_t i = 0; i + 2 < o.size(); i += 3) l.insert(l.end(), {o[i], o[i + 1]});
    navl.polylines.push_back(l);
  }
  navl.rgb[0] = navl.rgb[1] = navl.rgb[2] = 170;
  navl.closed = true;
  paths.rgb[0] = 230, paths.rgb[1] = 120, paths.rgb[2] = 30;
  paths.endpoints = true;
  reached.rgb[0] = 40, reached.rgb[1] = 160, reached.rgb[2] = 60;
  missed.rgb[0] = 210, missed.rgb[1] = 40, missed.rgb[2] = 40;
  reached.thick = missed.thick = 2;
  std::ostringstream csv;
  csv << "body,gender,path_status,reached,reached_path_end,seconds,time_to_goal_s,path_length_m,"
         "walked_m,contact_median,skating,feet_outside,foot_joints_outside,feet_off_walkable,"
         "feet_below,marker_inside,mesh_inside,mesh_depth_m,pelvis_inside_frames,min_distance_m,"
         "overlap_frames,primitives_stood,primitives_stood_scene,primitives_waited,crowd_"
         "correction_mean_m,crowd_"
         "correction_max_m,final_dist_m,missed,note\n";
  nlohmann::json jb = nlohmann::json::array();
  for (int i = 0; i < c.num_bodies; ++i) {
    const Plan& p = plans[i];
    PopulatedBody& pb = res.bodies[i];
    std::vector<double> pl;
    for (size_t k = 0; k + 2 < p.path.points.size(); k += 3)
      pl.insert(pl.end(), {p.path.points[k], p.path.points[k + 1]});
    paths.polylines.push_back(pl);
    SynthesizedSequence& s = seqs[i];
    if (s.params.defined()) {
      (pb.reached ? reached : missed).polylines.emplace_back(pelvis[i].begin(), pelvis[i].end());
      char stem[64];
      std::snprintf(stem, sizeof(stem), "body_%03d", i);
      const std::string base = c.output_dir + "/" + stem;
      const BodyModel& bm = models.body(s.gender);
      if (c.write_npz) writeAmassSmplx(base + ".npz", toMotionSequence(s, bm, base + ".npz"));
      if (c.write_details) writeSequenceDetails(base + "_primitives.h5", s, models.markers(), yaml);
      glb_bodies.push_back({&bm, s.betas, s.params, stem});
      res.body_seconds += pb.time_to_goal >= 0 ? pb.time_to_goal : pb.seconds;
    }
    char line[768];
    std::snprintf(
        line, sizeof(line),
        "%d,%s,%s,%d,%d,%.2f,%.2f,%.2f,%.2f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.4f,%.4f,%.4f,%lld,%.3f,"
        "%lld,%lld,%lld,%lld,%.3f,%.3f,%.2f,%s,\"%s\"\n",
        i, pb.gender.c_str(), pb.path_status.c_str(), pb.reached ? 1 : 0,
        pb.reached_path_end ? 1 : 0, pb.seconds, pb.time_to_goal, pb.path_length, pb.walked,
        pb.contact, pb.skating, pb.feet_outside, pb.foot_joints_outside, pb.feet_off_walkable,
        pb.feet_below, pb.marker_inside, pb.mesh_inside, pb.mesh_depth,
        static_cast<long long>(pb.pelvis_inside), pb.min_distance,
        static_cast<long long>(pb.overlap_frames), static_cast<long long>(pb.stood),
        static_cast<long long>(pb.stood_scene), static_cast<long long>(pb.waited),
        pb.correction_mean, pb.correction_max, pb.final_dist, pb.missed.c_str(), pb.note.c_str());
    csv << line;
    jb.push_back(bodyJson(pb, p));
    res.reached += pb.reached;
    res.unreachable += p.path.status != PathStatus::Ok;
    res.wide_paths += p.wide;
  }
  res.png = c.output_dir + "/topdown.png";
  writeTopDown(res.png, {navl, paths, missed, reached},
               "NAVMESH (GREY), PATHS (ORANGE), PELVIS: REACHED (GREEN), NOT (RED)");
  if (c.write_glb) {
    GlbMesh sm;
    sm.vertices = scene.vertices;
    sm.faces.assign(scene.triangles.begin(), scene.triangles.end());
    sm.name = "scene";
    res.glb = c.output_dir + "/scene.glb";
    writeGlb(res.glb, glb_bodies, {sm}, Synthesizer::kFps);
  }
  nlohmann::json j;
  j["bodies"] = jb;
  j["reached"] = res.reached;
  j["unreachable"] = res.unreachable;
  j["wide_paths"] = res.wide_paths;
  j["num_bodies"] = c.num_bodies;
  j["navmesh_polygons"] = nav.numPolygons();
  j["navmesh_bake_seconds"] = res.bake_seconds;
  j["scene_map_seconds"] = res.map_seconds;
  j["scene_map_cells"] = {{"obstacle", map.obstacleCells()}, {"walkable", map.walkableCells()}};
  j["redraws"] = res.redraws;
  j["synthesis_wall_seconds"] = res.wall_seconds;
  j["body_seconds"] = res.body_seconds;
  j["body_seconds_per_second"] = res.wall_seconds > 0 ? res.body_seconds / res.wall_seconds : 0;
  res.summary_json = c.output_dir + "/summary.json";
  writeFileAtomic(res.summary_json, j.dump(2) + "\n");
  writeFileAtomic(c.output_dir + "/summary.csv", csv.str());
}

}  // namespace gm::populate_detail
