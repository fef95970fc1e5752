#pragma once
// Minimal PNG line and box plots (libpng, a built-in 5x7 font): loss curves and similar.
#include <cstdint>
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

// A top-down (x right, y up) drawing at equal scale: navmesh outlines, paths and
// trajectories, each layer a set of polylines [x0, y0, x1, y1, ...]. Atomic write.
struct TopDownLayer {
  std::vector<std::vector<double>> polylines;
  uint8_t rgb[3] = {0, 0, 0};
  int thick = 1;
  bool closed = false;     // draw each polyline as a loop
  bool endpoints = false;  // mark the first (ring) and last (square) points
};
void writeTopDown(const std::string& path, const std::vector<TopDownLayer>& layers,
                  const std::string& title, int width = 1000);

}  // namespace gm
