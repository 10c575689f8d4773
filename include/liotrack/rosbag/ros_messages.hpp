#pragma once
// The ROS 1 messages liotrack reads and writes besides PointCloud2 (point_cloud2.hpp), as plain
// structs with their serialisation (the layouts of the .msg files; covariances are written as
// zeros unless stated). Decoders throw std::invalid_argument when a message is cut short.
//   sensor_msgs/Imu, sensor_msgs/NavSatFix, nav_msgs/Odometry, nav_msgs/Path,
//   geometry_msgs/PoseStamped, geometry_msgs/TwistStamped, visualization_msgs/MarkerArray,
//   tf2_msgs/TFMessage

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "liotrack/geometry/se3.hpp"

namespace liotrack::ros {

inline constexpr std::string_view kPointCloud2 = "sensor_msgs/PointCloud2";
inline constexpr std::string_view kImu = "sensor_msgs/Imu";
inline constexpr std::string_view kNavSatFix = "sensor_msgs/NavSatFix";
inline constexpr std::string_view kOdometry = "nav_msgs/Odometry";
inline constexpr std::string_view kPath = "nav_msgs/Path";
inline constexpr std::string_view kPoseStamped = "geometry_msgs/PoseStamped";
inline constexpr std::string_view kTwistStamped = "geometry_msgs/TwistStamped";
inline constexpr std::string_view kMarkerArray = "visualization_msgs/MarkerArray";
inline constexpr std::string_view kTfMessage = "tf2_msgs/TFMessage";

/// md5 sum and full definition of a type above (for BagWriter::add_connection); throws
/// std::invalid_argument for another type.
std::string_view md5sum(std::string_view type);
std::string_view definition(std::string_view type);

struct Header {
  std::uint32_t seq = 0;
  std::int64_t stamp_ns = 0;  ///< ns since 1970
  std::string frame_id;
};

struct Imu {
  Header header;
  Quat orientation = Quat::Identity();
  bool has_orientation = false;  ///< false: orientation_covariance[0] = -1 (REP 145 "no estimate")
  Vec3 angular_velocity = Vec3::Zero();     ///< rad/s
  Vec3 linear_acceleration = Vec3::Zero();  ///< m/s^2 (some drivers: g)
};

struct NavSatFix {
  Header header;
  int status = 0;                 ///< -1 no fix, 0 fix, 1 SBAS, 2 GBAS
  std::uint16_t service = 1;
  double latitude = 0.0, longitude = 0.0, altitude = 0.0;  ///< deg, deg, m
  std::array<double, 9> position_covariance{};             ///< m^2, ENU, row-major
  std::uint8_t covariance_type = 0;  ///< 0 unknown, 1 approximated, 2 diagonal known, 3 known
};

/// nav_msgs/Odometry (and, with an empty child_frame_id and zero twist, geometry_msgs/PoseStamped).
struct Odometry {
  Header header;
  std::string child_frame_id;
  SE3 pose;                           ///< T_frame_child
  Vec3 linear = Vec3::Zero();         ///< m/s, in the child frame
  Vec3 angular = Vec3::Zero();        ///< rad/s, in the child frame
};

struct TwistStamped {
  Header header;
  Vec3 linear = Vec3::Zero();
  Vec3 angular = Vec3::Zero();
};

struct Marker {
  enum Type : std::int32_t { Arrow = 0, Cube = 1, Sphere = 2, LineList = 5, TextViewFacing = 9 };
  enum Action : std::int32_t { Add = 0, Delete = 2, DeleteAll = 3 };
  Header header;
  std::string ns;
  std::int32_t id = 0;
  std::int32_t type = Cube;
  std::int32_t action = Add;
  SE3 pose;
  Vec3 scale = Vec3::Ones();
  std::array<float, 4> rgba{1.0f, 1.0f, 1.0f, 1.0f};
  double lifetime = 0.0;              ///< s, 0 = forever
  std::vector<Vec3> points;
  std::string text;
};

struct Transform {
  Header header;                      ///< frame_id: the parent
  std::string child_frame_id;
  SE3 T_parent_child;
};

/// A transform built field by field (GCC 12 warns about brace-initialised strings here).
Transform make_transform(std::int64_t stamp_ns, const std::string& parent, const std::string& child,
                         const SE3& T_parent_child);

std::vector<std::uint8_t> encode(const Imu& m);
std::vector<std::uint8_t> encode(const NavSatFix& m);
std::vector<std::uint8_t> encode(const Odometry& m);
std::vector<std::uint8_t> encode_pose_stamped(const Header& h, const SE3& pose);
std::vector<std::uint8_t> encode_path(const Header& h, const std::vector<std::pair<Header, SE3>>& poses);
std::vector<std::uint8_t> encode(const TwistStamped& m);
std::vector<std::uint8_t> encode(const std::vector<Marker>& marker_array);
std::vector<std::uint8_t> encode(const std::vector<Transform>& tf_message);

Header decode_header(std::span<const std::uint8_t> message);  ///< the leading Header of a message
Imu decode_imu(std::span<const std::uint8_t> message);
NavSatFix decode_nav_sat_fix(std::span<const std::uint8_t> message);
Odometry decode_odometry(std::span<const std::uint8_t> message);
Odometry decode_pose_stamped(std::span<const std::uint8_t> message);
TwistStamped decode_twist_stamped(std::span<const std::uint8_t> message);
std::vector<Marker> decode_marker_array(std::span<const std::uint8_t> message);
std::vector<Transform> decode_tf_message(std::span<const std::uint8_t> message);

}  // namespace liotrack::ros
