#pragma once
// A progress line for long work: done/total, a rate in the caller's unit and an ETA,
// printed to stderr at most once per second (and once at the end).
#include <chrono>
#include <cstdint>
#include <string>

namespace gm {

class Progress {
 public:
  Progress(std::string label, int64_t total, std::string rate_unit);
  // `done` items finished; `amount` is the running total of the rate's unit (e.g. frames).
  void update(int64_t done, double amount);
  void finish();
  double elapsedSeconds() const;

 private:
  std::string label_, unit_;
  int64_t total_;
  int64_t done_ = 0;
  double amount_ = 0;
  std::chrono::steady_clock::time_point start_, last_;
  void print(bool final);
};

}  // namespace gm
