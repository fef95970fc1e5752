#include <cstdio>
#include <cxxopts.hpp>
#include <iostream>

#include "cli/commands.h"
#include "cli/launch.h"
#include "cli/registry.h"
#include "core/dist.h"
#include "core/error.h"
#include "scene/evaluate_scene.h"
#include "scene/evaluate_single.h"
#include "scene/navmesh.h"
#include "scene/populate.h"
#include "scene/rooms.h"
#include "scene/scene_config.h"
#include "scene/scene_mesh.h"

namespace gm::cli {

int sceneDemoCmd(int argc, char** argv) {
  cxxopts::Options o("gamma scene demo",
                     "Write one of the project's scenes as a Z-up OBJ: rooms (the demo's rooms, "
                     "corridor and obstacles), apartment (a furnished flat with a terrace) or "
                     "hall (an open hall with columns and benches).");
  o.add_options()("out", "OBJ file to write", cxxopts::value<std::string>())(
      "scene", "rooms | apartment | hall", cxxopts::value<std::string>()->default_value("rooms"))(
      "h,help", "show help");
  auto r = o.parse(argc, argv);
  if (r.count("help")) {
    std::cout << o.help() << "\n";
    return 0;
  }
  if (!r.count("out")) throw CheckError("--out FILE.obj is required");
  const std::string which = r["scene"].as<std::string>();
  if (which != "rooms" && which != "apartment" && which != "hall")
    throw CheckError("--scene: expected rooms, apartment or hall, got '" + which + "'");
  SceneMesh m = which == "rooms"       ? makeDemoScene()
                : which == "apartment" ? makeApartmentScene()
                                       : makeHallScene();
  writeSceneObj(r["out"].as<std::string>(), m);
  std::printf("wrote %s (%lld triangles)\n", r["out"].as<std::string>().c_str(),
              static_cast<long long>(m.numTriangles()));
  return 0;
}

int sceneRoomsCmd(int argc, char** argv) {
  RoomsOptions d;
  cxxopts::Options o("gamma scene rooms",
                     "Write random furnished rooms (DIMOS's locomotion protocol): room_NNN.obj, "
                     "its navmesh room_NNN.nav.bin and rooms.json (sizes, doors, furniture).");
  auto num = [](auto v) { return cxxopts::value<decltype(v)>()->default_value(std::to_string(v)); };
  o.add_options()("out", "folder to write", cxxopts::value<std::string>())(
      "count", "rooms", num(d.count))("seed", "random seed; room r draws from (seed, r)",
                                      num(d.seed))("side-min", "[m] shortest interior side",
                                                   num(d.side_min))(
      "side-max", "[m] longest interior side", num(d.side_max))(
      "furniture-max", "pieces tried per room (between half of it and it)", num(d.furniture_max))(
      "doors-min", "doors per room, at least", num(d.doors_min))(
      "doors-max", "doors per room, at most", num(d.doors_max))(
      "agent-radius", "[m] free-floor check and navmesh bake", num(d.agent_radius))(
      "passage-width",
      "[m] no furniture leaves a passage narrower than this to any of the free floor",
      num(d.passage_width))("h,help", "show help");
  auto r = o.parse(argc, argv);
  if (r.count("help")) {
    std::cout << o.help() << "\n";
    return 0;
  }
  if (!r.count("out")) throw CheckError("--out DIR is required");
  RoomsOptions ro;
  ro.count = r["count"].as<int>();
  ro.seed = r["seed"].as<uint64_t>();
  ro.side_min = r["side-min"].as<double>();
  ro.side_max = r["side-max"].as<double>();
  ro.furniture_max = r["furniture-max"].as<int>();
  ro.doors_min = r["doors-min"].as<int>();
  ro.doors_max = r["doors-max"].as<int>();
  ro.agent_radius = r["agent-radius"].as<double>();
  ro.passage_width = r["passage-width"].as<double>();
  const RoomsWritten w = writeRandomRooms(ro, r["out"].as<std::string>());
  std::printf("wrote %zu rooms with their navmeshes; %s\n", w.objs.size(), w.json.c_str());
  return 0;
}

int populateCmd(int argc, char** argv) {
  bool quiet = false;
  int nproc = 1;
  const std::string cfg = parseConfigOnly(
      argc, argv, "gamma populate",
      "Bodies of random shape walk navmesh paths in a scene (policy + search).", &quiet, &nproc);
  if (cfg.empty()) return 0;
  if (nproc > 1) return launchRanks(nproc);
  const PopulateConfig c = loadPopulateConfig(cfg);
  joinGroup(c.output_dir);
  PopulateResult res = runPopulate(c, quiet);
  if (dist::rank() > 0) return 0;
  if (res.bake_seconds > 0) std::printf("navmesh baked in %.2f s\n", res.bake_seconds);
  std::printf("%s", populateSummaryText(res).c_str());
  std::printf(
      "outputs in %s:\n  %s (scene + all bodies, opens in Blender / any glTF viewer)\n"
      "  %s\n  %s (and summary.csv, body_NNN.npz, body_NNN_primitives.h5)\n",
      c.output_dir.c_str(), res.glb.c_str(), res.png.c_str(), res.summary_json.c_str());
  return 0;
}

int evaluateSceneCmd(int argc, char** argv) {
  bool quiet = false;
  int nproc = 1;
  const std::string cfg = parseConfigOnly(
      argc, argv, "gamma evaluate scene",
      "Scene metrics per variant of the scene terms and per seed: reach rate, time to goal, "
      "path ratio, body meshes in the scene, feet off the walkable area, body-body distances.",
      &quiet, &nproc);
  if (cfg.empty()) return 0;
  if (nproc > 1) return launchRanks(nproc);
  const EvaluateSceneConfig c = loadEvaluateSceneConfig(cfg);
  joinGroup(c.base.output_dir);
  if (c.protocol == "single") {
    const std::vector<SingleRow> rows = runEvaluateSingle(c, quiet);
    if (dist::rank() > 0) return 0;
    std::printf("%-14s %-12s %11s %7s %7s %8s %7s %8s %8s %7s %8s\n", "variant", "scene",
                "pairs(skip)", "success", "time_s", "dist_m", "contact", "feet_nav", "mark_obs",
                "walk/pth", "body-s/s");
    for (const auto& r : rows)
      std::printf("%-14s %-12s %6d (%2d) %7.3f %7.2f %8.3f %7.3f %8.3f %8.4f %7.2f %8.1f\n",
                  r.variant.c_str(), r.scene.c_str(), r.pairs, r.skipped, r.success, r.time_s,
                  r.final_dist_m, r.contact, r.feet_in_navmesh, r.marker_in_obstacle,
                  r.walked_over_path, r.body_seconds_per_second);
    std::printf("written: %s/table.{csv,json,md} and a folder per variant and scene\n",
                c.base.output_dir.c_str());
    return 0;
  }
  const std::vector<SceneRow> rows = runEvaluateScene(c, quiet);
  if (dist::rank() > 0) return 0;
  std::printf("%-14s %5s %9s %6s %6s %6s %8s %7s %7s %8s %8s %7s %7s %8s %8s  %s\n", "variant",
              "seed", "reached", "rate", "ttg_s", "ratio", "mesh_in%", "deep_cm", "mark_in%",
              "offwalk%", "overlap", "min_d", "contact", "skating", "body-s/s",
              "missed scene/bodies/waited/near/far");
  for (const auto& r : rows)
    std::printf(
        "%-14s %5s %5d/%-3d %6.2f %6.1f %6.2f %8.2f %7.1f %7.2f %8.2f %8lld %7.2f %7.3f "
        "%8.3f %8.1f  %d/%d/%d/%d/%d\n",
        r.name.c_str(), r.seed.c_str(), r.reached, r.bodies, r.reach_rate, r.time_to_goal,
        r.path_ratio, 100 * r.mesh_inside, 100 * r.mesh_depth, 100 * r.marker_inside,
        100 * r.feet_off_walkable, static_cast<long long>(r.overlap_frames), r.min_distance,
        r.contact, r.skating, r.body_seconds_per_second, r.missed_scene, r.missed_bodies,
        r.missed_waited, r.missed_near, r.missed_far);
  std::printf("written: %s/table.{csv,json,md} and a folder per variant\n",
              c.base.output_dir.c_str());
  return 0;
}

std::vector<Command> sceneCommands() {
  return {
      {"populate", "bodies walk navmesh paths in a scene with the policy and search", populateCmd,
       true, ConfigSpec{"populate/demo.yaml", "", resolveWith(loadPopulateConfig)}},
      {"evaluate scene",
       "scene metrics of populations: reach, penetration, feet off, body distances",
       evaluateSceneCmd, true,
       ConfigSpec{"evaluate/scene.yaml", "scene", resolveWith(loadEvaluateSceneConfig)}},
      {"scene demo", "write the project's demo scene OBJ (rooms and obstacles)", sceneDemoCmd,
       false, std::nullopt},
      {"scene rooms", "random furnished rooms with navmeshes (DIMOS's protocol scenes)",
       sceneRoomsCmd, false, std::nullopt},
  };
}

}  // namespace gm::cli
