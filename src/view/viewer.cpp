#include "view/viewer.h"

#include <httplib.h>
#include <sys/socket.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/error.h"
#include "core/fs.h"

#ifndef GAMMA_VIEW_WEB_DIR
#define GAMMA_VIEW_WEB_DIR ""
#endif

namespace gm {

namespace fs = std::filesystem;

namespace {

void collectGlbs(const fs::path& root, const fs::path& dir, int depth, ViewIndex& out) {
  std::vector<fs::directory_entry> entries;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) entries.push_back(e);
  std::sort(entries.begin(), entries.end(),
            [](const auto& a, const auto& b) { return a.path() < b.path(); });
  for (const auto& e : entries) {
    if (e.is_directory(ec)) {
      if (depth > 0) collectGlbs(root, e.path(), depth - 1, out);
    } else if (e.path().extension() == ".glb") {
      ViewItem it;
      it.glb = fs::relative(e.path(), root).generic_string();
      const fs::path summary = e.path().parent_path() / "summary.json";
      if (fs::exists(summary)) it.summary = fs::relative(summary, root).generic_string();
      out.items.push_back(it);
    }
  }
}

}  // namespace

ViewIndex indexResults(const std::string& path, int max_depth) {
  std::error_code ec;
  const fs::path p = fs::absolute(path, ec);
  if (!fs::exists(p))
    throw IoError(path + ": no such file or folder (expected a result folder or a .glb)");
  ViewIndex idx;
  if (fs::is_regular_file(p)) {
    if (p.extension() != ".glb")
      throw IoError(path + ": not a .glb file (expected a result folder or a .glb)");
    idx.root = p.parent_path().string();
    ViewItem it;
    it.glb = p.filename().string();
    if (fs::exists(p.parent_path() / "summary.json")) it.summary = "summary.json";
    idx.items.push_back(it);
    return idx;
  }
  if (!fs::is_directory(p)) throw IoError(path + ": neither a folder nor a .glb file");
  idx.root = p.string();
  collectGlbs(p, p, max_depth, idx);
  if (idx.items.empty())
    throw IoError(path + ": no .glb file in this folder or " + std::to_string(max_depth) +
                  " levels below (populate, generate and evaluate scene write them; "
                  "generate needs write_glb: true)");
  return idx;
}

std::string viewIndexJson(const ViewIndex& index) {
  nlohmann::json items = nlohmann::json::array();
  for (const auto& it : index.items) items.push_back({{"glb", it.glb}, {"summary", it.summary}});
  return nlohmann::json{{"root", fs::path(index.root).filename().string()}, {"items", items}}
      .dump();
}

std::string viewWebDir(const std::string& override_dir) {
  std::string dir = override_dir;
  if (dir.empty())
    if (const char* e = std::getenv("GAMMA_VIEW_WEB")) dir = e;
  if (dir.empty()) dir = GAMMA_VIEW_WEB_DIR;
  if (!fs::exists(fs::path(dir) / "index.html"))
    throw IoError(dir +
                  "/index.html: viewer page not found (set GAMMA_VIEW_WEB to the "
                  "source tree's src/view/web)");
  if (!fs::exists(fs::path(dir) / "node_modules/three/build/three.module.js"))
    throw IoError(dir +
                  "/node_modules/three: three.js not installed (run scripts/install-deps.sh, "
                  "or: npm ci --prefix " +
                  dir + ")");
  return dir;
}

int serveViewer(const ViewOptions& o) {
  const ViewIndex index = indexResults(o.path);
  const std::string web = viewWebDir(o.web_dir);
  const std::string list = viewIndexJson(index);

  httplib::Server svr;
  // httplib's default also sets SO_REUSEPORT, which lets a second server bind a port that
  // is in use (and steal half its connections); only SO_REUSEADDR here.
  svr.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  });
  svr.set_file_extension_and_mimetype_mapping("js", "text/javascript");
  svr.set_file_extension_and_mimetype_mapping("glb", "model/gltf-binary");
  svr.set_file_extension_and_mimetype_mapping("json", "application/json");
  // Mount points refuse '..' segments, so nothing outside these folders is served.
  if (!svr.set_mount_point("/files", index.root) || !svr.set_mount_point("/web", web) ||
      !svr.set_mount_point("/three", web + "/node_modules/three"))
    throw IoError(index.root + ": cannot serve this folder");
  const std::string page = web + "/index.html";
  svr.Get("/", [page](const httplib::Request&, httplib::Response& res) {
    res.set_content(readTextFile(page), "text/html");  // read anew: edits show on reload
  });
  svr.Get("/api/list", [list](const httplib::Request&, httplib::Response& res) {
    res.set_content(list, "application/json");
  });
  std::atomic<int> reports{0};
  std::mutex out_mu;
  svr.Post("/api/report", [&](const httplib::Request& req, httplib::Response& res) {
    {
      std::lock_guard<std::mutex> lk(out_mu);
      std::printf("view report: %s\n", req.body.c_str());
      std::fflush(stdout);
    }
    ++reports;
    res.set_content("{}", "application/json");
    if (o.exit_after_report) svr.stop();
  });

  int port = o.port;
  if (port == 0) {
    port = svr.bind_to_any_port("127.0.0.1");
    if (port <= 0) throw IoError("gamma view: cannot bind a port on 127.0.0.1");
  } else if (!svr.bind_to_port("127.0.0.1", port)) {
    throw IoError("gamma view: port " + std::to_string(port) +
                  " on 127.0.0.1 is in use (pick another with --port, or 0 for any)");
  }
  std::printf("gamma view: %zu GLB file(s) under %s\n", index.items.size(), index.root.c_str());
  std::printf("gamma view: open http://127.0.0.1:%d/ (Ctrl-C to stop)\n", port);
  std::fflush(stdout);

  std::atomic<bool> done{false};
  std::thread timer;
  if (o.timeout_s > 0)
    timer = std::thread([&] {
      const auto end =
          std::chrono::steady_clock::now() + std::chrono::duration<double>(o.timeout_s);
      while (!done && std::chrono::steady_clock::now() < end)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (!done) {
        std::printf("gamma view: stopping after the %.0f s timeout\n", o.timeout_s);
        std::fflush(stdout);
        svr.stop();
      }
    });
  svr.listen_after_bind();
  done = true;
  if (timer.joinable()) timer.join();
  return reports;
}

}  // namespace gm
