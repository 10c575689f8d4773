#include "liotrack/report/process_stats.hpp"

#include <sys/resource.h>

namespace liotrack::report {

std::optional<std::size_t> peak_memory_bytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0 || usage.ru_maxrss <= 0) return std::nullopt;
  // Linux reports ru_maxrss in KiB (getrusage(2)).
  return static_cast<std::size_t>(usage.ru_maxrss) * 1024;
}

}  // namespace liotrack::report
