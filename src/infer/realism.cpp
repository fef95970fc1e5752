#include "infer/realism.h"

#include <torch/torch.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace gm {

at::Tensor primitiveWindows(const at::Tensor& m, int64_t frames) {
  const int64_t P = m.size(0) / frames;
  return m.narrow(0, 0, P * frames).reshape({P, frames, m.size(1), 3});
}

double footSkatingRatio(const at::Tensor& feet, double floor, const ContactOptions& o) {
  const int64_t T = feet.size(0);
  if (T < 3) return 0;
  auto mid = feet.narrow(0, 1, T - 2);
  auto d = (feet.narrow(0, 2, T - 2) - feet.narrow(0, 0, T - 2)).narrow(-1, 0, 2);
  auto speed = d.norm(2, -1) * (o.fps / 2);                     // [T-2,6]
  auto contact = (mid.select(-1, 2) - floor).abs() < o.height;  // [T-2,6]
  auto any = contact.any(1);
  auto slow_contact = (contact & (speed <= o.speed)).any(1);
  const double n = any.sum().item<double>();
  if (n == 0) return 0;
  return (any & ~slow_contact).sum().item<double>() / n;
}

double meanJerk(const at::Tensor& m, double fps) {
  const int64_t T = m.size(0);
  if (T < 4) return 0;
  auto j = m.narrow(0, 3, T - 3) - 3 * m.narrow(0, 2, T - 3) + 3 * m.narrow(0, 1, T - 3) -
           m.narrow(0, 0, T - 3);
  return (j.norm(2, -1) * (fps * fps * fps)).mean().item<double>();
}

std::vector<double> windowPelvisSpeeds(const at::Tensor& params, double fps, int64_t frames) {
  const int64_t P = params.size(0) / frames;
  std::vector<double> out;
  if (P == 0 || frames < 2) return out;
  auto xy = params.narrow(0, 0, P * frames).narrow(1, 0, 2).reshape({P, frames, 2});
  auto d = (xy.select(1, frames - 1) - xy.select(1, 0)).norm(2, 1) * (fps / (frames - 1));
  auto c = d.to(at::kDouble).contiguous();
  return std::vector<double>(c.data_ptr<double>(), c.data_ptr<double>() + P);
}

double RunPersistence::share() const {
  return fast ? static_cast<double>(kept) / fast : std::nan("");
}

void countRunPersistence(const std::vector<double>& v, double run_speed, RunPersistence& p) {
  for (size_t k = 0; k + 1 < v.size(); ++k) {
    if (v[k] < run_speed) continue;
    ++p.fast;
    if (v[k + 1] >= run_speed) ++p.kept;
  }
}

Quartiles quartiles(std::vector<double> v) {
  Quartiles q;
  q.count = static_cast<int64_t>(v.size());
  if (v.empty()) return q;
  std::sort(v.begin(), v.end());
  auto at = [&](double f) {
    const double i = f * (v.size() - 1);
    const size_t a = static_cast<size_t>(i), b = std::min(a + 1, v.size() - 1);
    return v[a] + (i - a) * (v[b] - v[a]);
  };
  q.p10 = at(0.10);
  q.p90 = at(0.90);
  q.q1 = at(0.25);
  q.median = at(0.5);
  q.q3 = at(0.75);
  double s = 0;
  for (double x : v) s += x;
  q.mean = s / v.size();
  return q;
}

}  // namespace gm
