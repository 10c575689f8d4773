#pragma once
// Removal of water and ground returns before the bird's-eye projection (seed 001, Sec. IV-B3:
// the frustum volume is "projected as a 2D volume"; without this step the water or road under
// an obstacle would join its cluster).
//
// Heights are measured along the inertial frame's up direction. The expected ground is the
// plane through the sensor origin lowered by sensor_height. HeightBand removes every point
// lower than ground + margin; PlaneFit first fits a plane to the points within +-band of the
// expected ground (PCA, then one trimmed refit at band / 2), accepts it when it has at least
// min_plane_points and tilts less than max_tilt from horizontal, and otherwise falls back to the
// expected plane. Points higher than max_height above the ground are removed as well (canopy,
// bridges), unless max_height <= 0.

#include <cstdint>
#include <span>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/geometry/types.hpp"

namespace liotrack {

enum class GroundMethod { None, HeightBand, PlaneFit };

inline constexpr EnumNames<GroundMethod, 3> kGroundMethodNames{{
    {GroundMethod::None, "none"},
    {GroundMethod::HeightBand, "height_band"},
    {GroundMethod::PlaneFit, "plane_fit"},
}};

struct GroundRemovalConfig {
  GroundMethod method = GroundMethod::HeightBand;
  double sensor_height = 1.5;  ///< m, LiDAR origin above the water/ground
  double margin = 0.3;         ///< m, points up to this height above the ground are removed
  double max_height = 0.0;     ///< m above the ground; higher points removed (<= 0: keep all)
  double band = 0.5;           ///< m, half-width of the plane-fit candidate band
  int min_plane_points = 20;   ///< candidate points needed to accept a fitted plane
  double max_tilt = 10.0;      ///< deg, largest accepted tilt of a fitted plane

  template <class V>
  void fields(V& v) {
    v("method", method, "none|height_band|plane_fit", kGroundMethodNames);
    v("sensor_height", sensor_height, "m, LiDAR origin above water/ground");
    v("margin", margin, "m, points up to this height above the ground are removed");
    v("max_height", max_height, "m above the ground, higher points removed (<= 0: none)");
    v("band", band, "m, half-width of the band of plane-fit candidates");
    v("min_plane_points", min_plane_points, "points needed to accept a fitted plane");
    v("max_tilt", max_tilt, "deg, largest accepted tilt of a fitted plane");
  }
  void validate() const;
};

/// A ground plane: height(p) = normal . p + offset, normal a unit vector pointing up.
struct GroundPlane {
  Vec3 normal = Vec3::UnitZ();
  double offset = 0.0;
  bool fitted = false;  ///< false: the expected plane from sensor_height
  [[nodiscard]] double height(const Vec3& p) const { return normal.dot(p) + offset; }
};

/// The ground under `points` (inertial frame) for a sensor at `sensor_position` with `up`
/// (unit) the inertial up direction.
[[nodiscard]] GroundPlane estimate_ground(std::span<const Vec3> points, const Vec3& sensor_position,
                                          const Vec3& up, const GroundRemovalConfig& config);

/// Indices (increasing) of the points kept: margin < height <= max_height (all points for
/// GroundMethod::None).
[[nodiscard]] std::vector<std::uint32_t> remove_ground(std::span<const Vec3> points,
                                                       const GroundPlane& ground,
                                                       const GroundRemovalConfig& config);

}  // namespace liotrack
