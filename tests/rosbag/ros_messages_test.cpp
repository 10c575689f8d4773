// Message codecs: sizes against the .msg layouts (hand-counted bytes) and round trips.

#include <gtest/gtest.h>

#include "liotrack/rosbag/ros_messages.hpp"

namespace liotrack::ros {
namespace {

const std::int64_t kStamp = 1'317'000'000'123'456'789LL;

// Header: seq 4 + stamp 8 + frame_id (4 + n).
std::size_t header_size(const std::string& frame) { return 16 + frame.size(); }

TEST(RosMessages, ImuLayoutAndRoundTrip) {
  Imu m;
  m.header = {7, kStamp, "imu_link"};
  m.orientation = Quat(Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()));
  m.has_orientation = true;
  m.angular_velocity = {0.1, -0.2, 0.3};
  m.linear_acceleration = {1.5, -9.8, 0.25};
  const auto b = encode(m);
  // quaternion 32 + 3 covariances 3*72 + 2 vectors 48.
  EXPECT_EQ(b.size(), header_size("imu_link") + 32 + 216 + 48);
  const Imu r = decode_imu(b);
  EXPECT_EQ(r.header.seq, 7u);
  EXPECT_EQ(r.header.stamp_ns, kStamp);
  EXPECT_EQ(r.header.frame_id, "imu_link");
  EXPECT_TRUE(r.has_orientation);
  EXPECT_NEAR((r.orientation.coeffs() - m.orientation.coeffs()).norm(), 0.0, 1e-15);
  EXPECT_EQ(r.angular_velocity, m.angular_velocity);
  EXPECT_EQ(r.linear_acceleration, m.linear_acceleration);
  m.has_orientation = false;  // written as covariance[0] = -1 (REP 145)
  EXPECT_FALSE(decode_imu(encode(m)).has_orientation);
  auto cut = b;
  cut.resize(b.size() - 1);
  EXPECT_THROW(decode_imu(cut), std::invalid_argument);
}

TEST(RosMessages, NavSatFixLayoutAndRoundTrip) {
  NavSatFix m;
  m.header = {1, kStamp, "gps"};
  m.status = -1;
  m.service = 5;
  m.latitude = 49.011;
  m.longitude = 8.4233;
  m.altitude = 112.5;
  m.position_covariance = {0.25, 0, 0, 0, 0.36, 0, 0, 0, 1};
  m.covariance_type = 2;
  const auto b = encode(m);
  EXPECT_EQ(b.size(), header_size("gps") + 1 + 2 + 24 + 72 + 1);
  const NavSatFix r = decode_nav_sat_fix(b);
  EXPECT_EQ(r.status, -1);
  EXPECT_EQ(r.service, 5);
  EXPECT_EQ(r.latitude, m.latitude);
  EXPECT_EQ(r.longitude, m.longitude);
  EXPECT_EQ(r.altitude, m.altitude);
  EXPECT_EQ(r.position_covariance, m.position_covariance);
  EXPECT_EQ(r.covariance_type, 2);
}

TEST(RosMessages, OdometryPosePathTwistLayouts) {
  Odometry m;
  m.header = {0, kStamp, "odom"};
  m.child_frame_id = "base_link";
  m.pose = SE3(SO3::from_rpy(0.1, -0.2, 2.5), Vec3(1, 2, 3));
  m.linear = {4, 5, 6};
  m.angular = {-1, 0, 1};
  const auto b = encode(m);
  // child (4 + 9) + pose 56 + covariance 288 + twist 48 + covariance 288.
  EXPECT_EQ(b.size(), header_size("odom") + 13 + 56 + 288 + 48 + 288);
  const Odometry r = decode_odometry(b);
  EXPECT_EQ(r.child_frame_id, "base_link");
  EXPECT_EQ(r.pose.translation(), m.pose.translation());
  EXPECT_NEAR((r.pose.so3().quaternion().coeffs() - m.pose.so3().quaternion().coeffs()).norm(), 0.0, 1e-15);
  EXPECT_EQ(r.linear, m.linear);
  EXPECT_EQ(r.angular, m.angular);

  const auto ps = encode_pose_stamped(m.header, m.pose);
  EXPECT_EQ(ps.size(), header_size("odom") + 56);
  EXPECT_EQ(decode_pose_stamped(ps).pose.translation(), m.pose.translation());

  const auto path = encode_path(m.header, {{m.header, m.pose}, {m.header, SE3()}});
  EXPECT_EQ(path.size(), header_size("odom") + 4 + 2 * (header_size("odom") + 56));

  TwistStamped t;
  t.header = m.header;
  t.linear = {0.5, -0.5, 0.1};
  const auto tb = encode(t);
  EXPECT_EQ(tb.size(), header_size("odom") + 48);
  EXPECT_EQ(decode_twist_stamped(tb).linear, t.linear);
}

TEST(RosMessages, MarkerArrayAndTfRoundTrip) {
  Marker a;
  a.header = {0, kStamp, "world"};
  a.ns = "Car";
  a.id = 42;
  a.type = Marker::Cube;
  a.pose = SE3::from_xyz_yaw(Vec3(10, -2, 0.8), 0.7);
  a.scale = {4.2, 1.8, 1.6};
  a.rgba = {0.1f, 0.2f, 0.3f, 0.4f};
  a.lifetime = 0.25;
  a.text = "0.75";
  Marker b = a;
  b.type = Marker::Arrow;
  b.ns = "velocity";
  b.points = {Vec3(1, 2, 3), Vec3(4, 5, 6)};
  const auto bytes = encode(std::vector<Marker>{a, b});
  // Marker without points/text: header + ns + id/type/action 12 + pose 56 + scale 24 + colour 16
  // + lifetime 8 + frame_locked 1 + points 4 + colors 4 + text 4 + mesh 4 + flag 1.
  const std::size_t fixed = header_size("world") + 12 + 56 + 24 + 16 + 8 + 1 + 4 + 4 + 4 + 4 + 1;
  EXPECT_EQ(bytes.size(), 4 + (fixed + 4 + 3 + 4) + (fixed + 4 + 8 + 4 + 48));
  const auto r = decode_marker_array(bytes);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].ns, "Car");
  EXPECT_EQ(r[0].id, 42);
  EXPECT_EQ(r[0].type, Marker::Cube);
  EXPECT_EQ(r[0].scale, a.scale);
  EXPECT_EQ(r[0].rgba, a.rgba);
  EXPECT_DOUBLE_EQ(r[0].lifetime, 0.25);
  EXPECT_EQ(r[0].text, "0.75");
  EXPECT_NEAR(r[0].pose.so3().yaw(), 0.7, 1e-12);
  EXPECT_EQ(r[1].points, b.points);

  Transform t;
  t.header = {0, kStamp, "base_link"};
  t.child_frame_id = "velodyne";
  t.T_parent_child = SE3(SO3::rot_z(0.5), Vec3(1, 0, 1.5));
  const auto tb = encode(std::vector<Transform>{t, t});
  EXPECT_EQ(tb.size(), 4 + 2 * (header_size("base_link") + 4 + 8 + 56));
  const auto tr = decode_tf_message(tb);
  ASSERT_EQ(tr.size(), 2u);
  EXPECT_EQ(tr[1].child_frame_id, "velodyne");
  EXPECT_EQ(tr[1].T_parent_child.translation(), t.T_parent_child.translation());
  auto cut = tb;
  cut.resize(40);
  EXPECT_THROW(decode_tf_message(cut), std::invalid_argument);
}

TEST(RosMessages, DefinitionsKnownForEveryWrittenType) {
  for (const auto type : {kPointCloud2, kImu, kNavSatFix, kOdometry, kPath, kPoseStamped, kTwistStamped, kMarkerArray,
                          kTfMessage}) {
    EXPECT_EQ(md5sum(type).size(), 32u) << type;
    EXPECT_FALSE(definition(type).empty()) << type;
  }
  // As printed by Debian's genpy: sensor_msgs.msg.PointCloud2._md5sum.
  EXPECT_EQ(md5sum(kPointCloud2), "1158d486dd51d683ce2f1be655c3c181");
  EXPECT_THROW((void)md5sum("std_msgs/Nothing"), std::invalid_argument);
}

}  // namespace
}  // namespace liotrack::ros
