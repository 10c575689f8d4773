#pragma once
// Results as a ROS 1 bag that RViz or Foxglove Studio opens next to the input bag. The
// pipelines call it once a frame; close() (or the destructor) finishes the file.
//
// Frames (tf tree; docs/rosbag.md):
//   world --(static, T_world_odom)--> odom --(/tf, per pose)--> base --(static, T_base_lidar)--> lidar
// `lidar` should be the input bag's LiDAR frame_id (RosbagDataset::lidar_frame_id()) so that
// the input sweeps display in place; `base` is the body of the odometry (the IMU when the
// pipeline is LiDAR-inertial).
// Topics (RosbagOutputConfig): nav_msgs/Odometry and nav_msgs/Path (frame odom), the de-skewed
// sweep (PointCloud2, frame lidar), the cleaned map (PointCloud2, frame world), tracks as a
// visualization_msgs/MarkerArray (a DELETEALL, then per track a CUBE, an ARROW for the velocity
// and a TEXT with the id), /tf and /tf_static.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "liotrack/geometry/point_cloud.hpp"
#include "liotrack/geometry/se3.hpp"
#include "liotrack/io/object.hpp"
#include "liotrack/rosbag/bag_writer.hpp"

namespace liotrack {

struct RosbagOutputConfig {
  std::string odometry_topic = "/liotrack/odometry";
  std::string path_topic = "/liotrack/path";
  std::string sweep_topic = "/liotrack/deskewed";
  std::string map_topic = "/liotrack/map";
  std::string tracks_topic = "/liotrack/tracks";
  std::string world_frame = "world";
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  std::string lidar_frame = "lidar";
  double path_period = 1.0;  ///< s, the Path (every pose so far) is written at most this often and at close
  BagWriterConfig bag;       ///< compression, chunk size

  template <class V>
  void fields(V& v) {
    v("odometry_topic", odometry_topic, "nav_msgs/Odometry topic");
    v("path_topic", path_topic, "nav_msgs/Path topic");
    v("sweep_topic", sweep_topic, "de-skewed sweep (PointCloud2) topic");
    v("map_topic", map_topic, "cleaned map (PointCloud2) topic");
    v("tracks_topic", tracks_topic, "tracks (MarkerArray) topic");
    v("world_frame", world_frame, "frame_id of the world");
    v("odom_frame", odom_frame, "frame_id of the odometry origin");
    v("base_frame", base_frame, "frame_id of the body");
    v("lidar_frame", lidar_frame, "frame_id of the LiDAR (use the input bag's)");
    v("path_period", path_period, "s, period of the Path messages");
    v("bag", bag, "compression and chunk size");
  }
  void validate() const;
};

class RosbagOutput {
 public:
  /// Creates the bag. T_base_lidar: the LiDAR in the body frame (T_imu_lidar =
  /// calibration.T_lidar_imu.inverse() for an IMU body; identity for LiDAR-only).
  RosbagOutput(const std::filesystem::path& path, const RosbagOutputConfig& config = {},
               const SE3& T_base_lidar = SE3(), const SE3& T_world_odom = SE3());
  ~RosbagOutput();

  /// Odometry at time t (s): the pose of the LiDAR in odom and, when known, the LiDAR's velocity
  /// in odom (m/s). Writes Odometry (pose and twist of `base`), /tf odom->base, and the Path
  /// when due. Stamps must increase (std::invalid_argument otherwise).
  void write_pose(double t, const SE3& T_odom_lidar, const std::optional<Vec3>& velocity_odom = std::nullopt);
  /// The de-skewed sweep in the LiDAR frame.
  void write_sweep(double t, const PointCloud& cloud_lidar);
  /// The cleaned (static) map in the world frame.
  void write_map(double t, const PointCloud& map_world);
  /// Tracks with boxes and velocities in `frame_id` (empty: the world frame).
  void write_tracks(double t, const std::vector<Object3D>& tracks, const std::string& frame_id = {});

  /// Writes the final Path and the index. Throws InputError on an I/O error.
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace liotrack
