#pragma once
// Wall-clock timing of pipeline stages (seconds as double, like every time in liotrack).

#include <chrono>

namespace liotrack {

class Stopwatch {
 public:
  Stopwatch() : start_(Clock::now()) {}
  void restart() { start_ = Clock::now(); }
  /// Seconds since construction or the last restart().
  [[nodiscard]] double elapsed() const {
    return std::chrono::duration<double>(Clock::now() - start_).count();
  }
  /// Seconds since the last call (or construction), and restart.
  double lap() {
    const auto now = Clock::now();
    const double dt = std::chrono::duration<double>(now - start_).count();
    start_ = now;
    return dt;
  }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_;
};

}  // namespace liotrack
