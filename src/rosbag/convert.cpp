#include "liotrack/rosbag/convert.hpp"

#include <cmath>
#include <cstdio>
#include <optional>

#include "liotrack/rosbag/point_cloud2.hpp"
#include "liotrack/rosbag/ros_messages.hpp"

namespace liotrack {


void ConvertConfig::validate() const {
  for (const auto& [field, value] :
       {std::pair<const char*, const std::string*>{"lidar_topic", &lidar_topic}, {"imu_topic", &imu_topic},
        {"gnss_topic", &gnss_topic}, {"gnss_velocity_topic", &gnss_velocity_topic}, {"gt_topic", &gt_topic},
        {"detections_topic", &detections_topic}}) {
    require(!value->empty() && value->front() == '/', field, "must be an absolute topic name (\"/...\")");
  }
  require(!lidar_frame.empty() && !imu_frame.empty() && !gnss_frame.empty() && !world_frame.empty(), "lidar_frame",
          "frame names must not be empty");
  require(lidar_frame != imu_frame, "imu_frame", "must differ from lidar_frame");
  require(std::isfinite(time_offset), "time_offset", "must be finite (s)");
  bag.validate();
}

ConvertStats convert_to_bag(const Dataset& dataset, const std::filesystem::path& path, const ConvertConfig& config,
                            const WarningSink& warnings,
                            const std::function<void(std::size_t, std::size_t)>& progress) {
  config.validate();
  BagWriter bag(path, config.bag);
  const std::uint32_t c_lidar = bag.add_connection(config.lidar_topic, std::string(ros::kPointCloud2));
  const std::uint32_t c_imu = bag.add_connection(config.imu_topic, std::string(ros::kImu));
  const std::uint32_t c_gnss = bag.add_connection(config.gnss_topic, std::string(ros::kNavSatFix));
  const std::uint32_t c_vel = bag.add_connection(config.gnss_velocity_topic, std::string(ros::kTwistStamped));
  const std::uint32_t c_gt = bag.add_connection(config.gt_topic, std::string(ros::kOdometry));
  const std::uint32_t c_det = bag.add_connection(config.detections_topic, std::string(ros::kMarkerArray));
  const std::uint32_t c_tf = bag.add_connection("/tf_static", std::string(ros::kTfMessage), true);

  const std::int64_t offset_ns = std::llround(config.time_offset * 1e9);
  const auto ns_of = [&](double t) { return std::llround(t * 1e9) + offset_ns; };
  const auto check = [&](std::int64_t ns, const char* what) {
    if (ns < 0 || ns >= (std::int64_t{1} << 32) * 1000000000LL) {
      throw std::invalid_argument(std::string("convert_to_bag: ") + what +
                                  " stamp is outside [0, 2^32) s after time_offset (set convert.time_offset)");
    }
    return ns;
  };
  const std::size_t n = config.max_frames > 0 ? std::min(config.max_frames, dataset.size()) : dataset.size();
  ConvertStats stats;
  std::uint32_t seq = 0;
  bool tf_written = false;
  for (std::size_t i = 0; i < n; ++i) {
    const Frame f = dataset.frame(i);
    const std::int64_t stamp = check(ns_of(f.stamp), "a frame");
    if (!tf_written) {
      const std::vector<ros::Transform> tf = {
          ros::make_transform(stamp, config.lidar_frame, config.imu_frame, dataset.calibration().T_lidar_imu)};
      bag.write(c_tf, stamp, ros::encode(tf));
      tf_written = true;
    }
    PointCloud cloud = f.cloud;
    const std::size_t bad = cloud.remove_non_finite();
    if (bad > 0) warn(warnings, "convert_to_bag: frame " + std::to_string(i) + ": " + std::to_string(bad) + " NaN/inf points dropped");
    bag.write(c_lidar, stamp, encode_point_cloud2(cloud, stamp, config.lidar_frame));
    stats.points += cloud.size();
    ++stats.frames;

    for (const ImuSample& s : f.imu) {
      ros::Imu m;
      m.header = {seq++, check(ns_of(s.t), "an IMU"), config.imu_frame};
      m.angular_velocity = s.gyro;
      m.linear_acceleration = s.acc;
      for (const GnssFix& g : f.gnss) {
        if (g.rpy && std::abs(g.t - s.t) < 1e-6) {
          m.orientation = SO3::from_rpy(g.rpy->x(), g.rpy->y(), g.rpy->z()).quaternion();
          m.has_orientation = true;
        }
      }
      bag.write(c_imu, m.header.stamp_ns, ros::encode(m));
      ++stats.imu;
    }
    for (const GnssFix& g : f.gnss) {
      ros::NavSatFix m;
      m.header = {seq++, check(ns_of(g.t), "a GNSS"), config.gnss_frame};
      m.latitude = g.latitude;
      m.longitude = g.longitude;
      m.altitude = g.altitude;
      m.position_covariance = {};
      for (int k = 0; k < 3; ++k) m.position_covariance[static_cast<std::size_t>(4 * k)] = g.position_std[k] * g.position_std[k];
      m.covariance_type = 2;  // diagonal known
      bag.write(c_gnss, m.header.stamp_ns, ros::encode(m));
      if (g.velocity_enu) {
        ros::TwistStamped v;
        v.header = {seq++, m.header.stamp_ns, config.gnss_frame};
        v.linear = *g.velocity_enu;
        bag.write(c_vel, v.header.stamp_ns, ros::encode(v));
      }
      ++stats.gnss;
    }
    if (f.T_world_lidar_gt) {
      ros::Odometry m;
      m.header = {seq++, stamp, config.world_frame};
      m.child_frame_id = config.lidar_frame;
      m.pose = *f.T_world_lidar_gt;
      bag.write(c_gt, stamp, ros::encode(m));
      ++stats.gt;
    }
    if (dataset.info().has_detections) {
      std::vector<ros::Marker> markers;
      for (std::size_t k = 0; k < f.detections.size(); ++k) {
        const Object3D& o = f.detections[k];
        ros::Marker mk;
        mk.header = {0, stamp, config.lidar_frame};
        mk.ns = std::string(to_string(o.cls));
        mk.id = static_cast<std::int32_t>(k);
        mk.type = ros::Marker::Cube;
        mk.pose = o.box.pose();
        mk.scale = o.box.size;
        mk.rgba = {0.2f, 0.6f, 1.0f, 0.5f};
        char score[32];
        std::snprintf(score, sizeof(score), "%.17g", o.score);
        mk.text = score;
        markers.push_back(mk);
      }
      bag.write(c_det, stamp, ros::encode(markers));
      stats.detections += f.detections.size();
    }
    if (progress) progress(i + 1, n);
  }
  bag.close();
  stats.messages = bag.message_count();
  stats.bytes = std::filesystem::file_size(path);
  return stats;
}

}  // namespace liotrack
