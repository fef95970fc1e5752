#include "scene/evaluate_scene.h"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/dist.h"
#include "core/error.h"
#include "core/fs.h"
#include "infer/realism.h"
#include "scene/populate.h"

namespace gm {

namespace {

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

}  // namespace

PopulateConfig variantConfig(const PopulateConfig& base, const SceneVariant& v) {
  PopulateConfig p = base;
  p.avoid = v.avoid;
  p.crowd = v.crowd;
  p.search = v.search;
  p.goal_thresh = v.goal_thresh;
  p.stop_speed = v.stop_speed;
  p.policy = v.policy;
  p.fast_policy = v.fast_policy;
  p.fast_share = v.fast_share;
  return p;
}

SceneRow summariseScene(const std::string& name, const std::string& seed,
                        const std::vector<const PopulateResult*>& runs) {
  SceneRow row;
  row.name = name;
  row.seed = seed;
  std::vector<double> ttg, ratio, speed, contact;
  int walked = 0;
  int64_t syncs = 0;
  double corr = 0, wall = 0, body_s = 0;
  for (const PopulateResult* r : runs) {
    row.bodies += static_cast<int>(r->bodies.size());
    row.reached += r->reached;
    row.unreachable += r->unreachable;
    wall += r->wall_seconds;
    body_s += r->body_seconds;
    if (runs.size() == 1) row.png = r->png;
    for (const auto& b : r->bodies) {
      if (b.seconds <= 0) continue;
      ++walked;
      if (b.reached) {
        ttg.push_back(b.time_to_goal);
        if (b.path_length > 0) ratio.push_back(b.walked / b.path_length);
        if (b.time_to_goal > 0) speed.push_back(b.path_length / b.time_to_goal);
      }
      contact.push_back(b.contact);
      row.mesh_inside += b.mesh_inside;
      if (b.mesh_depth > row.mesh_depth)
        row.mesh_depth = b.mesh_depth, row.mesh_deepest_part = b.mesh_deepest_part;
      row.marker_inside += b.marker_inside;
      row.pelvis_inside += b.pelvis_inside;
      row.feet_off_walkable += b.feet_off_walkable;
      row.feet_off_navmesh += b.feet_outside;
      row.overlap_frames += b.overlap_frames;
      if (b.min_distance >= 0)
        row.min_distance =
            row.min_distance < 0 ? b.min_distance : std::min(row.min_distance, b.min_distance);
      row.skating += b.skating;
      row.stood += b.stood;
      row.stood_scene += b.stood_scene;
      row.waited += b.waited;
      row.missed_scene += b.missed == "scene";
      row.missed_bodies += b.missed == "bodies";
      row.missed_waited += b.missed == "waited";
      row.missed_near += b.missed == "near";
      row.missed_far += b.missed == "far";
      corr += b.correction_mean;
      ++syncs;
    }
  }
  const int full = row.bodies - row.unreachable;
  row.reach_rate = full > 0 ? static_cast<double>(row.reached) / full : 0;
  row.overlap_frames /= 2;  // each pair counted on both bodies
  if (walked > 0) {
    row.mesh_inside /= walked;
    row.marker_inside /= walked;
    row.feet_off_walkable /= walked;
    row.feet_off_navmesh /= walked;
    row.skating /= walked;
  }
  row.correction = syncs > 0 ? corr / static_cast<double>(syncs) : 0;
  row.time_to_goal = ttg.empty() ? 0 : quartiles(ttg).median;
  row.path_ratio = mean(ratio);
  row.path_speed = mean(speed);
  row.contact = contact.empty() ? 0 : quartiles(contact).median;
  row.body_seconds_per_second = wall > 0 ? body_s / wall : 0;
  return row;
}

namespace {

void writeTables(const std::string& dir, const std::vector<SceneRow>& rows) {
  std::ostringstream csv, md;
  nlohmann::json j = nlohmann::json::array();
  csv << "variant,seed,bodies,reached,unreachable,reach_rate,time_to_goal_s,path_ratio,"
         "path_speed_m_s,mesh_inside,mesh_depth_m,mesh_deepest_part,marker_inside,"
         "pelvis_inside_frames,feet_off_walkable,feet_off_navmesh,overlap_frames,min_distance_m,"
         "contact_median,"
         "skating,primitives_stood,primitives_stood_scene,primitives_waited,crowd_correction_m,"
         "missed_scene,missed_bodies,missed_waited,missed_near,missed_far,body_s_per_s\n";
  md << "| variant | seed | reached | reach rate | time to goal [s] | walked / path | path / "
        "time [m/s] | frames with a vertex > 2 cm in the scene | deepest [cm] | frames with a "
        "marker in an obstacle | pelvis-in-obstacle frames | feet off walkable | overlap "
        "frames | closest pair [m] | contact | skating | stood | of them by the scene | waited "
        "| crowd correction [cm] | missed: scene / bodies / waited / near / far | body-s/s |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
        "\n";
  for (const auto& r : rows) {
    const std::string part = r.mesh_deepest_part.empty() ? "" : " (" + r.mesh_deepest_part + ")";
    char b[1400];
    std::snprintf(b, sizeof(b),
                  "%s,%s,%d,%d,%d,%.3f,%.2f,%.3f,%.3f,%.4f,%.4f,%s,%.4f,%lld,%.4f,%.4f,%lld,%.3f,"
                  "%.3f,%.3f,%lld,%lld,%lld,%.4f,%d,%d,%d,%d,%d,%.1f\n",
                  r.name.c_str(), r.seed.c_str(), r.bodies, r.reached, r.unreachable, r.reach_rate,
                  r.time_to_goal, r.path_ratio, r.path_speed, r.mesh_inside, r.mesh_depth,
                  r.mesh_deepest_part.c_str(), r.marker_inside,
                  static_cast<long long>(r.pelvis_inside), r.feet_off_walkable, r.feet_off_navmesh,
                  static_cast<long long>(r.overlap_frames), r.min_distance, r.contact, r.skating,
                  static_cast<long long>(r.stood), static_cast<long long>(r.stood_scene),
                  static_cast<long long>(r.waited), r.correction, r.missed_scene, r.missed_bodies,
                  r.missed_waited, r.missed_near, r.missed_far, r.body_seconds_per_second);
    csv << b;
    std::snprintf(b, sizeof(b),
                  "| %s | %s | %d of %d (%d unreachable) | %.2f | %.1f | %.2f | %.2f | %.2f %% | "
                  "%.1f%s | %.1f %% | %lld | %.1f %% | %lld | %.2f | %.3f | %.3f | %lld | %lld | "
                  "%lld | %.1f | %d / %d / %d / %d / %d | %.1f |\n",
                  r.name.c_str(), r.seed.c_str(), r.reached, r.bodies, r.unreachable, r.reach_rate,
                  r.time_to_goal, r.path_ratio, r.path_speed, 100 * r.mesh_inside,
                  100 * r.mesh_depth, part.c_str(), 100 * r.marker_inside,
                  static_cast<long long>(r.pelvis_inside), 100 * r.feet_off_walkable,
                  static_cast<long long>(r.overlap_frames), r.min_distance, r.contact, r.skating,
                  static_cast<long long>(r.stood), static_cast<long long>(r.stood_scene),
                  static_cast<long long>(r.waited), 100 * r.correction, r.missed_scene,
                  r.missed_bodies, r.missed_waited, r.missed_near, r.missed_far,
                  r.body_seconds_per_second);
    md << b;
    j.push_back({{"variant", r.name},
                 {"seed", r.seed},
                 {"bodies", r.bodies},
                 {"reached", r.reached},
                 {"unreachable", r.unreachable},
                 {"reach_rate", r.reach_rate},
                 {"time_to_goal_s", r.time_to_goal},
                 {"path_ratio", r.path_ratio},
                 {"path_speed_m_s", r.path_speed},
                 {"mesh_inside", r.mesh_inside},
                 {"mesh_depth_m", r.mesh_depth},
                 {"mesh_deepest_part", r.mesh_deepest_part},
                 {"marker_inside", r.marker_inside},
                 {"pelvis_inside_frames", r.pelvis_inside},
                 {"feet_off_walkable", r.feet_off_walkable},
                 {"feet_off_navmesh", r.feet_off_navmesh},
                 {"overlap_frames", r.overlap_frames},
                 {"min_distance_m", r.min_distance},
                 {"contact_median", r.contact},
                 {"skating", r.skating},
                 {"primitives_stood", r.stood},
                 {"primitives_stood_scene", r.stood_scene},
                 {"primitives_waited", r.waited},
                 {"crowd_correction_m", r.correction},
                 {"body_seconds_per_second", r.body_seconds_per_second},
                 {"missed",
                  {{"scene", r.missed_scene},
                   {"bodies", r.missed_bodies},
                   {"waited", r.missed_waited},
                   {"near", r.missed_near},
                   {"far", r.missed_far}}},
                 {"topdown_png", r.png}});
  }
  md << "\nShares are of walking frames (until the goal), but the vertex penetration: of all "
        "written frames, every vertex of the posed body model against the scene mesh's solids "
        "(not the search's map); overlap frames count body pairs closer than avoid.min_separation; "
        "walked / "
        "path and path / time are means over the bodies that reached their goals; seed `all` "
        "is the total over the seeds; missed: the bodies with a full path that did not reach "
        "their goals, by cause (a quarter or more of their primitives stood with every "
        "candidate rejected by the scene, or by the separation from the other bodies, or "
        "waited for the crowd's plan; else out of time within twice goal_thresh of the goal, "
        "or farther).\n";
  writeFileAtomic(dir + "/table.csv", csv.str());
  writeFileAtomic(dir + "/table.md", md.str());
  writeFileAtomic(dir + "/table.json", j.dump(2) + "\n");
}

}  // namespace

std::vector<SceneRow> runEvaluateScene(const EvaluateSceneConfig& c, bool quiet) {
  if (c.protocol != "population")
    throw CheckError("runEvaluateScene: protocol " + c.protocol +
                     " (protocol single is runEvaluateSingle)");
  ensureDirectory(c.base.output_dir);
  if (dist::rank() == 0) writeFileAtomic(c.base.output_dir + "/config.yaml", toYaml(c));
  const std::vector<uint64_t> seeds =
      c.seeds.empty() ? std::vector<uint64_t>{c.base.seed} : c.seeds;
  std::vector<SceneRow> rows;
  for (const auto& v : c.variants) {
    std::vector<PopulateResult> results;
    for (uint64_t seed : seeds) {
      PopulateConfig p = variantConfig(c.base, v);
      p.seed = seed;
      p.output_dir = c.base.output_dir + "/" + v.name + "/seed_" + std::to_string(seed);
      if (!quiet && dist::rank() == 0)
        std::printf("variant %s, seed %llu\n", v.name.c_str(),
                    static_cast<unsigned long long>(seed));
      results.push_back(runPopulate(p, quiet));
    }
    if (dist::rank() > 0) continue;
    std::vector<const PopulateResult*> all;
    for (size_t i = 0; i < seeds.size(); ++i) {
      rows.push_back(summariseScene(v.name, std::to_string(seeds[i]), {&results[i]}));
      all.push_back(&results[i]);
    }
    if (seeds.size() > 1) rows.push_back(summariseScene(v.name, "all", all));
  }
  if (dist::rank() == 0) writeTables(c.base.output_dir, rows);
  return rows;
}

}  // namespace gm
