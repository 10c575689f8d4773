#pragma once
// Resource use of the running process, for the report's memory line.

#include <cstddef>
#include <optional>

namespace liotrack::report {

/// Peak resident set size of this process so far (bytes), from getrusage (ru_maxrss);
/// nullopt where the platform does not report it.
[[nodiscard]] std::optional<std::size_t> peak_memory_bytes();

}  // namespace liotrack::report
