#include "body/marker_set.h"

#include <nlohmann/json.hpp>
#include <set>

#include "core/error.h"
#include "core/fs.h"

namespace gm {

const std::vector<std::string>& footMarkerNames() {
  static const std::vector<std::string> names = {"RHEE", "RTOE", "RRSTBEEF",
                                                 "LHEE", "LTOE", "LRSTBEEF"};
  return names;
}

int64_t MarkerSet::indexOf(const std::string& name) const {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int64_t>(i);
  return -1;
}

std::vector<int64_t> MarkerSet::footIndices() const {
  std::vector<int64_t> out;
  for (const auto& n : footMarkerNames()) {
    int64_t i = indexOf(n);
    GAMMA_CHECK(i >= 0, "marker set has no foot marker '", n, "'");
    out.push_back(i);
  }
  return out;
}

MarkerSet loadMarkerSet(const std::string& path, int64_t max_vertices) {
  nlohmann::ordered_json j;
  try {
    j = nlohmann::ordered_json::parse(readTextFile(path));
  } catch (const nlohmann::json::exception& e) {
    throw IoError(path + ": invalid JSON: " + e.what());
  }
  if (!j.is_object() || !j.contains("markersets") || !j["markersets"].is_array() ||
      j["markersets"].empty())
    throw IoError(path + ": expected {\"markersets\": [{\"indices\": {NAME: vertex_id}}]}");
  const auto& first = j["markersets"][0];
  if (!first.is_object() || !first.contains("indices") || !first["indices"].is_object())
    throw IoError(path + ": markersets[0] has no \"indices\" object");
  MarkerSet m;
  std::set<int64_t> seen;
  for (const auto& [name, v] : first["indices"].items()) {
    if (!v.is_number_integer())
      throw IoError(path + ": marker '" + name + "': expected an integer vertex id");
    int64_t id = v.get<int64_t>();
    if (id < 0 || (max_vertices > 0 && id >= max_vertices))
      throw IoError(path + ": marker '" + name + "': vertex id " + std::to_string(id) +
                    " outside [0, " + std::to_string(max_vertices) + ")");
    if (!seen.insert(id).second)
      throw IoError(path + ": marker '" + name + "': vertex id " + std::to_string(id) +
                    " is used twice");
    m.names.push_back(name);
    m.vertex_ids.push_back(id);
  }
  if (m.names.empty()) throw IoError(path + ": the marker set is empty");
  return m;
}

void saveMarkerSet(const std::string& path, const MarkerSet& m) {
  nlohmann::ordered_json idx = nlohmann::ordered_json::object();
  for (size_t i = 0; i < m.names.size(); ++i) idx[m.names[i]] = m.vertex_ids[i];
  nlohmann::ordered_json j;
  j["markersets"] = nlohmann::ordered_json::array();
  nlohmann::ordered_json set;
  set["distance_from_skin"] = 0.0095;
  set["indices"] = idx;
  set["marker_radius"] = 0.0095;
  set["type"] = "body";
  j["markersets"].push_back(set);
  writeFileAtomic(path, j.dump(2) + "\n");
}

}  // namespace gm
