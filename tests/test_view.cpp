// `gamma view`: the result index, the HTTP routes, and the page itself driven by headless
// Chromium on a populate output (bodies and clip length through the page's report hook,
// a screenshot that is not blank).
#include <gtest/gtest.h>
#include <httplib.h>
#include <png.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <thread>

#include "core/error.h"
#include "core/fs.h"
#include "scene/populate.h"
#include "scene/scene_config.h"
#include "test_util.h"
#include "view/viewer.h"

namespace gm {
namespace {

namespace fs = std::filesystem;

void touch(const std::string& path, const std::string& text = "x") {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path) << text;
}

TEST(View, IndexListsEveryGlbWithTheSummaryBesideIt) {
  const std::string d = test::scratchDir("view_index");
  touch(d + "/scene_aware/scene.glb");
  touch(d + "/scene_aware/summary.json", "{}");
  touch(d + "/before/scene.glb");
  touch(d + "/seq_0001.glb");
  touch(d + "/table.csv");
  const ViewIndex idx = indexResults(d);
  ASSERT_EQ(idx.items.size(), 3u);
  EXPECT_EQ(idx.items[0].glb, "before/scene.glb");
  EXPECT_EQ(idx.items[0].summary, "");
  EXPECT_EQ(idx.items[1].glb, "scene_aware/scene.glb");
  EXPECT_EQ(idx.items[1].summary, "scene_aware/summary.json");
  EXPECT_EQ(idx.items[2].glb, "seq_0001.glb");
  const auto j = nlohmann::json::parse(viewIndexJson(idx));
  EXPECT_EQ(j["items"].size(), 3u);
  EXPECT_EQ(j["items"][1]["summary"], "scene_aware/summary.json");

  const ViewIndex one = indexResults(d + "/scene_aware/scene.glb");
  EXPECT_EQ(one.root, fs::absolute(d + "/scene_aware").string());
  ASSERT_EQ(one.items.size(), 1u);
  EXPECT_EQ(one.items[0].summary, "summary.json");
}

TEST(View, BadPathsNameThePath) {
  const std::string d = test::scratchDir("view_bad");
  touch(d + "/only.csv");
  try {
    indexResults(d + "/missing");
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(d + "/missing"), std::string::npos) << e.what();
  }
  EXPECT_THROW(indexResults(d + "/only.csv"), IoError);
  try {
    indexResults(d);
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("no .glb"), std::string::npos) << e.what();
  }
}

// Starts `gamma view` in the background (port 0, bounded by --timeout) and returns its port.
int startViewer(const std::string& path, const std::string& log, const std::string& extra) {
  const std::string cmd = std::string("(") + GAMMA_CLI_PATH + " view '" + path + "' --port 0 " +
                          extra + " > '" + log + "' 2>&1 &)";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  const std::regex re("http://127\\.0\\.0\\.1:([0-9]+)/");
  for (int i = 0; i < 200; ++i) {
    std::smatch m;
    const std::string text = fileExists(log) ? readTextFile(log) : "";
    if (std::regex_search(text, m, re)) return std::stoi(m[1]);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ADD_FAILURE() << "gamma view printed no URL: " << (fileExists(log) ? readTextFile(log) : "");
  return -1;
}

TEST(View, ServesThePageTheListTheFilesAndThreeButNothingOutside) {
  const std::string d = test::scratchDir("view_http");
  touch(d + "/res/a/scene.glb", "glTF-bytes");
  touch(d + "/res/a/summary.json", "{\"reached\": 1}");
  touch(d + "/secret.txt", "not served");
  const int port = startViewer(d + "/res", d + "/log.txt", "--timeout 20");
  ASSERT_GT(port, 0);
  httplib::Client cli("127.0.0.1", port);
  auto list = cli.Get("/api/list");
  ASSERT_TRUE(list);
  EXPECT_EQ(list->status, 200);
  const auto j = nlohmann::json::parse(list->body);
  ASSERT_EQ(j["items"].size(), 1u);
  EXPECT_EQ(j["items"][0]["glb"], "a/scene.glb");
  auto glb = cli.Get("/files/a/scene.glb");
  ASSERT_TRUE(glb);
  EXPECT_EQ(glb->body, "glTF-bytes");
  EXPECT_EQ(glb->get_header_value("Content-Type"), "model/gltf-binary");
  auto page = cli.Get("/");
  ASSERT_TRUE(page);
  EXPECT_NE(page->body.find("importmap"), std::string::npos);
  auto three = cli.Get("/three/build/three.module.js");
  ASSERT_TRUE(three);
  EXPECT_EQ(three->status, 200);
  EXPECT_EQ(three->get_header_value("Content-Type"), "text/javascript");
  auto outside = cli.Get("/files/../secret.txt");
  ASSERT_TRUE(outside);
  EXPECT_NE(outside->status, 200);
  EXPECT_EQ(outside->body.find("not served"), std::string::npos);
  auto rep = cli.Post("/api/report", "{\"bodies\": 3}", "application/json");
  ASSERT_TRUE(rep);
  EXPECT_EQ(rep->status, 200);
  // The server logs the report after answering: wait for the line (up to 10 s).
  const std::string want = "view report: {\"bodies\": 3}";
  for (int i = 0; i < 200 && readTextFile(d + "/log.txt").find(want) == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_NE(readTextFile(d + "/log.txt").find(want), std::string::npos);
}

TEST(View, TakenPortIsAClearError) {
  const std::string d = test::scratchDir("view_port");
  touch(d + "/a.glb");
  const int port = startViewer(d, d + "/log1.txt", "--timeout 20");
  ASSERT_GT(port, 0);
  std::string out;
  const int rc = test::runCommand(std::string(GAMMA_CLI_PATH) + " view " + d + " --port " +
                                      std::to_string(port) + " --timeout 5",
                                  &out);
  EXPECT_NE(rc, 0);
  EXPECT_NE(out.find("port " + std::to_string(port)), std::string::npos) << out;
  EXPECT_NE(out.find("in use"), std::string::npos) << out;
}

// Fraction of pixels that differ from the top-left pixel, and the number of distinct colours.
void pngStats(const std::string& path, double* differing, int* colours) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_file(&img, path.c_str())) << path;
  img.format = PNG_FORMAT_RGB;
  std::vector<unsigned char> px(PNG_IMAGE_SIZE(img));
  ASSERT_TRUE(png_image_finish_read(&img, nullptr, px.data(), 0, nullptr)) << path;
  std::set<int> cs;
  size_t diff = 0;
  const size_t n = img.width * img.height;
  for (size_t i = 0; i < n; ++i) {
    const unsigned char* p = &px[3 * i];
    cs.insert(p[0] << 16 | p[1] << 8 | p[2]);
    diff += std::abs(p[0] - px[0]) + std::abs(p[1] - px[1]) + std::abs(p[2] - px[2]) > 24;
  }
  *differing = static_cast<double>(diff) / n;
  *colours = static_cast<int>(cs.size());
}

TEST(View, HeadlessChromiumPlaysAPopulation) {
  std::string chromium;
  for (const char* c : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (fileExists(c)) chromium = c;
  ASSERT_FALSE(chromium.empty()) << "chromium not installed (scripts/install-deps.sh installs it)";

  // Two bodies walk for 3 s in a 6 x 4 m room: scene.glb, summary.json with paths and goals.
  const std::string d = test::scratchDir("view_chromium");
  const std::string obj = test::roomObj("view_room", 6, 4);
  std::ofstream(d + "/p.yaml") << test::shippedModelsYaml() << "policy: " << GAMMA_SOURCE_DIR
                               << "/models/default/policy.pt\n"
                               << "scene: {mesh: " << obj << "}\nnum_bodies: 2\n"
                               << "starts: [[1, 1], [5, 3]]\ngoals: [[5, 1], [1, 3]]\n"
                               << "max_seconds: 3\noutput_dir: out\n"
                               << "write: {npz: false, details: false}\n";
  const PopulateResult pop = runPopulate(loadPopulateConfig(d + "/p.yaml"), true);
  const auto summary = nlohmann::json::parse(readTextFile(pop.summary_json));
  ASSERT_EQ(summary["bodies"].size(), 2u);
  ASSERT_TRUE(summary["bodies"][0].contains("path"));
  const double seconds = summary["bodies"][0]["seconds"].get<double>();

  const std::string out_dir = fs::path(pop.summary_json).parent_path().string();
  const int port = startViewer(out_dir, d + "/view.log", "--timeout 120 --exit-after-report");
  ASSERT_GT(port, 0);
  const std::string shot = d + "/shot.png";
  std::string out;
  const int rc = test::runCommand(
      "timeout 100 " + chromium +
          " --headless=new --no-sandbox --disable-dev-shm-usage --no-first-run "
          "--use-angle=swiftshader --enable-unsafe-swiftshader --hide-scrollbars "
          "--user-data-dir=" +
          d +
          "/profile --window-size=800,500 "
          "--virtual-time-budget=60000 --screenshot=" +
          shot + " 'http://127.0.0.1:" + std::to_string(port) + "/?t=1.5&paused=1'",
      &out);
  EXPECT_EQ(rc, 0) << out;
  std::string log;
  for (int i = 0; i < 100; ++i) {  // the server exits after the report
    log = readTextFile(d + "/view.log");
    if (log.find("view report: ") != std::string::npos) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  const size_t at = log.find("view report: ");
  ASSERT_NE(at, std::string::npos) << "the page reported nothing:\n" << log << "\n" << out;
  const auto rep = nlohmann::json::parse(log.substr(at + 13, log.find('\n', at) - at - 13));
  ASSERT_FALSE(rep.contains("error")) << rep.dump();
  EXPECT_EQ(rep["file"], "scene.glb");
  EXPECT_EQ(rep["bodies"], 2);
  EXPECT_EQ(rep["animations"], 2);
  // Clip length: the last frame's time, (frames - 1) / 40 s.
  EXPECT_NEAR(rep["duration"].get<double>(), seconds - 1.0 / 40, 1e-3);
  EXPECT_EQ(rep["overlay_paths"], 2);
  EXPECT_EQ(rep["overlay_goals"], 2);

  double differing = 0;
  int colours = 0;
  pngStats(shot, &differing, &colours);
  EXPECT_GT(differing, 0.05) << "screenshot nearly uniform";
  EXPECT_GT(colours, 64) << "screenshot has almost no shading";
}

}  // namespace
}  // namespace gm
