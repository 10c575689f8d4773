#include "liotrack/rosbag/rosbag_output.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "liotrack/rosbag/point_cloud2.hpp"
#include "liotrack/rosbag/ros_messages.hpp"

namespace liotrack {

void RosbagOutputConfig::validate() const {
  for (const auto& [field, value] :
       {std::pair<const char*, const std::string*>{"odometry_topic", &odometry_topic}, {"path_topic", &path_topic},
        {"sweep_topic", &sweep_topic}, {"map_topic", &map_topic}, {"tracks_topic", &tracks_topic}}) {
    require(!value->empty() && value->front() == '/', field, "must be an absolute topic name (\"/...\")");
  }
  for (const auto& [field, value] :
       {std::pair<const char*, const std::string*>{"world_frame", &world_frame}, {"odom_frame", &odom_frame},
        {"base_frame", &base_frame}, {"lidar_frame", &lidar_frame}}) {
    require(!value->empty(), field, "must not be empty");
  }
  require(base_frame != odom_frame && base_frame != lidar_frame && odom_frame != world_frame, "base_frame",
          "world, odom, base and lidar frames must differ");
  require(std::isfinite(path_period) && path_period >= 0.0, "path_period", "must be finite and >= 0 (s)");
  bag.validate();
}

namespace {

// A colour per track id (golden-angle hue), so that a track keeps its colour across frames.
std::array<float, 4> track_colour(int id) {
  const double h = std::fmod(std::abs(id) * 137.508, 360.0) / 60.0;
  const double x = 1.0 - std::abs(std::fmod(h, 2.0) - 1.0);
  std::array<double, 3> rgb{};
  switch (static_cast<int>(h)) {
    case 0: rgb = {1, x, 0}; break;
    case 1: rgb = {x, 1, 0}; break;
    case 2: rgb = {0, 1, x}; break;
    case 3: rgb = {0, x, 1}; break;
    case 4: rgb = {x, 0, 1}; break;
    default: rgb = {1, 0, x}; break;
  }
  return {static_cast<float>(rgb[0]), static_cast<float>(rgb[1]), static_cast<float>(rgb[2]), 0.6f};
}

}  // namespace

struct RosbagOutput::Impl {
  RosbagOutputConfig config;
  SE3 T_base_lidar, T_world_odom;
  BagWriter bag;
  std::uint32_t c_odom, c_path, c_sweep, c_map, c_tracks, c_tf, c_tf_static;
  bool static_written = false;
  double last_pose_t = -1.0;
  double last_path_t = -1e300;
  std::vector<std::pair<ros::Header, SE3>> path;
  std::uint32_t seq = 0;

  Impl(const std::filesystem::path& p, const RosbagOutputConfig& c, const SE3& T_bl, const SE3& T_wo)
      : config((c.validate(), c)), T_base_lidar(T_bl), T_world_odom(T_wo), bag(p, c.bag) {
    c_odom = bag.add_connection(config.odometry_topic, std::string(ros::kOdometry));
    c_path = bag.add_connection(config.path_topic, std::string(ros::kPath));
    c_sweep = bag.add_connection(config.sweep_topic, std::string(ros::kPointCloud2));
    c_map = bag.add_connection(config.map_topic, std::string(ros::kPointCloud2));
    c_tracks = bag.add_connection(config.tracks_topic, std::string(ros::kMarkerArray));
    c_tf = bag.add_connection("/tf", std::string(ros::kTfMessage));
    c_tf_static = bag.add_connection("/tf_static", std::string(ros::kTfMessage), true);
  }

  ros::Header header(double t, const std::string& frame) { return {seq++, to_ros_ns(t), frame}; }

  void write_static(double t) {
    if (static_written) return;
    static_written = true;
    const std::int64_t ns = to_ros_ns(t);
    const std::vector<ros::Transform> tfs = {
        ros::make_transform(ns, config.world_frame, config.odom_frame, T_world_odom),
        ros::make_transform(ns, config.base_frame, config.lidar_frame, T_base_lidar),
    };
    bag.write(c_tf_static, ns, ros::encode(tfs));
  }

  void write_path(double t) {
    bag.write(c_path, to_ros_ns(t), ros::encode_path(header(t, config.odom_frame), path));
    last_path_t = t;
  }
};

RosbagOutput::RosbagOutput(const std::filesystem::path& path, const RosbagOutputConfig& config, const SE3& T_base_lidar,
                           const SE3& T_world_odom)
    : impl_(std::make_unique<Impl>(path, config, T_base_lidar, T_world_odom)) {}

RosbagOutput::~RosbagOutput() {
  try {
    close();
  } catch (...) {  // documented: call close() to see errors
  }
}

void RosbagOutput::write_pose(double t, const SE3& T_odom_lidar, const std::optional<Vec3>& velocity_odom) {
  Impl& m = *impl_;
  if (!(t > m.last_pose_t)) {
    throw std::invalid_argument("RosbagOutput::write_pose: stamps must increase (" + std::to_string(t) + " after " +
                                std::to_string(m.last_pose_t) + ")");
  }
  m.write_static(t);
  m.last_pose_t = t;
  const std::int64_t ns = to_ros_ns(t);
  const SE3 T_odom_base = T_odom_lidar * m.T_base_lidar.inverse();
  ros::Odometry odom;
  odom.header = m.header(t, m.config.odom_frame);
  odom.child_frame_id = m.config.base_frame;
  odom.pose = T_odom_base;
  if (velocity_odom) {
    // nav_msgs/Odometry: the twist is in the child frame. The base moves with the LiDAR: a
    // rigid body, so v_base = v_lidar (the rotation-rate term is unknown here and dropped).
    odom.linear = T_odom_base.so3().inverse() * *velocity_odom;
  }
  m.bag.write(m.c_odom, ns, ros::encode(odom));
  const std::vector<ros::Transform> tf = {ros::make_transform(ns, m.config.odom_frame, m.config.base_frame, T_odom_base)};
  m.bag.write(m.c_tf, ns, ros::encode(tf));
  m.path.emplace_back(ros::Header{0, ns, m.config.odom_frame}, T_odom_base);
  if (t - m.last_path_t >= m.config.path_period) m.write_path(t);
}

void RosbagOutput::write_sweep(double t, const PointCloud& cloud_lidar) {
  Impl& m = *impl_;
  m.write_static(t);
  m.bag.write(m.c_sweep, to_ros_ns(t), encode_point_cloud2(cloud_lidar, to_ros_ns(t), m.config.lidar_frame));
}

void RosbagOutput::write_map(double t, const PointCloud& map_world) {
  Impl& m = *impl_;
  m.write_static(t);
  m.bag.write(m.c_map, to_ros_ns(t), encode_point_cloud2(map_world, to_ros_ns(t), m.config.world_frame));
}

void RosbagOutput::write_tracks(double t, const std::vector<Object3D>& tracks, const std::string& frame_id) {
  Impl& m = *impl_;
  m.write_static(t);
  const std::string frame = frame_id.empty() ? m.config.world_frame : frame_id;
  const std::int64_t ns = to_ros_ns(t);
  std::vector<ros::Marker> markers;
  ros::Marker clear;
  clear.header = {0, ns, frame};
  clear.action = ros::Marker::DeleteAll;
  markers.push_back(clear);
  for (const Object3D& o : tracks) {
    const auto colour = track_colour(o.id);
    ros::Marker box;
    box.header = {0, ns, frame};
    box.ns = std::string(to_string(o.cls));
    box.id = o.id;
    box.type = ros::Marker::Cube;
    box.pose = o.box.pose();
    box.scale = o.box.size;
    box.rgba = colour;
    char score[32];
    std::snprintf(score, sizeof(score), "%.17g", o.score);
    box.text = score;  // CUBE markers ignore text; it carries the score (read back as the detection score)
    markers.push_back(box);

    ros::Marker arrow;
    arrow.header = {0, ns, frame};
    arrow.ns = "velocity";
    arrow.id = o.id;
    arrow.type = ros::Marker::Arrow;
    arrow.points = {o.box.center, o.box.center + o.velocity};  // 1 s of motion
    arrow.scale = Vec3(0.15, 0.3, 0.3);                        // shaft and head diameter, head length
    arrow.rgba = {colour[0], colour[1], colour[2], 1.0f};
    markers.push_back(arrow);

    ros::Marker text;
    text.header = {0, ns, frame};
    text.ns = "id";
    text.id = o.id;
    text.type = ros::Marker::TextViewFacing;
    text.pose = SE3::from_translation(o.box.center + Vec3(0, 0, 0.5 * o.box.height() + 0.5));
    text.scale = Vec3(0, 0, 0.8);  // text height
    text.text = std::to_string(o.id);
    markers.push_back(text);
  }
  m.bag.write(m.c_tracks, ns, ros::encode(markers));
}

void RosbagOutput::close() {
  Impl& m = *impl_;
  if (!m.path.empty() && m.last_path_t != m.last_pose_t) m.write_path(m.last_pose_t);
  m.bag.close();
}

}  // namespace liotrack
