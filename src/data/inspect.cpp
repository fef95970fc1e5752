#include "data/inspect.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "core/error.h"
#include "core/layout.h"
#include "data/h5.h"

namespace gm {
namespace {

std::string shapeStr(const std::vector<int64_t>& s) {
  std::string o = "(";
  for (size_t i = 0; i < s.size(); ++i) o += (i ? ", " : "") + std::to_string(s[i]);
  return o + ")";
}

std::string stats(const std::vector<float>& v) {
  if (v.empty()) return "empty";
  double sum = 0, sq = 0, lo = v[0], hi = v[0];
  for (float x : v) {
    sum += x;
    sq += double(x) * x;
    lo = std::min<double>(lo, x);
    hi = std::max<double>(hi, x);
  }
  const double n = static_cast<double>(v.size()), mean = sum / n;
  char buf[160];
  std::snprintf(buf, sizeof(buf), "mean %+.4f  std %.4f  min %+.4f  max %+.4f", mean,
                std::sqrt(std::max(0.0, sq / n - mean * mean)), lo, hi);
  return buf;
}

}  // namespace

std::string inspectDataset(const std::string& path) {
  H5Reader r(path);
  if (!r.has("/primitives") || !r.has("/sources"))
    throw IoError(path + ": not a gamma primitive dataset (no /primitives or /sources)");
  std::string out = path + "\n";
  char buf[256];
  std::snprintf(buf, sizeof(buf), "  split %s, %.0f fps, %zu sources\n",
                r.attrString("/", "split").c_str(), r.attrDouble("/", "fps"),
                r.readStrings("/sources/file").size());
  out += buf;
  for (const char* g : {"/primitives", "/clips"}) {
    const std::string G = g;
    const auto n = r.shape(G + "/markers")[0];
    out += "  " + G.substr(1) + ": " + std::to_string(n) + " windows\n";
    for (const char* d : {"markers", "joints", "params", "betas", "transf_rotmat", "transf_transl",
                          "gender", "source", "frame_start"})
      out += "    " + std::string(d) + " " + shapeStr(r.shape(G + "/" + d)) + "\n";
    if (n == 0) continue;
    // Statistics over at most the first 2000 windows (enough for a summary, bounded memory).
    const int64_t m = std::min<int64_t>(n, 2000);
    out += "    markers      " + stats(r.readFloat(G + "/markers", 0, m)) + "\n";
    auto p = r.readFloat(G + "/params", 0, m);
    const int64_t F = r.shape(G + "/params")[1];
    std::vector<float> transl, pose;
    for (int64_t i = 0; i < m * F; ++i) {
      for (int k = 0; k < 3; ++k) transl.push_back(p[i * kBodyParams + k]);
      for (int k = 6; k < 69; ++k) pose.push_back(p[i * kBodyParams + k]);
    }
    out += "    transl       " + stats(transl) + "\n";
    out += "    body pose    " + stats(pose) + "\n";
    out += "    betas        " + stats(r.readFloat(G + "/betas", 0, m)) + "\n";
    auto gender = r.readInt(G + "/gender");
    std::map<int, int64_t> gc;
    for (int x : gender) gc[x]++;
    std::snprintf(buf, sizeof(buf), "    gender       male %lld, female %lld, neutral %lld\n",
                  static_cast<long long>(gc[0]), static_cast<long long>(gc[1]),
                  static_cast<long long>(gc[2]));
    out += buf;
  }
  return out;
}

}  // namespace gm
