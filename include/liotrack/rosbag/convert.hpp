#pragma once
// Any Dataset (KITTI tracking/raw, the simulator) written as a ROS 1 bag that RosbagDataset
// reads back frame for frame (`liotrack convert kitti ... --out-bag F`):
//   sweep         sensor_msgs/PointCloud2   float32 x y z [intensity time ring label semantic]
//   IMU           sensor_msgs/Imu           orientation = the GNSS fix's rpy when a fix shares
//                                           the stamp (an INS, as OXTS), else "none" (cov -1)
//   GNSS          sensor_msgs/NavSatFix     diagonal covariance from position_std
//   GNSS velocity geometry_msgs/TwistStamped ENU, when the fix has one
//   ground truth  nav_msgs/Odometry         T_world_lidar, child_frame_id = the LiDAR frame
//   detections    visualization_msgs/MarkerArray, CUBE markers (ns = class, text = score)
//   extrinsic     tf2_msgs/TFMessage on /tf_static: lidar -> imu = T_lidar_imu
// Record time = header stamp = frame time + time_offset.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>

#include "liotrack/core/warnings.hpp"
#include "liotrack/io/dataset.hpp"
#include "liotrack/rosbag/bag_writer.hpp"

namespace liotrack {

struct ConvertConfig {
  std::string lidar_topic = "/points_raw";
  std::string imu_topic = "/imu_raw";
  std::string gnss_topic = "/gnss/fix";
  std::string gnss_velocity_topic = "/gnss/vel";
  std::string gt_topic = "/ground_truth/odometry";
  std::string detections_topic = "/detections";
  std::string lidar_frame = "velodyne";
  std::string imu_frame = "imu_link";
  std::string gnss_frame = "gnss_link";
  std::string world_frame = "world";
  /// s, added to every stamp. Stamps must be >= 0 after it (ROS time is unsigned); rosbag's C++
  /// tools skip a record time of exactly 0, so datasets stamped from 0 are best shifted.
  double time_offset = 0.0;
  std::size_t max_frames = 0;  ///< 0 = all
  BagWriterConfig bag;

  template <class V>
  void fields(V& v) {
    v("lidar_topic", lidar_topic, "PointCloud2 topic");
    v("imu_topic", imu_topic, "Imu topic");
    v("gnss_topic", gnss_topic, "NavSatFix topic");
    v("gnss_velocity_topic", gnss_velocity_topic, "TwistStamped ENU velocity topic");
    v("gt_topic", gt_topic, "Odometry ground-truth topic");
    v("detections_topic", detections_topic, "MarkerArray detections topic");
    v("lidar_frame", lidar_frame, "frame_id of the sweeps");
    v("imu_frame", imu_frame, "frame_id of the IMU");
    v("gnss_frame", gnss_frame, "frame_id of the GNSS antenna");
    v("world_frame", world_frame, "frame_id of the ground truth");
    v("time_offset", time_offset, "s, added to every stamp");
    v("max_frames", max_frames, "frames to convert, 0 = all");
    v("bag", bag, "compression and chunk size");
  }
  void validate() const;
};

struct ConvertStats {
  std::size_t frames = 0, points = 0, imu = 0, gnss = 0, gt = 0, detections = 0;
  std::size_t messages = 0;
  std::uintmax_t bytes = 0;  ///< size of the bag
};

/// Writes the dataset's frames (in index order) to `bag`. `progress(i, n)` is called after each
/// frame when given. Throws what Dataset::frame() throws, InputError when the bag cannot be
/// written, std::invalid_argument for a stamp that is negative after time_offset.
ConvertStats convert_to_bag(const Dataset& dataset, const std::filesystem::path& bag, const ConvertConfig& config = {},
                            const WarningSink& warnings = {},
                            const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace liotrack
