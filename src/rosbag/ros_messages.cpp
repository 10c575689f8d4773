#include "liotrack/rosbag/ros_messages.hpp"

#include <cmath>
#include <stdexcept>

#include "bytes.hpp"
#include "message_definitions.hpp"

namespace liotrack {

namespace rosbag_detail {

const MessageDefinition& message_definition(std::string_view type) {
  for (const auto& d : message_definitions()) {
    if (d.type == type) return d;
  }
  throw std::invalid_argument("no message definition for type '" + std::string(type) + "'");
}

}  // namespace rosbag_detail

namespace ros {

using rosbag_detail::ByteReader;
using rosbag_detail::ByteWriter;

std::string_view md5sum(std::string_view type) { return rosbag_detail::message_definition(type).md5sum; }
std::string_view definition(std::string_view type) { return rosbag_detail::message_definition(type).definition; }

namespace {

// --- writing (field order of the .msg files) ---

void put_header(ByteWriter& w, const Header& h) {
  w.u32(h.seq);
  w.time_ns(h.stamp_ns);
  w.string(h.frame_id);
}
void put_vec3(ByteWriter& w, const Vec3& v) {
  w.f64(v.x());
  w.f64(v.y());
  w.f64(v.z());
}
void put_quat(ByteWriter& w, const Quat& q) {
  w.f64(q.x());
  w.f64(q.y());
  w.f64(q.z());
  w.f64(q.w());
}
void put_pose(ByteWriter& w, const SE3& T) {  // geometry_msgs/Pose
  put_vec3(w, T.translation());
  put_quat(w, T.so3().quaternion());
}
void put_zeros(ByteWriter& w, int n) {
  for (int i = 0; i < n; ++i) w.f64(0.0);
}
// duration: int32 sec, int32 nsec.
void put_duration(ByteWriter& w, double s) {
  const auto ns = static_cast<std::int64_t>(std::llround(s * 1e9));
  auto sec = static_cast<std::int32_t>(ns / 1000000000LL);
  auto nsec = static_cast<std::int32_t>(ns % 1000000000LL);
  if (nsec < 0) {
    nsec += 1000000000;
    --sec;
  }
  w.i32(sec);
  w.i32(nsec);
}

// --- reading ---

Header get_header(ByteReader& r) {
  Header h;
  h.seq = r.u32("header.seq");
  h.stamp_ns = r.time_ns("header.stamp");
  h.frame_id = std::string(r.string("header.frame_id"));
  return h;
}
Vec3 get_vec3(ByteReader& r, const char* what) {
  const double x = r.f64(what);
  const double y = r.f64(what);
  const double z = r.f64(what);
  return {x, y, z};
}
Quat get_quat(ByteReader& r, const char* what) {
  const double x = r.f64(what);
  const double y = r.f64(what);
  const double z = r.f64(what);
  const double w = r.f64(what);
  return Quat(w, x, y, z);
}
// A quaternion that cannot be normalised (all zeros, as some drivers send) is the identity.
SE3 make_pose(const Vec3& t, const Quat& q) {
  const double n = q.norm();
  if (!(n > 1e-9) || !std::isfinite(n)) return SE3(SO3(), t);
  return SE3(SO3(q), t);
}
SE3 get_pose(ByteReader& r, const char* what) {
  const Vec3 t = get_vec3(r, what);
  const Quat q = get_quat(r, what);
  return make_pose(t, q);
}

template <class F>
auto decoding(const char* type, F&& f) {
  try {
    return f();
  } catch (const rosbag_detail::Overrun& e) {
    throw std::invalid_argument(std::string(type) + " cut short: " + e.what());
  }
}

}  // namespace

std::vector<std::uint8_t> encode(const Imu& m) {
  ByteWriter w;
  put_header(w, m.header);
  put_quat(w, m.has_orientation ? m.orientation : Quat(0, 0, 0, 0));
  w.f64(m.has_orientation ? 0.0 : -1.0);
  put_zeros(w, 8);
  put_vec3(w, m.angular_velocity);
  put_zeros(w, 9);
  put_vec3(w, m.linear_acceleration);
  put_zeros(w, 9);
  return w.take();
}

std::vector<std::uint8_t> encode(const NavSatFix& m) {
  ByteWriter w;
  put_header(w, m.header);
  w.put(static_cast<std::int8_t>(m.status));
  w.put(m.service);
  w.f64(m.latitude);
  w.f64(m.longitude);
  w.f64(m.altitude);
  for (const double c : m.position_covariance) w.f64(c);
  w.u8(m.covariance_type);
  return w.take();
}

std::vector<std::uint8_t> encode(const Odometry& m) {
  ByteWriter w;
  put_header(w, m.header);
  w.string(m.child_frame_id);
  put_pose(w, m.pose);
  put_zeros(w, 36);
  put_vec3(w, m.linear);
  put_vec3(w, m.angular);
  put_zeros(w, 36);
  return w.take();
}

std::vector<std::uint8_t> encode_pose_stamped(const Header& h, const SE3& pose) {
  ByteWriter w;
  put_header(w, h);
  put_pose(w, pose);
  return w.take();
}

std::vector<std::uint8_t> encode_path(const Header& h, const std::vector<std::pair<Header, SE3>>& poses) {
  ByteWriter w;
  put_header(w, h);
  w.u32(static_cast<std::uint32_t>(poses.size()));
  for (const auto& [ph, pose] : poses) {
    put_header(w, ph);
    put_pose(w, pose);
  }
  return w.take();
}

std::vector<std::uint8_t> encode(const TwistStamped& m) {
  ByteWriter w;
  put_header(w, m.header);
  put_vec3(w, m.linear);
  put_vec3(w, m.angular);
  return w.take();
}

std::vector<std::uint8_t> encode(const std::vector<Marker>& markers) {
  ByteWriter w;
  w.u32(static_cast<std::uint32_t>(markers.size()));
  for (const Marker& m : markers) {
    put_header(w, m.header);
    w.string(m.ns);
    w.i32(m.id);
    w.i32(m.type);
    w.i32(m.action);
    put_pose(w, m.pose);
    put_vec3(w, m.scale);
    for (const float c : m.rgba) w.f32(c);
    put_duration(w, m.lifetime);
    w.u8(0);  // frame_locked
    w.u32(static_cast<std::uint32_t>(m.points.size()));
    for (const Vec3& p : m.points) put_vec3(w, p);
    w.u32(0);  // colors
    w.string(m.text);
    w.string("");  // mesh_resource
    w.u8(0);       // mesh_use_embedded_materials
  }
  return w.take();
}

std::vector<std::uint8_t> encode(const std::vector<Transform>& transforms) {
  ByteWriter w;
  w.u32(static_cast<std::uint32_t>(transforms.size()));
  for (const Transform& t : transforms) {
    put_header(w, t.header);
    w.string(t.child_frame_id);
    put_pose(w, t.T_parent_child);  // Transform: Vector3 translation, Quaternion rotation
  }
  return w.take();
}

Header decode_header(std::span<const std::uint8_t> message) {
  return decoding("std_msgs/Header", [&] {
    ByteReader r(message);
    return get_header(r);
  });
}

Imu decode_imu(std::span<const std::uint8_t> message) {
  return decoding("sensor_msgs/Imu", [&] {
    ByteReader r(message);
    Imu m;
    m.header = get_header(r);
    m.orientation = get_quat(r, "orientation");
    const double c0 = r.f64("orientation_covariance");
    r.skip(8 * 8, "orientation_covariance");
    m.has_orientation = c0 != -1.0 && m.orientation.norm() > 1e-9;
    if (m.has_orientation) m.orientation.normalize();
    m.angular_velocity = get_vec3(r, "angular_velocity");
    r.skip(9 * 8, "angular_velocity_covariance");
    m.linear_acceleration = get_vec3(r, "linear_acceleration");
    r.skip(9 * 8, "linear_acceleration_covariance");
    return m;
  });
}

NavSatFix decode_nav_sat_fix(std::span<const std::uint8_t> message) {
  return decoding("sensor_msgs/NavSatFix", [&] {
    ByteReader r(message);
    NavSatFix m;
    m.header = get_header(r);
    m.status = r.get<std::int8_t>("status.status");
    m.service = r.get<std::uint16_t>("status.service");
    m.latitude = r.f64("latitude");
    m.longitude = r.f64("longitude");
    m.altitude = r.f64("altitude");
    for (double& c : m.position_covariance) c = r.f64("position_covariance");
    m.covariance_type = r.u8("position_covariance_type");
    return m;
  });
}

Odometry decode_odometry(std::span<const std::uint8_t> message) {
  return decoding("nav_msgs/Odometry", [&] {
    ByteReader r(message);
    Odometry m;
    m.header = get_header(r);
    m.child_frame_id = std::string(r.string("child_frame_id"));
    m.pose = get_pose(r, "pose");
    r.skip(36 * 8, "pose.covariance");
    m.linear = get_vec3(r, "twist.linear");
    m.angular = get_vec3(r, "twist.angular");
    r.skip(36 * 8, "twist.covariance");
    return m;
  });
}

Odometry decode_pose_stamped(std::span<const std::uint8_t> message) {
  return decoding("geometry_msgs/PoseStamped", [&] {
    ByteReader r(message);
    Odometry m;
    m.header = get_header(r);
    m.pose = get_pose(r, "pose");
    return m;
  });
}

TwistStamped decode_twist_stamped(std::span<const std::uint8_t> message) {
  return decoding("geometry_msgs/TwistStamped", [&] {
    ByteReader r(message);
    TwistStamped m;
    m.header = get_header(r);
    m.linear = get_vec3(r, "twist.linear");
    m.angular = get_vec3(r, "twist.angular");
    return m;
  });
}

std::vector<Marker> decode_marker_array(std::span<const std::uint8_t> message) {
  return decoding("visualization_msgs/MarkerArray", [&] {
    ByteReader r(message);
    const std::uint32_t n = r.u32("markers");
    if (n > r.left() / 100) throw rosbag_detail::Overrun("marker count exceeds the message");
    std::vector<Marker> out(n);
    for (Marker& m : out) {
      m.header = get_header(r);
      m.ns = std::string(r.string("ns"));
      m.id = r.i32("id");
      m.type = r.i32("type");
      m.action = r.i32("action");
      m.pose = get_pose(r, "pose");
      m.scale = get_vec3(r, "scale");
      for (float& c : m.rgba) c = r.f32("color");
      const std::int32_t sec = r.i32("lifetime");
      const std::int32_t nsec = r.i32("lifetime");
      m.lifetime = sec + 1e-9 * nsec;
      r.u8("frame_locked");
      const std::uint32_t np = r.u32("points");
      if (np > r.left() / 24) throw rosbag_detail::Overrun("point count exceeds the message");
      m.points.resize(np);
      for (Vec3& p : m.points) p = get_vec3(r, "points");
      const std::uint32_t nc = r.u32("colors");
      r.skip(static_cast<std::size_t>(nc) * 16, "colors");
      m.text = std::string(r.string("text"));
      r.string("mesh_resource");
      r.u8("mesh_use_embedded_materials");
    }
    return out;
  });
}

std::vector<Transform> decode_tf_message(std::span<const std::uint8_t> message) {
  return decoding("tf2_msgs/TFMessage", [&] {
    ByteReader r(message);
    const std::uint32_t n = r.u32("transforms");
    if (n > r.left() / 60) throw rosbag_detail::Overrun("transform count exceeds the message");
    std::vector<Transform> out(n);
    for (Transform& t : out) {
      t.header = get_header(r);
      t.child_frame_id = std::string(r.string("child_frame_id"));
      t.T_parent_child = get_pose(r, "transform");
    }
    return out;
  });
}

Transform make_transform(std::int64_t stamp_ns, const std::string& parent, const std::string& child,
                         const SE3& T_parent_child) {
  Transform t;
  t.header.stamp_ns = stamp_ns;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.T_parent_child = T_parent_child;
  return t;
}

}  // namespace ros
}  // namespace liotrack
