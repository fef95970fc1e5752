#include "scene/evaluate_scene.h"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/dist.h"
#include "core/fs.h"
#include "infer/realism.h"
#include "scene/populate.h"

namespace gm {

namespace {

SceneRow summarise(const std::string& name, const PopulateResult& r) {
  SceneRow row;
  row.name = name;
  row.bodies = static_cast<int>(r.bodies.size());
  row.reached = r.reached;
  row.unreachable = r.unreachable;
  const int full = row.bodies - row.unreachable;
  row.reach_rate = full > 0 ? static_cast<double>(r.reached) / full : 0;
  std::vector<double> ttg, ratio, contact;
  int walked = 0;
  for (const auto& b : r.bodies) {
    if (b.seconds <= 0) continue;
    ++walked;
    if (b.reached) {
      ttg.push_back(b.time_to_goal);
      if (b.path_length > 0) ratio.push_back(b.walked / b.path_length);
    }
    contact.push_back(b.contact);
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
  }
  row.overlap_frames /= 2;  // each pair counted on both bodies
  if (walked > 0) {
    row.marker_inside /= walked;
    row.feet_off_walkable /= walked;
    row.feet_off_navmesh /= walked;
    row.skating /= walked;
  }
  row.time_to_goal = ttg.empty() ? 0 : quartiles(ttg).median;
  row.path_ratio = ratio.empty() ? 0 : quartiles(ratio).median;
  row.contact = contact.empty() ? 0 : quartiles(contact).median;
  row.body_seconds_per_second = r.wall_seconds > 0 ? r.body_seconds / r.wall_seconds : 0;
  row.png = r.png;
  return row;
}

void writeTables(const std::string& dir, const std::vector<SceneRow>& rows) {
  std::ostringstream csv, md;
  nlohmann::json j = nlohmann::json::array();
  csv << "variant,bodies,reached,unreachable,reach_rate,time_to_goal_s,path_ratio,"
         "marker_inside,pelvis_inside_frames,feet_off_walkable,feet_off_navmesh,overlap_frames,"
         "min_distance_m,contact_median,skating,primitives_stood,body_s_per_s\n";
  md << "| variant | reached | reach rate | time to goal [s] | walked / path | frames with a "
        "marker in an obstacle | pelvis-in-obstacle frames | feet off walkable | overlap "
        "frames | closest pair [m] | contact | skating | stood | body-s/s |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    char b[1024];
    std::snprintf(b, sizeof(b),
                  "%s,%d,%d,%d,%.3f,%.2f,%.3f,%.4f,%lld,%.4f,%.4f,%lld,%.3f,%.3f,%.3f,%lld,%.1f\n",
                  r.name.c_str(), r.bodies, r.reached, r.unreachable, r.reach_rate, r.time_to_goal,
                  r.path_ratio, r.marker_inside, static_cast<long long>(r.pelvis_inside),
                  r.feet_off_walkable, r.feet_off_navmesh, static_cast<long long>(r.overlap_frames),
                  r.min_distance, r.contact, r.skating, static_cast<long long>(r.stood),
                  r.body_seconds_per_second);
    csv << b;
    std::snprintf(b, sizeof(b),
                  "| %s | %d of %d (%d unreachable) | %.2f | %.1f | %.2f | %.1f %% | %lld | %.1f "
                  "%% | %lld | %.2f | %.3f | %.3f | %lld | %.1f |\n",
                  r.name.c_str(), r.reached, r.bodies, r.unreachable, r.reach_rate, r.time_to_goal,
                  r.path_ratio, 100 * r.marker_inside, static_cast<long long>(r.pelvis_inside),
                  100 * r.feet_off_walkable, static_cast<long long>(r.overlap_frames),
                  r.min_distance, r.contact, r.skating, static_cast<long long>(r.stood),
                  r.body_seconds_per_second);
    md << b;
    j.push_back({{"variant", r.name},
                 {"bodies", r.bodies},
                 {"reached", r.reached},
                 {"unreachable", r.unreachable},
                 {"reach_rate", r.reach_rate},
                 {"time_to_goal_s", r.time_to_goal},
                 {"path_ratio", r.path_ratio},
                 {"marker_inside", r.marker_inside},
                 {"pelvis_inside_frames", r.pelvis_inside},
                 {"feet_off_walkable", r.feet_off_walkable},
                 {"feet_off_navmesh", r.feet_off_navmesh},
                 {"overlap_frames", r.overlap_frames},
                 {"min_distance_m", r.min_distance},
                 {"contact_median", r.contact},
                 {"skating", r.skating},
                 {"primitives_stood", r.stood},
                 {"body_seconds_per_second", r.body_seconds_per_second},
                 {"topdown_png", r.png}});
  }
  md << "\nShares are of walking frames (until the goal); overlap frames count body pairs "
        "closer than avoid.min_separation; walked / path compares the pelvis path with the "
        "navmesh path of the bodies that reached their goals.\n";
  writeFileAtomic(dir + "/table.csv", csv.str());
  writeFileAtomic(dir + "/table.md", md.str());
  writeFileAtomic(dir + "/table.json", j.dump(2) + "\n");
}

}  // namespace

std::vector<SceneRow> runEvaluateScene(const EvaluateSceneConfig& c, bool quiet) {
  ensureDirectory(c.base.output_dir);
  if (dist::rank() == 0) writeFileAtomic(c.base.output_dir + "/config.yaml", toYaml(c));
  std::vector<SceneRow> rows;
  for (const auto& v : c.variants) {
    PopulateConfig p = c.base;
    p.avoid = v.avoid;
    p.search = v.search;
    p.lookahead = v.lookahead;
    p.goal_thresh = v.goal_thresh;
    p.output_dir = c.base.output_dir + "/" + v.name;
    if (!quiet && dist::rank() == 0) std::printf("variant %s\n", v.name.c_str());
    const PopulateResult r = runPopulate(p, quiet);
    if (dist::rank() == 0) rows.push_back(summarise(v.name, r));
  }
  if (dist::rank() == 0) writeTables(c.base.output_dir, rows);
  return rows;
}

}  // namespace gm
