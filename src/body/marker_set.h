#pragma once
// Marker sets in GAMMA's JSON schema: {"markersets":[{"indices":{NAME: vertex_id,...}}]}.
// Order is the order of the file (GAMMA takes the values in key order).
#include <cstdint>
#include <string>
#include <vector>

namespace gm {

struct MarkerSet {
  std::vector<std::string> names;
  std::vector<int64_t> vertex_ids;

  int64_t size() const { return static_cast<int64_t>(names.size()); }
  // Position of `name` in the set, or -1.
  int64_t indexOf(const std::string& name) const;
  // Positions of the six foot markers RHEE, RTOE, RRSTBEEF, LHEE, LTOE, LRSTBEEF
  // (the DIMOS convention); CheckError if any is missing.
  std::vector<int64_t> footIndices() const;
};

// The six foot-marker names, in the order footIndices() returns them.
const std::vector<std::string>& footMarkerNames();

// Throws IoError naming the file and what is wrong. `max_vertices` > 0 checks ids.
MarkerSet loadMarkerSet(const std::string& path, int64_t max_vertices = 0);
void saveMarkerSet(const std::string& path, const MarkerSet& m);

}  // namespace gm
