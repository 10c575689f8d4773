#pragma once
// A one-line progress display for long runs: frames done, frames/s, ETA. Shown when stderr is
// a terminal (or when forced by --verbose); silent in pipes otherwise.

#include <cstddef>
#include <mutex>
#include <string>

#include "liotrack/core/stopwatch.hpp"

namespace liotrack::cli {

class Progress {
 public:
  Progress(std::string label, std::size_t total, bool force);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  /// Reports `done` items finished; redraws at most 10 times a second. Thread-safe.
  void update(std::size_t done);
  /// Ends the line (called by the destructor).
  void finish();

 private:
  std::string label_;
  std::size_t total_;
  bool enabled_;
  bool tty_;
  bool finished_ = false;
  Stopwatch clock_;
  double last_draw_ = -1.0;
  std::size_t done_ = 0;
  std::mutex mutex_;
};

}  // namespace liotrack::cli
