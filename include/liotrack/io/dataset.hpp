#pragma once
// The interface through which every pipeline reads data: recorded data sets (KITTI tracking,
// KITTI raw, ROS bags) and the simulator's output alike.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "liotrack/geometry/point_cloud.hpp"
#include "liotrack/io/calibration.hpp"
#include "liotrack/io/object.hpp"
#include "liotrack/io/sensor_data.hpp"

namespace liotrack {

/// Everything known at one LiDAR sweep.
struct Frame {
  std::size_t index = 0;
  double stamp = 0.0;                     ///< s, the sweep's reference time
  PointCloud cloud;                       ///< LiDAR frame; cloud.time relative to `stamp`
  std::vector<ImuSample> imu;             ///< samples with previous stamp < t <= stamp
  std::vector<GnssFix> gnss;              ///< fixes with previous stamp < t <= stamp
  std::vector<Object3D> detections;       ///< 3D detections, LiDAR frame, id = -1
  std::vector<Detection2D> detections_2d; ///< camera detections of this frame's image
  std::optional<SE3> T_world_lidar_gt;    ///< ground-truth pose, when known
  std::vector<Object3D> objects_gt;       ///< labelled objects, LiDAR frame, with ids
};

/// What a data set provides, so that a pipeline can choose its mode (e.g. LiDAR-only).
struct DatasetInfo {
  std::string name;
  std::size_t num_frames = 0;
  double lidar_rate = 10.0;     ///< Hz, nominal
  bool has_lidar = true;
  bool has_imu = false;
  bool has_gnss = false;
  bool has_detections = false;
  bool has_detections_2d = false;
  bool has_gt_poses = false;
  bool has_gt_objects = false;
  bool has_point_labels = false;
};

class Dataset {
 public:
  virtual ~Dataset() = default;
  [[nodiscard]] virtual const DatasetInfo& info() const = 0;
  [[nodiscard]] virtual const Calibration& calibration() const = 0;
  /// Reads frame i (0 <= i < info().num_frames). Frames are time-ordered by index.
  /// Throws InputError naming the file that cannot be read.
  [[nodiscard]] virtual Frame frame(std::size_t i) const = 0;
  [[nodiscard]] std::size_t size() const { return info().num_frames; }
};

}  // namespace liotrack
