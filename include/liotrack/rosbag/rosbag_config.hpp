#pragma once
// How a ROS 1 bag is read as a Dataset (rosbag_dataset.hpp). The CLI binds these fields under
// `bag.` (e.g. `--set bag.lidar_topic=/os_cloud_node/points`).
//
// Topics: a named topic must exist and have the expected type (else InputError naming the bag,
// the topic and the topics it has). An empty name picks the only topic of the type (several are
// an InputError for the LiDAR and the IMU, a warning otherwise; none means "not available"); the
// name "none" disables a stream. Ground truth is read only when gt_topic is named.

#include <string>

#include "liotrack/core/config.hpp"
#include "liotrack/geometry/types.hpp"
#include "liotrack/rosbag/point_cloud2.hpp"

namespace liotrack {

/// Which body a ground-truth pose belongs to.
enum class GtBody : std::uint8_t { Auto, Lidar, Imu };
inline constexpr EnumNames<GtBody, 3> kGtBodyNames{
    {{GtBody::Auto, "auto"}, {GtBody::Lidar, "lidar"}, {GtBody::Imu, "imu"}}};

struct RosbagConfig {
  std::string lidar_topic;          ///< sensor_msgs/PointCloud2
  std::string imu_topic;            ///< sensor_msgs/Imu
  std::string gnss_topic;           ///< sensor_msgs/NavSatFix
  std::string gnss_velocity_topic;  ///< geometry_msgs/TwistStamped, ENU velocity of the GNSS fix
  std::string gt_topic;             ///< nav_msgs/Odometry or geometry_msgs/PoseStamped; only when named
  std::string detections_topic;     ///< visualization_msgs/MarkerArray, CUBE markers in the LiDAR frame
  std::string tf_static_topic = "/tf_static";  ///< tf2_msgs/TFMessage
  /// auto: the pose of child_frame_id (Odometry) when it is the IMU's frame_id, else of the LiDAR.
  GtBody gt_body = GtBody::Auto;
  bool imu_acc_in_g = false;        ///< linear_acceleration in g (some drivers), scaled by 9.80665
  bool gnss_attitude_from_imu = true;  ///< a fix takes roll/pitch/yaw from an INS orientation in the
                                       ///< IMU message stamped within 1 ms (REP 145, ENU)
  bool use_tf_static = true;        ///< T_lidar_imu from tf_static when it connects both frames
  Vec3 t_lidar_imu = Vec3::Zero();  ///< m, IMU origin in the LiDAR frame (when tf_static has none)
  Vec3 rpy_lidar_imu = Vec3::Zero();///< rad, R_lidar_imu = Rz(yaw) Ry(pitch) Rx(roll)
  double time_offset = 0.0;         ///< s, added to every stamp read (e.g. minus the start time)
  double detection_tolerance = 0.02;///< s, a MarkerArray belongs to the sweep stamped this close
  std::size_t max_frames = 0;       ///< frames to read; 0 = all
  PointCloud2Config cloud;          ///< per-point time and range filter

  template <class V>
  void fields(V& v) {
    v("lidar_topic", lidar_topic, "sensor_msgs/PointCloud2 topic; empty: the only one");
    v("imu_topic", imu_topic, "sensor_msgs/Imu topic; empty: the only one; none: no IMU");
    v("gnss_topic", gnss_topic, "sensor_msgs/NavSatFix topic; empty: the only one; none: off");
    v("gnss_velocity_topic", gnss_velocity_topic, "geometry_msgs/TwistStamped ENU velocity; empty: the only one");
    v("gt_topic", gt_topic, "nav_msgs/Odometry or geometry_msgs/PoseStamped ground truth; read only when named");
    v("detections_topic", detections_topic, "visualization_msgs/MarkerArray 3D detections; empty: the only one");
    v("tf_static_topic", tf_static_topic, "tf2_msgs/TFMessage static transforms");
    v("gt_body", gt_body, "auto|lidar|imu, the body of the ground-truth poses", kGtBodyNames);
    v("imu_acc_in_g", imu_acc_in_g, "IMU linear acceleration is in g");
    v("gnss_attitude_from_imu", gnss_attitude_from_imu, "GNSS fixes take the INS orientation of the IMU message");
    v("use_tf_static", use_tf_static, "LiDAR-IMU extrinsic from tf_static when present");
    v("t_lidar_imu", t_lidar_imu, "m, IMU origin in the LiDAR frame (fallback)");
    v("rpy_lidar_imu", rpy_lidar_imu, "rad, roll pitch yaw of R_lidar_imu (fallback)");
    v("time_offset", time_offset, "s, added to every stamp read");
    v("detection_tolerance", detection_tolerance, "s, MarkerArray to sweep stamp matching");
    v("max_frames", max_frames, "frames to read, 0 = all");
    v("cloud", cloud, "PointCloud2 decoding");
  }
  void validate() const;
};

}  // namespace liotrack
