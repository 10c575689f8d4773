#pragma once
// Voxel-grid downsampling: one point per occupied voxel (KISS-ICP's VoxelDownsample).
//
// Voxels are the half-open cells of cloud/voxel_key.hpp (key = floor(p / voxel_size)). The
// result lists voxels in the order in which the input first occupies them, so it is
// deterministic and, for VoxelSelect::First, the indices are increasing. Points with a NaN or
// infinite coordinate (or beyond the int32 key range) are skipped: they never occupy a voxel.
// Cost: O(n) expected, one hash-map look-up per point (tsl::robin_map).

#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/geometry/point_cloud.hpp"

namespace liotrack {

/// Which point represents a voxel.
enum class VoxelSelect {
  First,          ///< the first point of the voxel in input order (KISS-ICP; cheapest)
  NearestCenter,  ///< the point nearest the voxel's centre (ties: the earlier point)
  Centroid,       ///< the mean of the voxel's points (a new position; see voxel_downsample)
};

inline constexpr EnumNames<VoxelSelect, 3> kVoxelSelectNames{{
    {VoxelSelect::First, "first"},
    {VoxelSelect::NearestCenter, "nearest_center"},
    {VoxelSelect::Centroid, "centroid"},
}};

/// Indices of the points that represent each occupied voxel, in first-occupied order.
/// VoxelSelect::Centroid is not an input point: here it selects, per voxel, the point nearest
/// the voxel's centroid (ties: the earlier point). Throws std::invalid_argument unless
/// voxel_size is finite and > 0.
[[nodiscard]] std::vector<std::size_t> voxel_downsample_indices(
    std::span<const Vec3> points, double voxel_size, VoxelSelect select = VoxelSelect::First);

/// The downsampled cloud with every present field. For First and NearestCenter it is
/// cloud.select(voxel_downsample_indices(...)). For Centroid the position is the mean of the
/// voxel's points, intensity is their mean, and time, ring, label and semantic come from the
/// voxel's point nearest that mean. Throws std::invalid_argument for a bad voxel_size and
/// std::logic_error for an inconsistent cloud (PointCloud::check_consistent).
[[nodiscard]] PointCloud voxel_downsample(const PointCloud& cloud, double voxel_size,
                                          VoxelSelect select = VoxelSelect::First);

/// Same for a bare point array.
[[nodiscard]] std::vector<Vec3> voxel_downsample(std::span<const Vec3> points, double voxel_size,
                                                 VoxelSelect select = VoxelSelect::First);

}  // namespace liotrack
