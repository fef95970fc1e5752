#include "core/fs.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace fs = std::filesystem;

namespace gm {

std::string temporaryNameFor(const std::string& path) {
  fs::path p(path);
  if (p.has_parent_path()) fs::create_directories(p.parent_path());
  return (p.parent_path() / ("." + p.filename().string() + ".tmp." + std::to_string(getpid())))
      .string();
}

void commitTemporary(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp);
    throw IoError(path + ": cannot move finished file into place: " + ec.message());
  }
}

void writeFileAtomic(const std::string& path, const std::string& content) {
  const std::string tmp = temporaryNameFor(path);
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) throw IoError(path + ": cannot open for writing");
    f.write(content.data(), static_cast<std::streamsize>(content.size()));
    if (!f) {
      fs::remove(tmp);
      throw IoError(path + ": write failed");
    }
  }
  commitTemporary(tmp, path);
}

std::string readTextFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw IoError(path + ": cannot open for reading");
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void ensureDirectory(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw IoError(dir + ": cannot create directory: " + ec.message());
}

bool fileExists(const std::string& path) {
  return fs::exists(path);
}

}  // namespace gm
