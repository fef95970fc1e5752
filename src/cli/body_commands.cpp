#include <ATen/Parallel.h>

#include <cstdio>
#include <cxxopts.hpp>
#include <iostream>

#include "body/body_config.h"
#include "body/body_demo.h"
#include "body/synth_body.h"
#include "cli/commands.h"
#include "cli/registry.h"
#include "core/error.h"
#include "core/runtime.h"

namespace gm::cli {

void applyThreads(int threads) {
  if (threads < 1 || threads > 256) throw CheckError("--threads must be in [1, 256]");
  at::set_num_threads(threads);
  // OpenBLAS's own pool too: left to OPENBLAS_NUM_THREADS (or its default of every core),
  // another thread count rounds products differently, and a seeded search amplifies that
  // into another population; --threads alone decides.
  setBlasThreads(threads);
}

int bodySynth(int argc, char** argv) {
  cxxopts::Options o("gamma body synth",
                     "Write SMPLX_{MALE,FEMALE,NEUTRAL}.npz (official SMPL-X schema) and "
                     "markers_ssm2_67.json for the project's synthetic body.");
  o.add_options()("out", "output folder", cxxopts::value<std::string>())(
      "vertices", "approximate vertex count, 500..200000",
      cxxopts::value<int>()->default_value("10000"))(
      "seed", "0 = canonical proportions; other values jitter them",
      cxxopts::value<uint64_t>()->default_value("0"))(
      "threads", "intra-op threads", cxxopts::value<int>()->default_value("1"))("h,help",
                                                                                "show help");
  auto r = o.parse(argc, argv);
  if (r.count("help")) {
    std::cout << o.help() << "\n";
    return 0;
  }
  if (!r.count("out")) throw CheckError("--out DIR is required");
  applyThreads(r["threads"].as<int>());
  SynthBodyOptions so;
  so.target_vertices = r["vertices"].as<int>();
  so.seed = r["seed"].as<uint64_t>();
  const std::string dir = r["out"].as<std::string>();
  writeSynthBody(dir, so);
  std::cout << "wrote SMPLX_MALE.npz, SMPLX_FEMALE.npz, SMPLX_NEUTRAL.npz and "
               "markers_ssm2_67.json to "
            << dir << "\n";
  return 0;
}

int bodyDemo(int argc, char** argv) {
  cxxopts::Options o("gamma body demo",
                     "Write an OBJ of a few random bodies (and their 67 markers) from an "
                     "SMPL-X-format model folder.");
  o.add_options()("config", "YAML config (see configs/body/demo.yaml)",
                  cxxopts::value<std::string>())(
      "threads", "intra-op threads", cxxopts::value<int>()->default_value("1"))("h,help",
                                                                                "show help");
  auto r = o.parse(argc, argv);
  if (r.count("help")) {
    std::cout << o.help() << "\n";
    return 0;
  }
  if (!r.count("config")) throw CheckError("--config FILE is required");
  applyThreads(r["threads"].as<int>());
  const auto cfg = loadBodyDemoConfig(r["config"].as<std::string>());
  const auto res = runBodyDemo(cfg);
  for (size_t i = 0; i < res.bodies.size(); ++i)
    std::printf("body %zu: %-6s height %.3f m  betas[0..2] %+.2f %+.2f %+.2f\n", i,
                res.bodies[i].gender.c_str(), res.bodies[i].height_m, res.bodies[i].betas[0],
                res.bodies[i].betas.size() > 1 ? res.bodies[i].betas[1] : 0.0,
                res.bodies[i].betas.size() > 2 ? res.bodies[i].betas[2] : 0.0);
  std::printf("wrote %s, %s and the resolved config %s\n", res.mesh_obj.c_str(),
              res.markers_obj.c_str(), res.config_yaml.c_str());
  return 0;
}

std::vector<Command> bodyCommands() {
  return {
      {"body synth", "write the synthetic SMPL-X-format body model and its 67 markers", bodySynth,
       false, std::nullopt},
      {"body demo", "write an OBJ of a few random bodies from a model folder", bodyDemo, false,
       ConfigSpec{"body/demo.yaml", "", resolveWith(loadBodyDemoConfig)}},
  };
}

}  // namespace gm::cli
