#include "core/config.h"

#include <cstdlib>
#include <filesystem>

#include "core/error.h"

namespace fs = std::filesystem;

namespace gm {

std::string resolveConfigPath(const std::string& value, const std::string& config_file,
                              const std::string& key) {
  for (const std::string var : {"${GAMMA_DATA}", "$GAMMA_DATA"}) {
    if (value.rfind(var, 0) == 0) {
      const char* env = std::getenv("GAMMA_DATA");
      if (!env || !*env)
        throw ConfigError(config_file + ": key '" + key + "': path '" + value +
                          "' uses GAMMA_DATA, but that environment variable is not set");
      std::string rest = value.substr(var.size());
      while (!rest.empty() && rest[0] == '/') rest.erase(0, 1);
      return (fs::path(env) / rest).lexically_normal().string();
    }
  }
  fs::path p(value);
  if (p.is_absolute()) return p.lexically_normal().string();
  fs::path base = fs::path(config_file).parent_path();
  return (base / p).lexically_normal().string();
}

}  // namespace gm
