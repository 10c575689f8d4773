#pragma once
// Progress of long runs without printing: a component reports (items done, items total) through
// a ProgressSink the caller supplies (the CLI draws a progress line). A null sink is ignored.
// Components that work in parallel may call it from several threads at once.

#include <cstddef>
#include <functional>

namespace liotrack {

using ProgressSink = std::function<void(std::size_t done, std::size_t total)>;

inline void report_progress(const ProgressSink& sink, std::size_t done, std::size_t total) {
  if (sink) sink(done, total);
}

}  // namespace liotrack
