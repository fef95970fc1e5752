#pragma once
// Minimal PNG line and box plots (libpng, a built-in 5x7 font): loss curves and similar.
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

struct BoxGroup {
  std::string name;
  std::vector<double> values;
};

// Box plot: boxes at the quartiles, the median drawn and printed, whiskers at the
// furthest values within 1.5 IQR (as matplotlib). Atomic write.
void writeBoxPlot(const std::string& path, const std::vector<BoxGroup>& groups,
                  const PlotOptions& opts);

}  // namespace gm
