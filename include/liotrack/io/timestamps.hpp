#pragma once
// KITTI raw timestamps.txt: one "YYYY-MM-DD hh:mm:ss.fffffffff" a line (e.g.
// "2011-09-26 13:02:25.964389445"), the clock of the recording computer.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace liotrack {

/// A timestamp as whole seconds since 1970-01-01 00:00:00 (the stamp read as UTC) plus
/// nanoseconds, so that differences stay exact.
struct KittiTime {
  std::int64_t seconds = 0;
  std::int32_t nanoseconds = 0;  ///< [0, 1e9)

  /// Seconds since 1970 as a double (about 0.2 us resolution in 2011).
  [[nodiscard]] double to_seconds() const { return static_cast<double>(seconds) + 1e-9 * nanoseconds; }
  /// this - other in seconds, exact to the nanosecond.
  [[nodiscard]] double seconds_since(const KittiTime& other) const {
    return static_cast<double>(seconds - other.seconds) + 1e-9 * (nanoseconds - other.nanoseconds);
  }
  auto operator<=>(const KittiTime&) const = default;
};

/// Parses one stamp; std::invalid_argument describing the problem when it is malformed (any
/// number of fraction digits up to 9; a missing fraction is 0).
KittiTime parse_kitti_time(std::string_view text);

/// All stamps of a file (blank lines skipped). A malformed line, or a stamp not after the one
/// before (non-monotonic or repeated), is an InputError naming the line: frames are
/// time-ordered everywhere in liotrack, and a stamp going back means a broken recording that
/// should not be silently re-sorted.
std::vector<KittiTime> read_kitti_timestamps(const std::filesystem::path& path);

/// Seconds relative to the first stamp (empty for no stamps).
std::vector<double> relative_seconds(const std::vector<KittiTime>& stamps);

/// Formats a stamp like KITTI (9 fraction digits); inverse of parse_kitti_time().
std::string format_kitti_time(const KittiTime& t);

/// Writes one stamp a line.
void write_kitti_timestamps(const std::filesystem::path& path, const std::vector<KittiTime>& stamps);

}  // namespace liotrack
