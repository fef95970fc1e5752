#pragma once
// `gamma view`: a small HTTP server on 127.0.0.1 that serves the browser viewer
// (src/view/web: one page and three.js from npm, no CDN) and a result folder's GLB and
// summary files, so populate, generate and evaluate outputs play in any browser.
// Routes: /            the page
//         /web/...     the page's scripts; /three/... the pinned three.js package
//         /files/...   files under the result root (path traversal refused)
//         /api/list    JSON: the GLBs under the root, each with its summary.json if any
//         /api/report  POST from the page once a GLB is loaded (bodies, clip length):
//                      printed on stdout; the tests' hook.
#include <string>
#include <vector>

namespace gm {

// One viewable result: a GLB and the summary.json beside it (empty when none), both
// relative to the root, '/'-separated.
struct ViewItem {
  std::string glb;
  std::string summary;
};

struct ViewIndex {
  std::string root;  // directory served under /files
  std::vector<ViewItem> items;
};

// A GLB file (its folder becomes the root) or a folder searched to `max_depth` levels for
// *.glb, sorted by path. Throws IoError naming the path when it does not exist, is neither,
// or holds no GLB.
ViewIndex indexResults(const std::string& path, int max_depth = 4);

// The list as /api/list returns it: {"root": ..., "items": [{"glb": ..., "summary": ...}]}.
std::string viewIndexJson(const ViewIndex& index);

struct ViewOptions {
  std::string path;                // result folder or GLB
  int port = 8765;                 // 0: any free port
  std::string web_dir;             // page assets; empty: the source tree's src/view/web
  double timeout_s = 0;            // stop after this long (0: run until interrupted)
  bool exit_after_report = false;  // stop once the page has posted its report (tests)
};

// The page assets directory: GAMMA_VIEW_WEB (environment) if set, else the source tree's.
// Throws IoError with the fix when the page or three.js (npm) is missing.
std::string viewWebDir(const std::string& override_dir = "");

// Serves until interrupted, the timeout or the report; prints the URL (with the bound
// port) on stdout first. Returns the number of reports received.
int serveViewer(const ViewOptions& o);

}  // namespace gm
