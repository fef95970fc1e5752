#include "core/obj.h"

#include <cstdio>
#include <string>

#include "core/fs.h"

namespace gm {

void writeObj(const std::string& path, const std::vector<ObjObject>& objects) {
  std::string out = "# written by gamma\n";
  char buf[128];
  int64_t offset = 1;  // OBJ indices are 1-based and global
  for (const auto& o : objects) {
    out += "o " + o.name + "\n";
    const int64_t n = static_cast<int64_t>(o.vertices.size() / 3);
    for (int64_t i = 0; i < n; ++i) {
      std::snprintf(buf, sizeof(buf), "v %.5f %.5f %.5f\n", o.vertices[3 * i],
                    o.vertices[3 * i + 1], o.vertices[3 * i + 2]);
      out += buf;
    }
    if (o.points) {
      for (int64_t i = 0; i < n; ++i) out += "p " + std::to_string(offset + i) + "\n";
    }
    for (const auto& f : o.faces) {
      std::snprintf(buf, sizeof(buf), "f %lld %lld %lld\n", static_cast<long long>(f[0] + offset),
                    static_cast<long long>(f[1] + offset), static_cast<long long>(f[2] + offset));
      out += buf;
    }
    offset += n;
  }
  writeFileAtomic(path, out);
}

}  // namespace gm
