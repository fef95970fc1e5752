#include "core/progress.h"

#include <cstdio>

namespace gm {

Progress::Progress(std::string label, int64_t total, std::string rate_unit)
    : label_(std::move(label)), unit_(std::move(rate_unit)), total_(total) {
  start_ = last_ = std::chrono::steady_clock::now();
}

double Progress::elapsedSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::update(int64_t done, double amount) {
  done_ = done;
  amount_ = amount;
  auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_).count() >= 1.0) {
    last_ = now;
    print(false);
  }
}

void Progress::finish() {
  print(true);
}

void Progress::print(bool final) {
  const double t = elapsedSeconds();
  const double rate = t > 0 ? amount_ / t : 0;
  const double eta = done_ > 0 ? t * (total_ - done_) / done_ : 0;
  std::fprintf(stderr, "%s: %lld/%lld, %.0f %s/s, %s %02d:%02d\n", label_.c_str(),
               static_cast<long long>(done_), static_cast<long long>(total_), rate, unit_.c_str(),
               final ? "took" : "ETA", static_cast<int>((final ? t : eta) / 60),
               static_cast<int>(final ? t : eta) % 60);
  std::fflush(stderr);
}

}  // namespace gm
