#pragma once
// Shared helpers for the tests: a scratch directory and a small synthetic body.
#include <array>
#include <string>
#include <vector>

namespace gm::test {

// A fresh directory under the system temp dir, unique per test.
std::string scratchDir(const std::string& name);
// A folder holding the synthetic body (about 800 vertices) and its markers,
// generated once per test process.
const std::string& smallBodyDir();
// The text of `path` from the first `from` up to (not including) the first `to` after it;
// "" when `from` is missing (e.g. one key's value in a summary.json with sorted keys).
std::string fileSection(const std::string& path, const std::string& from, const std::string& to);
// Runs a shell command; returns its exit status and captures stdout+stderr.
int runCommand(const std::string& cmd, std::string* output = nullptr);
// Path of Debian's python3 with numpy, or "" when it is not installed.
std::string numpyPython();
// The Khronos glTF validator's verdict on a GLB (tests/gltf/validate.js, pinned in
// tests/gltf/package-lock.json; scripts/install-deps.sh installs it). ok is false, with the
// reason in `report`, when node or the validator is missing or the run failed.
struct GltfValidation {
  bool ok = false;
  int errors = -1, warnings = -1;
  std::string report;  // the validator's JSON line (codes and counts), or why there is none
};
GltfValidation gltfValidate(const std::string& glb);

// A W x H room (floor slab, 2 m walls 0.1 m thick) as an OBJ under a scratch dir, with
// extra closed boxes {x0, y0, z0, x1, y1, z1}.
std::string roomObj(const std::string& name, float W, float H,
                    const std::vector<std::array<float, 6>>& boxes = {});
// The default synthetic body (`gamma body synth`, written once per process).
const std::string& defaultBodyDir();
// That body and the shipped models (models/default) as the body: and models: lines of a
// config.
std::string shippedModelsYaml();

}  // namespace gm::test
