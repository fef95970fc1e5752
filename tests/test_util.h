#pragma once
// Shared helpers for the tests: a scratch directory and a small synthetic body.
#include <string>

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

}  // namespace gm::test
