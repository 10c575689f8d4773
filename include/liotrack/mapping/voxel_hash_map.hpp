#pragma once
// The local map of the odometry: an incremental voxel hash map in the manner of iVox
// (Faster-LIO) and KISS-ICP. Hashed voxels of edge `voxel_size` keep at most
// `max_points_per_voxel` points each (the first ones to arrive, at least `min_point_distance`
// apart); k-nearest queries visit the 3x3x3 voxels around the query; voxels farther than
// `max_distance` from the sensor are dropped, so memory is bounded by the volume of a ball of
// that radius whatever the run length.
//
// Points are stored in single precision (world coordinates; 1 mm resolution up to 8 km from
// the origin). The hash table lives in the .cpp (pimpl).

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/geometry/point_cloud.hpp"

namespace liotrack {

struct VoxelHashMapConfig {
  double voxel_size = 1.0;          ///< m, edge of a voxel
  int max_points_per_voxel = 20;    ///< points kept per voxel
  double min_point_distance = 0.0;  ///< m, a new point this close to a kept one is not added
  double max_distance = 100.0;      ///< m, voxels farther than this from the sensor are dropped

  template <class V>
  void fields(V& v) {
    v("voxel_size", voxel_size, "m, edge of a map voxel");
    v("max_points_per_voxel", max_points_per_voxel, "points kept per voxel");
    v("min_point_distance", min_point_distance, "m, minimum spacing of the points of a voxel");
    v("max_distance", max_distance, "m, voxels farther than this from the sensor are dropped");
  }
  void validate() const;
};

/// One result of a nearest-neighbour query.
struct MapNeighbor {
  Vec3 point = Vec3::Zero();  ///< m, world frame
  double distance2 = 0.0;     ///< m^2, squared distance to the query
};

class VoxelHashMap {
 public:
  explicit VoxelHashMap(const VoxelHashMapConfig& config = {});
  ~VoxelHashMap();
  VoxelHashMap(VoxelHashMap&&) noexcept;
  VoxelHashMap& operator=(VoxelHashMap&&) noexcept;
  VoxelHashMap(const VoxelHashMap&) = delete;
  VoxelHashMap& operator=(const VoxelHashMap&) = delete;

  /// Adds world-frame points; points that find their voxel full (or a kept point closer than
  /// min_point_distance) are not added. Non-finite points are ignored.
  void insert(std::span<const Vec3> points_world);
  /// Removes every voxel whose centre is farther than max_distance from `origin`.
  void remove_far(const Vec3& origin);
  /// insert() then remove_far(): the per-sweep map update.
  void update(std::span<const Vec3> points_world, const Vec3& origin);
  void clear();

  /// Up to min(k, out.size()) nearest map points to `query` within `max_range` (m), sorted by
  /// increasing distance; returns how many were written to `out`. The search covers the
  /// 3x3x3 voxels around the query, so it equals a brute-force search whenever
  /// max_range <= voxel_size. Safe to call concurrently.
  std::size_t knn(const Vec3& query, std::size_t k, double max_range,
                  std::span<MapNeighbor> out) const;

  [[nodiscard]] std::size_t num_voxels() const;
  [[nodiscard]] std::size_t num_points() const;
  [[nodiscard]] bool empty() const { return num_points() == 0; }
  /// Bytes held by the map's storage (hash table and point slots), for memory checks.
  [[nodiscard]] std::size_t memory_bytes() const;
  /// Every map point, world frame.
  [[nodiscard]] std::vector<Vec3> points() const;
  [[nodiscard]] PointCloud point_cloud() const;
  [[nodiscard]] const VoxelHashMapConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace liotrack
