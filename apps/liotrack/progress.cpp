#include "progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace liotrack::cli {

Progress::Progress(std::string label, std::size_t total, bool force)
    : label_(std::move(label)), total_(total), tty_(isatty(STDERR_FILENO) != 0) {
  enabled_ = tty_ || force;
}

Progress::~Progress() { finish(); }

void Progress::update(std::size_t done) {
  std::lock_guard lock(mutex_);
  if (done < done_) return;  // a late report from another thread
  done_ = done;
  if (!enabled_) return;
  const double t = clock_.elapsed();
  // In a terminal redraw 10 times a second; in a log (forced) print every 5 s.
  const double period = tty_ ? 0.1 : 5.0;
  if (done < total_ && last_draw_ >= 0.0 && t - last_draw_ < period) return;
  last_draw_ = t;
  const double rate = t > 0.0 ? static_cast<double>(done) / t : 0.0;
  const double eta = rate > 0.0 ? static_cast<double>(total_ - std::min(done, total_)) / rate : 0.0;
  std::fprintf(stderr, "%s%s: %zu/%zu frames  %.1f frames/s  ETA %.0f s%s", tty_ ? "\r\033[K" : "",
               label_.c_str(), done, total_, rate, eta, tty_ ? "" : "\n");
  std::fflush(stderr);
}

void Progress::finish() {
  std::lock_guard lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (enabled_ && tty_ && last_draw_ >= 0.0) std::fprintf(stderr, "\n");
}

}  // namespace liotrack::cli
