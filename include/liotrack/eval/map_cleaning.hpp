#pragma once
// Map-cleaning (dynamic point removal) metrics of ERASOR and Removert:
//   preservation rate  PR = static points kept / static points
//   rejection rate     RR = dynamic points removed / dynamic points
// from per-point instance labels of the map before cleaning (kStaticLabel, or the id >= 1 of
// the moving object the point belongs to; kUnlabelled points, outside the region the labels
// cover, are not counted) and the keep/remove decision of the cleaner.
// The voxel variant counts occupied voxels instead of points (docs/metrics.md), so that dense
// regions near the sensor do not dominate.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "liotrack/core/warnings.hpp"
#include "liotrack/geometry/point_cloud.hpp"

namespace liotrack {

struct MapCleaningResult {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::size_t static_total = 0;     ///< static points (voxels) before cleaning
  std::size_t static_kept = 0;      ///< ... of which kept
  std::size_t dynamic_total = 0;    ///< dynamic points (voxels) before cleaning
  std::size_t dynamic_removed = 0;  ///< ... of which removed
  double preservation_rate = kNaN;  ///< static_kept / static_total (NaN when no static)
  double rejection_rate = kNaN;     ///< dynamic_removed / dynamic_total (NaN when no dynamic)
  std::size_t skipped_points = 0;   ///< voxel variant: points with a non-finite position
};

/// Point-wise rates. `kept[i]` says whether point i survives cleaning. Throws
/// std::invalid_argument when the lengths differ or a label is below kUnlabelled.
[[nodiscard]] MapCleaningResult evaluate_map_cleaning(std::span<const std::int32_t> labels,
                                                      const std::vector<bool>& kept);

/// Voxel-wise rates at edge `voxel_size` (m), voxels of cloud/voxel_key.hpp. A voxel is static
/// when it holds a static point and dynamic when it holds a dynamic point (it can be both). A
/// static voxel is kept when at least one of its static points is kept; a dynamic voxel is
/// removed when none of its dynamic points is kept. `cloud` needs `label`. Points with a
/// non-finite position are skipped with one warning. Throws std::invalid_argument for a bad
/// voxel size, a missing label field or lengths that differ.
[[nodiscard]] MapCleaningResult evaluate_map_cleaning_voxels(const PointCloud& cloud,
                                                             const std::vector<bool>& kept,
                                                             double voxel_size,
                                                             const WarningSink& warnings = {});

}  // namespace liotrack
