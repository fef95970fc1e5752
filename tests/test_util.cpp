#include "test_util.h"

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>

#include "body/synth_body.h"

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

int freePort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof(a);
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0)
    return 29400 + ::getpid() % 500;
  const int port = ntohs(a.sin_port);
  ::close(fd);
  return port;
}

std::string numpyPython() {
  if (runCommand("/usr/bin/python3 -c 'import numpy'") == 0) return "/usr/bin/python3";
  return "";
}

}  // namespace gm::test
