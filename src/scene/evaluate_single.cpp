#include "scene/evaluate_single.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/dist.h"
#include "core/error.h"
#include "core/fs.h"
#include "scene/evaluate_scene.h"
#include "scene/navmesh.h"
#include "scene/populate.h"
#include "scene/rooms.h"

namespace fs = std::filesystem;

namespace gm {

std::vector<std::string> expandScenes(const std::vector<std::string>& entries) {
  std::vector<std::string> objs;
  for (const auto& e : entries) {
    if (fs::is_directory(e)) {
      std::vector<std::string> found;
      for (const auto& f : fs::directory_iterator(e))
        if (f.is_regular_file() && f.path().extension() == ".obj")
          found.push_back(f.path().string());
      if (found.empty()) throw ConfigError(e + ": key 'scenes': the folder holds no .obj file");
      std::sort(found.begin(), found.end());
      objs.insert(objs.end(), found.begin(), found.end());
    } else if (fs::is_regular_file(e)) {
      objs.push_back(e);
    } else {
      throw ConfigError(e + ": key 'scenes': no such OBJ file or folder");
    }
  }
  return objs;
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Sums {
  int pairs = 0, skipped = 0, reached = 0, valid = 0;
  double time = 0, dist = 0, dist_joints = 0, contact = 0, feet = 0, joints = 0, feet_path = 0,
         marker = 0, ratio = 0;
  int ratio_n = 0;
  double wall = 0, body_s = 0;

  void add(const PopulateResult& r) {
    wall += r.wall_seconds;
    body_s += r.body_seconds;
    for (const PopulatedBody& b : r.bodies) {
      ++pairs;
      if (b.path_status != pathStatusName(PathStatus::Ok) || b.seconds <= 0) {
        ++skipped;
        continue;
      }
      ++valid;
      dist += b.final_dist;
      dist_joints += b.final_dist_joints;
      contact += b.contact_feet;
      feet += 1 - b.feet_outside;
      joints += 1 - b.foot_joints_outside;
      feet_path += 1 - b.feet_outside_path_navmesh;
      marker += b.marker_in_solid;
      if (!b.reached) continue;
      ++reached;
      time += b.time_to_goal;
      if (b.path_length > 0) ratio += b.walked / b.path_length, ++ratio_n;
    }
  }
  SingleRow row(const std::string& variant, const std::string& scene) const {
    SingleRow r;
    r.variant = variant;
    r.scene = scene;
    r.pairs = pairs;
    r.skipped = skipped;
    const double n = valid > 0 ? valid : kNaN;
    r.success = reached / n;
    r.time_s = reached > 0 ? time / reached : kNaN;
    r.final_dist_m = dist / n;
    r.final_dist_joints_m = dist_joints / n;
    r.contact = contact / n;
    r.feet_in_navmesh = feet / n;
    r.foot_joints_in_navmesh = joints / n;
    r.feet_in_path_navmesh = feet_path / n;
    r.marker_in_obstacle = marker / n;
    r.walked_over_path = ratio_n > 0 ? ratio / ratio_n : kNaN;
    r.body_seconds_per_second = wall > 0 ? body_s / wall : 0;
    return r;
  }
};

// NaN (no pair to average) as JSON null.
nlohmann::json num(double v) {
  return std::isnan(v) ? nlohmann::json() : nlohmann::json(v);
}

void writeTables(const std::string& dir, const std::vector<SingleRow>& rows, double goal_thresh,
                 double measure_radius, double bake_radius) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  std::ostringstream csv, md;
  csv << "variant,scene,pairs,skipped,success,time_s,final_dist_m,contact,feet_in_navmesh,"
         "marker_in_obstacle,walked_over_path,body_s_per_s,foot_joints_in_navmesh,"
         "feet_in_path_navmesh,final_dist_joints_m\n";
  md << "| variant | scene | pairs (skipped) | success | time [s] | avg. dist [m] | contact | "
        "feet in navmesh | marker in obstacle | walked / path | body-s/s | foot joints in "
        "navmesh (DIMOS) | feet in path navmesh | avg. dist, nearest joint (DIMOS) [m] |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    nlohmann::ordered_json o;
    o["variant"] = r.variant;
    o["scene"] = r.scene;
    o["success"] = num(r.success);
    o["time_s"] = num(r.time_s);
    o["final_dist_m"] = num(r.final_dist_m);
    o["contact"] = num(r.contact);
    o["feet_in_navmesh"] = num(r.feet_in_navmesh);
    o["marker_in_obstacle"] = num(r.marker_in_obstacle);
    o["walked_over_path"] = num(r.walked_over_path);
    j.push_back(o);
    char b[512];
    std::snprintf(b, sizeof(b),
                  "%s,%s,%d,%d,%.4f,%.3f,%.4f,%.4f,%.4f,%.4f,%.4f,%.1f,%.4f,%.4f,%.4f\n",
                  r.variant.c_str(), r.scene.c_str(), r.pairs, r.skipped, r.success, r.time_s,
                  r.final_dist_m, r.contact, r.feet_in_navmesh, r.marker_in_obstacle,
                  r.walked_over_path, r.body_seconds_per_second, r.foot_joints_in_navmesh,
                  r.feet_in_path_navmesh, r.final_dist_joints_m);
    csv << b;
    std::snprintf(b, sizeof(b),
                  "| %s | %s | %d (%d) | %.2f | %.2f | %.2f | %.2f | %.3f | %.3f | %.2f | %.1f | "
                  "%.3f | %.3f | %.2f |\n",
                  r.variant.c_str(), r.scene.c_str(), r.pairs, r.skipped, r.success, r.time_s,
                  r.final_dist_m, r.contact, r.feet_in_navmesh, r.marker_in_obstacle,
                  r.walked_over_path, r.body_seconds_per_second, r.foot_joints_in_navmesh,
                  r.feet_in_path_navmesh, r.final_dist_joints_m);
    md << b;
  }
  const double judge = measure_radius > 0 ? measure_radius : bake_radius;
  char note[1400];
  std::snprintf(note, sizeof(note),
                "\nDIMOS's single-body protocol: success = the pelvis ends a primitive within "
                "%.2f m (horizontal) of the goal; time to the goal and walked / path over the "
                "successful pairs, the rest over all pairs with a complete navmesh path (pairs "
                "without one are skipped and counted in brackets); contact = Eq. 11 on the foot "
                "markers; feet in navmesh (every foot marker within 5 cm of the navmesh baked "
                "for a %.2f m agent), foot joints in navmesh (DIMOS's measure: the ankle and foot "
                "joints over that navmesh), feet in path navmesh (the markers over the %.2f m "
                "navmesh the pairs and paths are planned on) and marker in obstacle (> 2 cm "
                "inside the scene mesh's solids) are shares of walking frames; avg. dist is the "
                "pelvis's at the end, DIMOS's nearest joint's beside it; scene `all` pools "
                "every scene.\n",
                goal_thresh, judge, bake_radius);
  md << note;
  writeFileAtomic(dir + "/table.json", j.dump(2) + "\n");
  writeFileAtomic(dir + "/table.csv", csv.str());
  writeFileAtomic(dir + "/table.md", md.str());
}

// The navmesh beside the OBJ (NAME.nav.bin, as `gamma scene rooms` writes) when it was baked
// for these settings; otherwise one baked into the output folder (the scene's folder is
// never written).
std::string navmeshFor(const std::string& obj, const NavmeshConfig& bake, const std::string& out) {
  if (navmeshBeside(obj, bake)) return navmeshBesidePath(obj);
  return (fs::path(out) / "navmesh" / (fs::path(obj).stem().string() + ".nav.bin")).string();
}

}  // namespace

std::vector<SingleRow> runEvaluateSingle(const EvaluateSceneConfig& c, bool quiet) {
  const std::vector<std::string> objs = expandScenes(c.scenes);
  ensureDirectory(c.base.output_dir);
  ensureDirectory(c.base.output_dir + "/navmesh");
  if (dist::rank() == 0) writeFileAtomic(c.base.output_dir + "/config.yaml", toYaml(c));
  std::vector<SingleRow> rows;
  for (const auto& v : c.variants) {
    Sums all;
    for (const auto& obj : objs) {
      const std::string stem = fs::path(obj).stem().string();
      PopulateConfig p = variantConfig(c.base, v);
      p.seed = c.seeds.empty() ? c.base.seed : c.seeds[0];
      p.interact = false;
      p.num_bodies = c.pairs_per_scene;
      p.scene.mesh = obj;
      p.scene.navmesh = navmeshFor(obj, p.scene.bake, c.base.output_dir);
      p.output_dir = c.base.output_dir + "/" + v.name + "/" + stem;
      if (!quiet && dist::rank() == 0)
        std::printf("variant %s, scene %s: %d pairs\n", v.name.c_str(), stem.c_str(), p.num_bodies);
      const PopulateResult r = runPopulate(p, quiet);
      if (dist::rank() > 0) continue;
      Sums one;
      one.add(r);
      all.add(r);
      rows.push_back(one.row(v.name, stem));
    }
    if (dist::rank() == 0) rows.push_back(all.row(v.name, "all"));
  }
  if (dist::rank() == 0)
    writeTables(c.base.output_dir, rows, c.variants.front().goal_thresh,
                c.base.scene.measure_radius, c.base.scene.bake.agent_radius);
  return rows;
}

}  // namespace gm
