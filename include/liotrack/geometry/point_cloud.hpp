#pragma once
// The point cloud type that flows through every module: structure of arrays, positions always
// present, the other fields either empty (absent) or of the same length as `points`.

#include <cstdint>
#include <span>
#include <vector>

#include "liotrack/geometry/types.hpp"

namespace liotrack {

/// Semantic classes of simulated points (per-point ground truth); data sets without labels
/// leave `semantic` empty.
enum class Semantic : std::uint8_t {
  Unknown = 0,
  Ground = 1,
  Building = 2,
  Vegetation = 3,
  Pole = 4,          ///< poles, signs, buoys' posts
  ParkedVehicle = 5, ///< static vehicles (parked cars, moored boats)
  Vehicle = 6,       ///< cars, vans, trucks in traffic
  Pedestrian = 7,
  Cyclist = 8,
  Water = 9,
  Boat = 10,         ///< moving boats
  Structure = 11,    ///< quay walls, piers, fences
  Buoy = 12,
};

/// Instance label of a static point; dynamic objects have labels >= 1 (their object id).
inline constexpr std::int32_t kStaticLabel = 0;
/// A point outside the region the labels cover (KITTI: outside the camera image): not counted
/// by the map-cleaning metrics.
inline constexpr std::int32_t kUnlabelled = -1;

struct PointCloud {
  std::vector<Vec3> points;              ///< m, in the frame of the cloud's owner
  std::vector<float> intensity;          ///< reflectance, [0, 1] for KITTI
  std::vector<float> time;               ///< s, capture time relative to the sweep's stamp
  std::vector<std::uint16_t> ring;       ///< laser (beam) index, 0 = lowest
  std::vector<std::int32_t> label;       ///< instance: kStaticLabel, kUnlabelled or the object id
  std::vector<Semantic> semantic;        ///< semantic class

  [[nodiscard]] std::size_t size() const { return points.size(); }
  [[nodiscard]] bool empty() const { return points.empty(); }
  [[nodiscard]] bool has_intensity() const { return !intensity.empty(); }
  [[nodiscard]] bool has_time() const { return !time.empty(); }
  [[nodiscard]] bool has_ring() const { return !ring.empty(); }
  [[nodiscard]] bool has_label() const { return !label.empty(); }
  [[nodiscard]] bool has_semantic() const { return !semantic.empty(); }

  void reserve(std::size_t n);
  void clear();
  /// Throws std::logic_error when a present field's length differs from points.size().
  void check_consistent() const;
  /// The points at `indices`, with every present field. Throws std::out_of_range for an
  /// index >= size().
  [[nodiscard]] PointCloud select(std::span<const std::size_t> indices) const;
  /// Appends `other` (both must have the same fields present, or one must be empty). Throws
  /// std::logic_error otherwise, leaving *this unchanged.
  void append(const PointCloud& other);
  /// Removes the points whose position has a NaN or infinite coordinate; returns how many.
  std::size_t remove_non_finite();
};

}  // namespace liotrack
