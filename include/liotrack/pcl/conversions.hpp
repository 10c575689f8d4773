#pragma once
// Conversions between liotrack::PointCloud and pcl::PointCloud (the only liotrack header that
// includes PCL; the target liotrack::pcl exists only when PCL is found).
//
// PCL stores float coordinates: to_pcl rounds every coordinate to float (relative error
// 6e-8); from_pcl widens exactly. Index i of one cloud is index i of the other (NaN or inf
// points are kept; is_dense is set to whether every point is finite). The PCL cloud is
// unorganised (height 1). Only positions and intensity cross: time, ring, label and semantic
// have no place in PointXYZI and are dropped.

#include <span>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "liotrack/geometry/point_cloud.hpp"

namespace liotrack {

/// x, y, z and intensity (0 when the cloud has no intensity).
[[nodiscard]] pcl::PointCloud<pcl::PointXYZI> to_pcl(const PointCloud& cloud);

/// x, y, z only.
[[nodiscard]] pcl::PointCloud<pcl::PointXYZ> to_pcl_xyz(const PointCloud& cloud);
[[nodiscard]] pcl::PointCloud<pcl::PointXYZ> to_pcl_xyz(std::span<const Vec3> points);

/// Positions and intensity (present, as PCL always has it).
[[nodiscard]] PointCloud from_pcl(const pcl::PointCloud<pcl::PointXYZI>& cloud);
/// Positions only.
[[nodiscard]] PointCloud from_pcl(const pcl::PointCloud<pcl::PointXYZ>& cloud);

}  // namespace liotrack
