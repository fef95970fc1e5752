#include <cstdio>
#include <cxxopts.hpp>
#include <iostream>

#include "cli/commands.h"
#include "cli/launch.h"
#include "core/config.h"
#include "core/error.h"
#include "scene/navmesh.h"
#include "scene/populate.h"
#include "scene/scene_mesh.h"
#include "train/trainer.h"

namespace gm::cli {

int sceneDemoCmd(int argc, char** argv) {
  cxxopts::Options o("gamma scene demo",
                     "Write the project's demo scene (rooms, corridor, obstacles) as a Z-up OBJ.");
  o.add_options()("out", "OBJ file to write", cxxopts::value<std::string>())("h,help", "show help");
  auto r = o.parse(argc, argv);
  if (r.count("help")) {
    std::cout << o.help() << "\n";
    return 0;
  }
  if (!r.count("out")) throw CheckError("--out FILE.obj is required");
  SceneMesh m = makeDemoScene();
  writeSceneObj(r["out"].as<std::string>(), m);
  std::printf("wrote %s (%lld triangles)\n", r["out"].as<std::string>().c_str(),
              static_cast<long long>(m.numTriangles()));
  return 0;
}

int populateCmd(int argc, char** argv) {
  bool quiet = false;
  int nproc = 1;
  const std::string cfg = parseConfigOnly(
      argc, argv, "gamma populate",
      "Bodies of random shape walk navmesh paths in a scene (policy + search).", &quiet, &nproc);
  if (cfg.empty()) return 0;
  if (nproc > 1) return launchRanks(nproc, "populate");
  const PopulateConfig c = loadPopulateConfig(cfg);
  joinGroup(c.output_dir);
  PopulateResult res = runPopulate(c, quiet);
  int reached = 0;
  for (const auto& b : res.bodies) reached += b.reached;
  if (res.bake_seconds > 0) std::printf("navmesh baked in %.2f s\n", res.bake_seconds);
  std::printf("%d of %zu bodies reached their goals; %.1f body-seconds of motion in %.1f s\n",
              reached, res.bodies.size(), res.body_seconds, res.wall_seconds);
  std::printf(
      "outputs in %s:\n  %s (scene + all bodies, opens in Blender / any glTF viewer)\n"
      "  %s\n  %s (and summary.csv, body_NNN.npz, body_NNN_primitives.h5)\n",
      c.output_dir.c_str(), res.glb.c_str(), res.png.c_str(), res.summary_json.c_str());
  return 0;
}

int modelsHalfCmd(int argc, char** argv) {
  cxxopts::Options o("gamma models half",
                     "Copy checkpoints without optimizer state, weights in half precision.");
  o.add_options()("in", "input checkpoint", cxxopts::value<std::string>())(
      "out", "output checkpoint", cxxopts::value<std::string>())("h,help", "show help");
  auto r = o.parse(argc, argv);
  if (r.count("help")) {
    std::cout << o.help() << "\n";
    return 0;
  }
  if (!r.count("in") || !r.count("out")) throw CheckError("--in FILE and --out FILE are required");
  const int64_t bytes = writeHalfCheckpoint(r["in"].as<std::string>(), r["out"].as<std::string>());
  std::printf("wrote %s (%.2f MB)\n", r["out"].as<std::string>().c_str(), bytes / 1e6);
  return 0;
}

}  // namespace gm::cli
