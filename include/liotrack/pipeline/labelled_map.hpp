#pragma once
// The accumulated world-frame map of a LIO-Track run, kept apart from the odometry's local
// registration map: every sweep (de-skewed, before the online corridor filter) enters at its
// optimised pose with the per-point fields of the input (labels when the data has them), the
// capture time of each point and whether the online filter removed it. The offline corridor
// filter and the map-cleaning metrics (eval/map_cleaning.hpp) work on it.
//
// Size: a voxel grid of edge `voxel` keeps at most `max_points_per_voxel` points (the first
// ones, removed or not, so that the metrics see the points the map would have held); points
// beyond `max_range` of the sensor are not kept.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/geometry/point_cloud.hpp"
#include "liotrack/geometry/se3.hpp"

namespace liotrack {

struct LabelledMapConfig {
  bool enabled = true;
  double voxel = 0.2;              ///< m
  int max_points_per_voxel = 3;
  double max_range = 60.0;         ///< m from the sensor

  template <class V>
  void fields(V& v) {
    v("enabled", enabled, "accumulate the labelled world map (static map output, map cleaning)");
    v("voxel", voxel, "m, voxel edge of the accumulated map");
    v("max_points_per_voxel", max_points_per_voxel, "points kept per voxel");
    v("max_range", max_range, "m, farther points are not accumulated");
  }
  void validate() const;
};

class LabelledMap {
 public:
  /// Throws ConfigError for an invalid config.
  explicit LabelledMap(const LabelledMapConfig& config);
  ~LabelledMap();
  LabelledMap(const LabelledMap& other);  ///< deep copy (the copy has its own voxel counts)
  LabelledMap& operator=(const LabelledMap& other);
  LabelledMap(LabelledMap&&) noexcept;
  LabelledMap& operator=(LabelledMap&&) noexcept;

  /// Adds a sweep in the LiDAR frame at `stamp` (its points at T_world_lidar, captured at
  /// stamp + time[i]); removed_online is empty or one flag per point (1 = removed). Every sweep
  /// must have the same fields (PointCloud::append); std::logic_error otherwise.
  void insert(const PointCloud& sweep, const std::vector<std::uint8_t>& removed_online, const SE3& T_world_lidar,
              double stamp, std::size_t frame);

  /// Marks points [begin, begin + flags.size()) as removed online where flags[i] != 0 (the
  /// corridor decision of a sweep made once the map latency has passed). std::out_of_range
  /// when the range is outside the map.
  void mark_removed_online(std::size_t begin, std::span<const std::uint8_t> flags);

  /// World points with the input's fields (label, intensity, ...); `time` is left empty.
  [[nodiscard]] const PointCloud& cloud() const { return cloud_; }
  [[nodiscard]] const std::vector<double>& times() const { return times_; }        ///< s, capture times
  [[nodiscard]] const std::vector<std::uint32_t>& frames() const { return frames_; }
  [[nodiscard]] const std::vector<std::uint8_t>& removed_online() const { return removed_online_; }
  [[nodiscard]] std::size_t size() const { return cloud_.size(); }

  /// Moves the points, their capture times and online flags out (no copy of a map that may
  /// hold millions of points); the map is empty afterwards and can be filled again.
  void release(PointCloud& cloud, std::vector<double>& times, std::vector<std::uint8_t>& removed_online);

 private:
  LabelledMapConfig config_;
  PointCloud cloud_;
  std::vector<double> times_;
  std::vector<std::uint32_t> frames_;
  std::vector<std::uint8_t> removed_online_;
  struct Grid;
  std::unique_ptr<Grid> grid_;
};

}  // namespace liotrack
