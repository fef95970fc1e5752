#include "core/plot.h"

#include <png.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>

#include "core/error.h"
#include "core/fs.h"

namespace gm {
namespace {

// 5x7 glyphs, one byte per row, bit 4 = leftmost pixel. Lowercase maps to uppercase.
const std::map<char, std::array<uint8_t, 7>>& font() {
  static const std::map<char, std::array<uint8_t, 7>> f = {
      {' ', {0, 0, 0, 0, 0, 0, 0}},
      {'-', {0, 0, 0, 0x1F, 0, 0, 0}},
      {'.', {0, 0, 0, 0, 0, 0x0C, 0x0C}},
      {':', {0, 0x0C, 0x0C, 0, 0x0C, 0x0C, 0}},
      {'_', {0, 0, 0, 0, 0, 0, 0x1F}},
      {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}},
      {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}},
      {'/', {0x01, 0x01, 0x02, 0x04, 0x08, 0x10, 0x10}},
      {'+', {0, 0x04, 0x04, 0x1F, 0x04, 0x04, 0}},
      {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}},
      {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
      {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}},
      {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
      {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}},
      {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
      {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}},
      {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
      {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}},
      {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
      {'A', {0x0E, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
      {'B', {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E}},
      {'C', {0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E}},
      {'D', {0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C}},
      {'E', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F}},
      {'F', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10}},
      {'G', {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F}},
      {'H', {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
      {'I', {0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}},
      {'J', {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C}},
      {'K', {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}},
      {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F}},
      {'M', {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11}},
      {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}},
      {'O', {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
      {'P', {0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10}},
      {'Q', {0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D}},
      {'R', {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11}},
      {'S', {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E}},
      {'T', {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
      {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
      {'V', {0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04}},
      {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A}},
      {'X', {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11}},
      {'Y', {0x11, 0x11, 0x11, 0x0A, 0x04, 0x04, 0x04}},
      {'Z', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F}},
  };
  return f;
}

struct Canvas {
  int w, h;
  std::vector<uint8_t> px;  // RGB
  Canvas(int w_, int h_) : w(w_), h(h_), px(w_ * h_ * 3, 255) {}
  void set(int x, int y, const uint8_t* c) {
    if (x < 0 || y < 0 || x >= w || y >= h) return;
    std::copy(c, c + 3, &px[(y * w + x) * 3]);
  }
  void line(double x0, double y0, double x1, double y1, const uint8_t* c, int thick = 1) {
    const int n = static_cast<int>(std::max(std::abs(x1 - x0), std::abs(y1 - y0))) + 1;
    for (int i = 0; i <= n; ++i) {
      const double t = static_cast<double>(i) / n;
      const int x = static_cast<int>(std::lround(x0 + t * (x1 - x0)));
      const int y = static_cast<int>(std::lround(y0 + t * (y1 - y0)));
      for (int dx = 0; dx < thick; ++dx)
        for (int dy = 0; dy < thick; ++dy) set(x + dx, y + dy, c);
    }
  }
  void text(int x, int y, const std::string& s, const uint8_t* c, int scale = 2) {
    for (char ch : s) {
      char u = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
      auto it = font().find(u);
      if (it != font().end())
        for (int r = 0; r < 7; ++r)
          for (int b = 0; b < 5; ++b)
            if (it->second[r] & (0x10 >> b))
              for (int sx = 0; sx < scale; ++sx)
                for (int sy = 0; sy < scale; ++sy) set(x + b * scale + sx, y + r * scale + sy, c);
      x += 6 * scale;
    }
  }
};

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof(b),
                std::abs(v) >= 1e4 || (std::abs(v) < 1e-2 && v != 0) ? "%.1e" : "%.3g", v);
  return b;
}

void savePng(const Canvas& cv, const std::string& path) {
  const std::string tmp = temporaryNameFor(path);
  FILE* fp = std::fopen(tmp.c_str(), "wb");
  if (!fp) throw IoError(path + ": cannot open for writing");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(fp);
    std::remove(tmp.c_str());
    throw IoError(path + ": PNG encoding failed");
  }
  png_init_io(png, fp);
  png_set_IHDR(png, info, cv.w, cv.h, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < cv.h; ++y) png_write_row(png, &cv.px[y * cv.w * 3]);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(fp);
  commitTemporary(tmp, path);
}

}  // namespace

void writeLinePlot(const std::string& path, const std::vector<PlotSeries>& series,
                   const PlotOptions& o) {
  Canvas cv(o.width, o.height);
  const int L = 90, R = o.width - 20, T = 40, B = o.height - 50;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  auto fy = [&](double y) { return o.log_y ? std::log10(y) : y; };
  for (const auto& s : series)
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (o.log_y && !(s.y[i] > 0)) continue;
      if (!std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, fy(s.y[i]));
      y1 = std::max(y1, fy(s.y[i]));
    }
  if (x0 > x1) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (x1 - x0 < 1e-12) x1 = x0 + 1;
  if (y1 - y0 < 1e-12) y1 = y0 + 1;
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad;
  y1 += pad;
  auto X = [&](double x) { return L + (x - x0) / (x1 - x0) * (R - L); };
  auto Y = [&](double y) { return B - (fy(y) - y0) / (y1 - y0) * (B - T); };
  const uint8_t black[3] = {0, 0, 0}, grey[3] = {215, 215, 215};
  for (int k = 0; k <= 4; ++k) {
    const double yv = y0 + (y1 - y0) * k / 4.0, py = B - (B - T) * k / 4.0;
    cv.line(L, py, R, py, grey);
    cv.text(4, static_cast<int>(py) - 7, num(o.log_y ? std::pow(10.0, yv) : yv), black);
    const double xv = x0 + (x1 - x0) * k / 4.0, px = L + (R - L) * k / 4.0;
    cv.line(px, T, px, B, grey);
    cv.text(static_cast<int>(px) - 12, B + 8, num(xv), black);
  }
  cv.line(L, B, R, B, black);
  cv.line(L, T, L, B, black);
  cv.text(L, 10, o.title + (o.log_y ? " (LOG SCALE)" : ""), black);
  cv.text((L + R) / 2 - 30, B + 30, o.xlabel, black);
  static const uint8_t colours[][3] = {{31, 119, 180},  {255, 127, 14},  {44, 160, 44},
                                       {214, 39, 40},   {148, 103, 189}, {140, 86, 75},
                                       {227, 119, 194}, {127, 127, 127}};
  for (size_t si = 0; si < series.size(); ++si) {
    const auto& s = series[si];
    const uint8_t* c = colours[si % 8];
    for (size_t i = 1; i < s.x.size() && i < s.y.size(); ++i) {
      if (o.log_y && (!(s.y[i] > 0) || !(s.y[i - 1] > 0))) continue;
      cv.line(X(s.x[i - 1]), Y(s.y[i - 1]), X(s.x[i]), Y(s.y[i]), c, 2);
    }
    if (s.x.size() == 1) cv.line(X(s.x[0]), Y(s.y[0]), X(s.x[0]) + 2, Y(s.y[0]), c, 3);
    const int ly = T + 6 + static_cast<int>(si) * 20;
    cv.line(R - 230, ly + 6, R - 205, ly + 6, c, 3);
    cv.text(R - 198, ly, s.name, black);
  }

  savePng(cv, path);
}

void writeBoxPlot(const std::string& path, const std::vector<BoxGroup>& groups,
                  const PlotOptions& o) {
  Canvas cv(o.width, o.height);
  const int L = 90, R = o.width - 20, T = 40, B = o.height - 70;
  double y0 = 1e300, y1 = -1e300;
  std::vector<std::vector<double>> sorted;
  for (const auto& g : groups) {
    std::vector<double> v;
    for (double x : g.values)
      if (std::isfinite(x)) v.push_back(x);
    std::sort(v.begin(), v.end());
    for (double x : v) y0 = std::min(y0, x), y1 = std::max(y1, x);
    sorted.push_back(v);
  }
  if (y0 > y1) y0 = 0, y1 = 1;
  if (y1 - y0 < 1e-12) y1 = y0 + 1;
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad;
  y1 += pad;
  auto Y = [&](double y) { return B - (y - y0) / (y1 - y0) * (B - T); };
  const uint8_t black[3] = {0, 0, 0}, grey[3] = {215, 215, 215}, blue[3] = {31, 119, 180},
                red[3] = {214, 39, 40};
  for (int k = 0; k <= 4; ++k) {
    const double yv = y0 + (y1 - y0) * k / 4.0, py = B - (B - T) * k / 4.0;
    cv.line(L, py, R, py, grey);
    cv.text(4, static_cast<int>(py) - 7, num(yv), black);
  }
  cv.line(L, B, R, B, black);
  cv.line(L, T, L, B, black);
  cv.text(L, 10, o.title, black);
  const double slot = static_cast<double>(R - L) / std::max<size_t>(1, groups.size());
  auto q = [](const std::vector<double>& v, double f) {
    if (v.empty()) return 0.0;
    const double i = f * (v.size() - 1);
    const size_t a = static_cast<size_t>(i), b = std::min(a + 1, v.size() - 1);
    return v[a] + (i - a) * (v[b] - v[a]);
  };
  for (size_t gi = 0; gi < groups.size(); ++gi) {
    const auto& v = sorted[gi];
    const double cx = L + slot * (gi + 0.5), hw = std::min(40.0, slot * 0.3);
    cv.text(static_cast<int>(cx - 3.0 * groups[gi].name.size()), B + 10, groups[gi].name, black, 1);
    if (v.empty()) continue;
    const double q1 = q(v, 0.25), md = q(v, 0.5), q3 = q(v, 0.75), iqr = q3 - q1;
    double lo = v.front(), hi = v.back();
    for (double x : v)
      if (x >= q1 - 1.5 * iqr) {
        lo = x;
        break;
      }
    for (auto it = v.rbegin(); it != v.rend(); ++it)
      if (*it <= q3 + 1.5 * iqr) {
        hi = *it;
        break;
      }
    cv.line(cx - hw, Y(q1), cx + hw, Y(q1), blue, 2);
    cv.line(cx - hw, Y(q3), cx + hw, Y(q3), blue, 2);
    cv.line(cx - hw, Y(q1), cx - hw, Y(q3), blue, 2);
    cv.line(cx + hw, Y(q1), cx + hw, Y(q3), blue, 2);
    cv.line(cx - hw, Y(md), cx + hw, Y(md), red, 2);
    cv.line(cx, Y(q3), cx, Y(hi), black);
    cv.line(cx, Y(q1), cx, Y(lo), black);
    cv.line(cx - hw / 2, Y(hi), cx + hw / 2, Y(hi), black);
    cv.line(cx - hw / 2, Y(lo), cx + hw / 2, Y(lo), black);
    cv.text(static_cast<int>(cx - 18), static_cast<int>(Y(md)) - 18, num(md), red);
  }
  cv.text((L + R) / 2 - 30, B + 40, o.xlabel, black);
  savePng(cv, path);
}

void writeTopDown(const std::string& path, const std::vector<TopDownLayer>& layers,
                  const std::string& title, int width) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& l : layers)
    for (const auto& pl : l.polylines)
      for (size_t i = 0; i + 1 < pl.size(); i += 2) {
        x0 = std::min(x0, pl[i]), x1 = std::max(x1, pl[i]);
        y0 = std::min(y0, pl[i + 1]), y1 = std::max(y1, pl[i + 1]);
      }
  if (x0 > x1) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  const double pad = 0.03 * std::max(x1 - x0, y1 - y0) + 1e-6;
  x0 -= pad, x1 += pad, y0 -= pad, y1 += pad;
  const int top = 40, margin = 10;
  const double scale = (width - 2 * margin) / (x1 - x0);
  const int height = top + margin + static_cast<int>(std::ceil((y1 - y0) * scale));
  Canvas cv(width, height);
  auto X = [&](double x) { return margin + (x - x0) * scale; };
  auto Y = [&](double y) { return height - margin - (y - y0) * scale; };
  const uint8_t black[3] = {0, 0, 0};
  cv.text(margin, 10, title, black);
  // A 1 m grid for scale.
  const uint8_t grid[3] = {235, 235, 235};
  for (double gx = std::ceil(x0); gx <= x1; gx += 1) cv.line(X(gx), Y(y0), X(gx), Y(y1), grid);
  for (double gy = std::ceil(y0); gy <= y1; gy += 1) cv.line(X(x0), Y(gy), X(x1), Y(gy), grid);
  for (const auto& l : layers)
    for (const auto& pl : l.polylines) {
      const size_t n = pl.size() / 2;
      for (size_t i = 1; i < n; ++i)
        cv.line(X(pl[2 * i - 2]), Y(pl[2 * i - 1]), X(pl[2 * i]), Y(pl[2 * i + 1]), l.rgb, l.thick);
      if (l.closed && n > 2)
        cv.line(X(pl[2 * n - 2]), Y(pl[2 * n - 1]), X(pl[0]), Y(pl[1]), l.rgb, l.thick);
      if (l.endpoints && n > 0) {
        const double sx = X(pl[0]), sy = Y(pl[1]), ex = X(pl[2 * n - 2]), ey = Y(pl[2 * n - 1]);
        for (int a = 0; a < 24; ++a) {
          const double t0 = a * M_PI / 12, t1 = (a + 1) * M_PI / 12;
          cv.line(sx + 5 * std::cos(t0), sy + 5 * std::sin(t0), sx + 5 * std::cos(t1),
                  sy + 5 * std::sin(t1), l.rgb, 2);
        }
        for (int d = -4; d <= 4; ++d) cv.line(ex - 4, ey + d, ex + 4, ey + d, l.rgb);
      }
    }
  savePng(cv, path);
}

}  // namespace gm
