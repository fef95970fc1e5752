#pragma once
// Minimal PNG line plots (libpng, a built-in 5x7 font): loss curves and similar.
#include <string>
#include <vector>

namespace gm {

struct PlotSeries {
  std::string name;
  std::vector<double> x, y;
};

struct PlotOptions {
  std::string title, xlabel;
  bool log_y = false;  // plot log10(y) (values <= 0 are skipped)
  int width = 900, height = 560;
};

// Writes the plot atomically; IoError if the file cannot be written.
void writeLinePlot(const std::string& path, const std::vector<PlotSeries>& series,
                   const PlotOptions& opts);

}  // namespace gm
