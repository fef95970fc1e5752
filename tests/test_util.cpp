#include "test_util.h"

#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>

#include "body/synth_body.h"
#include "core/fs.h"

namespace fs = std::filesystem;

namespace gm::test {

std::string scratchDir(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("gamma_test_" + std::to_string(getpid())) / name;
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

}  // namespace gm::test
