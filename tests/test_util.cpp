#include "test_util.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "body/synth_body.h"
#include "core/fs.h"

namespace fs = std::filesystem;

namespace gm::test {

namespace {

fs::path processScratch() {
  return fs::temp_directory_path() / ("gamma_test_" + std::to_string(getpid()));
}

// Every test process writes its scratch under processScratch() (100-200 MB for the trainings
// and populations); ctest runs one process per test, so a few suites filled a developer's
// disk. A process whose tests all passed removes its folder at the end; a failing one keeps
// it for inspection, as does GAMMA_KEEP_TEST_SCRATCH=1.
class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    if (std::getenv("GAMMA_KEEP_TEST_SCRATCH") || !::testing::UnitTest::GetInstance()->Passed())
      return;
    std::error_code ec;
    fs::remove_all(processScratch(), ec);
  }
};
[[maybe_unused]] ::testing::Environment* const kScratchCleanup =
    ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

}  // namespace

std::string scratchDir(const std::string& name) {
  fs::path p = processScratch() / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

const std::string& smallBodyDir() {
  static const std::string dir = [] {
    std::string d = scratchDir("small_body");
    SynthBodyOptions o;
    o.target_vertices = 800;
    writeSynthBody(d, o);
    return d;
  }();
  return dir;
}

int runCommand(const std::string& cmd, std::string* output) {
  std::string full = cmd + " 2>&1";
  FILE* p = popen(full.c_str(), "r");
  if (!p) return -1;
  std::array<char, 4096> buf;
  std::string out;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  int status = pclose(p);
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string fileSection(const std::string& path, const std::string& from, const std::string& to) {
  const std::string s = readTextFile(path);
  const size_t a = s.find(from);
  if (a == std::string::npos) return "";
  const size_t b = s.find(to, a);
  return s.substr(a, b == std::string::npos ? std::string::npos : b - a);
}

std::string numpyPython() {
  if (runCommand("/usr/bin/python3 -c 'import numpy'") == 0) return "/usr/bin/python3";
  return "";
}

GltfValidation gltfValidate(const std::string& glb) {
  GltfValidation v;
  const std::string dir = std::string(GAMMA_SOURCE_DIR) + "/tests/gltf";
  if (!std::filesystem::exists(dir + "/node_modules/gltf-validator")) {
    v.report = "gltf-validator not installed in " + dir + " (scripts/install-deps.sh)";
    return v;
  }
  std::string out;
  if (runCommand("node " + dir + "/validate.js " + glb + " 2>&1", &out) != 0) {
    v.report = "validator failed: " + out;
    return v;
  }
  v.report = out;
  const nlohmann::json j = nlohmann::json::parse(out, nullptr, false);
  if (j.is_discarded() || !j.contains("errors") || !j.contains("warnings")) {
    v.report = "validator printed no counts: " + out;
    return v;
  }
  v.errors = j["errors"].get<int>();
  v.warnings = j["warnings"].get<int>();
  v.ok = true;
  return v;
}

namespace {
void box(std::ostream& os, int& base, const std::array<float, 6>& b) {
  const float x0 = b[0], y0 = b[1], z0 = b[2], x1 = b[3], y1 = b[4], z1 = b[5];
  const float c[8][3] = {{x0, y0, z0}, {x1, y0, z0}, {x1, y1, z0}, {x0, y1, z0},
                         {x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}};
  for (const auto& v : c) os << "v " << v[0] << " " << v[1] << " " << v[2] << "\n";
  const int f[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                        {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  for (const auto& t : f)
    os << "f " << base + t[0] + 1 << " " << base + t[1] + 1 << " " << base + t[2] + 1 << "\n";
  base += 8;
}
}  // namespace

std::string roomObj(const std::string& name, float W, float H,
                    const std::vector<std::array<float, 6>>& boxes) {
  const std::string path = scratchDir("room_" + name) + "/" + name + ".obj";
  std::ofstream os(path);
  int b = 0;
  box(os, b, {0, 0, -0.1f, W, H, 0});
  box(os, b, {0, 0, 0, W, 0.1f, 2});
  box(os, b, {0, H - 0.1f, 0, W, H, 2});
  box(os, b, {0, 0, 0, 0.1f, H, 2});
  box(os, b, {W - 0.1f, 0, 0, W, H, 2});
  for (const auto& x : boxes) box(os, b, x);
  return path;
}

const std::string& defaultBodyDir() {
  static const std::string body = [] {
    const std::string dir = scratchDir("shipped_body") + "/body";
    std::string out;
    if (runCommand(std::string(GAMMA_CLI_PATH) + " body synth --out " + dir, &out) != 0)
      throw std::runtime_error("gamma body synth failed: " + out);
    return dir;
  }();
  return body;
}

std::string shippedModelsYaml() {
  const std::string& body = defaultBodyDir();
  const std::string m = std::string(GAMMA_SOURCE_DIR) + "/models/default/";
  return "body: {model_dir: " + body + "}\nmodels: {predictor_1f: " + m +
         "predictor_1f.pt, predictor_2f: " + m + "predictor_2f.pt, regressor_male: " + m +
         "regressor_male.pt, regressor_female: " + m + "regressor_female.pt, pose_prior: " + m +
         "pose_prior.pt}\n";
}

}  // namespace gm::test
