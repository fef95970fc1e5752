#pragma once
// `gamma data inspect FILE`: counts, shapes and statistics of a prepared dataset.
#include <string>

namespace gm {

// A human-readable summary (also used by tests).
std::string inspectDataset(const std::string& path);

}  // namespace gm
