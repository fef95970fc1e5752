// `gamma view PATH`: the browser viewer of a result folder or GLB (src/view/viewer.h).
#include <cstdio>
#include <cxxopts.hpp>
#include <iostream>

#include "cli/commands.h"
#include "cli/registry.h"
#include "core/error.h"
#include "view/viewer.h"

namespace gm::cli {

int viewCmd(int argc, char** argv) {
  cxxopts::Options o("gamma view",
                     "Serve a local page (127.0.0.1) that plays a result's bodies in their scene: "
                     "play/pause, time slider, body picker with follow camera, and the paths, "
                     "starts and goals of summary.json. PATH: a populate, generate or evaluate "
                     "output folder, or one .glb file.");
  o.add_options()("path", "result folder or .glb", cxxopts::value<std::string>())(
      "port", "port on 127.0.0.1 (0: any free port)", cxxopts::value<int>()->default_value("8765"))(
      "timeout", "stop after this many seconds (0: run until Ctrl-C)",
      cxxopts::value<double>()->default_value("0"))(
      "exit-after-report", "stop once the page has loaded a file and reported it (for scripts)")(
      "web", "page assets folder (default: the source tree's src/view/web)",
      cxxopts::value<std::string>()->default_value(""))("h,help", "show help");
  o.parse_positional({"path"});
  o.positional_help("PATH");
  auto r = o.parse(argc, argv);
  if (r.count("help")) {
    std::cout << o.help() << "\n";
    return 0;
  }
  if (!r.count("path")) throw CheckError("PATH (a result folder or a .glb) is required");
  ViewOptions v;
  v.path = r["path"].as<std::string>();
  v.port = r["port"].as<int>();
  if (v.port < 0 || v.port > 65535)
    throw CheckError("--port: expected 0..65535, got " + std::to_string(v.port));
  v.timeout_s = r["timeout"].as<double>();
  if (v.timeout_s < 0) throw CheckError("--timeout: expected >= 0 seconds");
  v.exit_after_report = r.count("exit-after-report") > 0;
  v.web_dir = r["web"].as<std::string>();
  serveViewer(v);
  return 0;
}

std::vector<Command> viewCommands() {
  return {
      {"view", "play a result folder or GLB in the browser (local page, three.js)", viewCmd, false,
       std::nullopt},
  };
}

}  // namespace gm::cli
