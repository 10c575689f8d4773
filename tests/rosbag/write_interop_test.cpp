// Bags written by liotrack (convert_to_bag, RosbagOutput): read back by Debian's python3-rosbag
// (fixtures/check_bag.py: topics, types, counts, stamps, sample values) and by RosbagDataset
// (the frames of the source dataset, bit for bit where the format allows).

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "liotrack/rosbag/bag_reader.hpp"
#include "liotrack/rosbag/convert.hpp"
#include "liotrack/rosbag/rosbag_dataset.hpp"
#include "liotrack/rosbag/rosbag_output.hpp"
#include "rosbag_test_helpers.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

std::string write_compression_name(const ::testing::TestParamInfo<BagCompression>& p) {
  return p.param == BagCompression::Bz2 ? "bz2" : p.param == BagCompression::Lz4 ? "lz4" : "none";
}

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof(b), "%.17g", v);
  return b;
}
std::string quoted(const std::string& s) { return "\"" + s + "\""; }

// A tiny JSON spec builder for check_bag.py.
struct Spec {
  std::vector<std::string> topics, stamps, values, points;
  void topic(const std::string& t, const std::string& type, std::size_t n) {
    topics.push_back(quoted(t) + ": {\"type\": " + quoted(type) + ", \"count\": " + std::to_string(n) + "}");
  }
  void stamp_list(const std::string& t, const std::vector<std::int64_t>& ns) {
    std::string s = quoted(t) + ": [";
    for (std::size_t i = 0; i < ns.size(); ++i) s += (i ? ", " : "") + std::to_string(ns[i]);
    stamps.push_back(s + "]");
  }
  void value(const std::string& t, int index, const std::string& field, const std::string& json_value) {
    values.push_back("{\"topic\": " + quoted(t) + ", \"index\": " + std::to_string(index) + ", \"field\": " +
                     quoted(field) + ", \"value\": " + json_value + "}");
  }
  void first_points(const std::string& t, int index, const std::vector<std::string>& fields,
                    const std::vector<std::vector<double>>& pts) {
    std::string f, p;
    for (const auto& x : fields) f += (f.empty() ? "" : ", ") + quoted(x);
    for (const auto& row : pts) {
      std::string r;
      for (const double v : row) r += (r.empty() ? "" : ", ") + num(v);
      p += (p.empty() ? "[" : ", [") + r + "]";
    }
    points.push_back("{\"topic\": " + quoted(t) + ", \"index\": " + std::to_string(index) + ", \"fields\": [" + f +
                     "], \"first\": [" + p + "]}");
  }
  [[nodiscard]] std::string json() const {
    const auto join = [](const std::vector<std::string>& v) {
      std::string s;
      for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
      return s;
    };
    return "{\"topics\": {" + join(topics) + "}, \"stamps\": {" + join(stamps) + "}, \"values\": [" + join(values) +
           "], \"points\": [" + join(points) + "]}";
  }
};

void expect_python_accepts(const std::filesystem::path& bag, const Spec& spec) {
  const auto spec_path = testing::write_file(bag.string() + ".json", spec.json());
  std::string out;
  const int rc = testing::run_python("check_bag.py", "'" + bag.string() + "' '" + spec_path.string() + "'", out);
  EXPECT_EQ(rc, 0) << out;
}

// 4 frames at 10 Hz from t = 100 s: 50 points with intensity/time/ring, 2 IMU samples, a GNSS fix
// with attitude and velocity, a ground-truth pose, 2 detections.
testing::MemoryDataset sample_dataset() {
  testing::MemoryDataset ds;
  ds.info_.name = "sample";
  ds.info_.num_frames = 4;
  ds.info_.has_imu = ds.info_.has_gnss = ds.info_.has_gt_poses = ds.info_.has_detections = true;
  ds.calibration_.T_lidar_imu = SE3(SO3::from_rpy(0.01, -0.02, 0.03), Vec3(0.8, -0.3, -0.9));
  for (int i = 0; i < 4; ++i) {
    Frame f;
    f.index = static_cast<std::size_t>(i);
    f.stamp = 100.0 + 0.1 * i;
    for (int k = 0; k < 50; ++k) {
      f.cloud.points.emplace_back(static_cast<float>(0.3 * k + i), static_cast<float>(std::cos(0.1 * k)), static_cast<float>(-1.5 + 0.01 * k));
      f.cloud.intensity.push_back(static_cast<float>(k) / 49.0f);
      f.cloud.time.push_back(static_cast<float>(-0.05 + 0.002 * k));
      f.cloud.ring.push_back(static_cast<std::uint16_t>(k % 64));
    }
    for (const double dt : {-0.05, 0.0}) {
      ImuSample s;
      s.t = f.stamp + dt;
      s.acc = Vec3(0.1 * i + dt, -0.2, 9.81);
      s.gyro = Vec3(0.01, 0.02 * i, -0.03);
      f.imu.push_back(s);
    }
    GnssFix g;
    g.t = f.stamp;
    g.latitude = 49.01 + 1e-6 * i;
    g.longitude = 8.43 - 2e-6 * i;
    g.altitude = 115.25 + i;
    g.position_std = Vec3(0.5, 0.25, 1.0);
    g.rpy = Vec3(0.01 * i, -0.02, 1.0 + 0.1 * i);
    g.velocity_enu = Vec3(3.0, 4.0 + i, -0.5);
    f.gnss.push_back(g);
    f.T_world_lidar_gt = SE3(SO3::from_rpy(0.001 * i, 0.002, 0.3 * i), Vec3(5.0 * i, 0.5 * i, 0.1));
    for (int j = 0; j < 2; ++j) {
      Object3D o;
      o.frame = i;
      o.cls = j == 0 ? ObjectClass::Car : ObjectClass::Pedestrian;
      o.box = Box3{Vec3(10.0 + i, -4.0 * j, -0.8), Vec3(4.1, 1.7, 1.55), 0.4 - j};
      o.score = 3.14159 + 0.5 * j;
      f.detections.push_back(o);
    }
    ds.frames_.push_back(std::move(f));
  }
  return ds;
}

class ConvertRoundTrip : public ::testing::TestWithParam<BagCompression> {};

TEST_P(ConvertRoundTrip, RosbagDatasetReadsTheSourceFramesBack) {
  const auto ds = sample_dataset();
  const auto bag = testing::temp_dir() / "sample.bag";
  ConvertConfig cfg;
  cfg.bag.compression = GetParam();
  const ConvertStats stats = convert_to_bag(ds, bag, cfg);
  EXPECT_EQ(stats.frames, 4u);
  EXPECT_EQ(stats.points, 200u);
  EXPECT_EQ(stats.imu, 8u);
  EXPECT_EQ(stats.messages, 4u + 8 + 4 + 4 + 4 + 4 + 1);
  EXPECT_EQ(stats.bytes, std::filesystem::file_size(bag));

  RosbagConfig rc;
  rc.gt_topic = cfg.gt_topic;
  std::vector<std::string> warnings;
  const RosbagDataset back(bag, rc, [&](const std::string& w) { warnings.push_back(w); });
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  ASSERT_EQ(back.size(), 4u);
  EXPECT_EQ(back.lidar_frame_id(), cfg.lidar_frame);
  EXPECT_EQ(back.extrinsic_source(), ExtrinsicSource::TfStatic);
  EXPECT_NEAR((back.calibration().T_lidar_imu.translation() - ds.calibration_.T_lidar_imu.translation()).norm(), 0, 1e-15);
  EXPECT_NEAR(back.calibration().T_lidar_imu.so3().minus(ds.calibration_.T_lidar_imu.so3()).norm(), 0, 1e-15);
  for (std::size_t i = 0; i < 4; ++i) {
    const Frame a = ds.frame(i);
    const Frame b = back.frame(i);
    EXPECT_NEAR(b.stamp, a.stamp, 1e-9);  // ROS time has 1 ns resolution
    EXPECT_EQ(b.cloud.points, a.cloud.points);
    EXPECT_EQ(b.cloud.intensity, a.cloud.intensity);
    EXPECT_EQ(b.cloud.time, a.cloud.time);
    EXPECT_EQ(b.cloud.ring, a.cloud.ring);
    ASSERT_EQ(b.imu.size(), a.imu.size());
    for (std::size_t j = 0; j < a.imu.size(); ++j) {
      EXPECT_NEAR(b.imu[j].t, a.imu[j].t, 1e-9);
      EXPECT_EQ(b.imu[j].acc, a.imu[j].acc);
      EXPECT_EQ(b.imu[j].gyro, a.imu[j].gyro);
    }
    ASSERT_EQ(b.gnss.size(), 1u);
    const GnssFix& ga = a.gnss[0];
    const GnssFix& gb = b.gnss[0];
    EXPECT_EQ(gb.latitude, ga.latitude);
    EXPECT_EQ(gb.longitude, ga.longitude);
    EXPECT_EQ(gb.altitude, ga.altitude);
    EXPECT_EQ(gb.position_std, ga.position_std);  // squares and roots of powers of two: exact
    ASSERT_TRUE(gb.rpy && gb.velocity_enu);
    EXPECT_NEAR((*gb.rpy - *ga.rpy).norm(), 0.0, 1e-12);  // through a quaternion
    EXPECT_EQ(*gb.velocity_enu, *ga.velocity_enu);
    ASSERT_TRUE(b.T_world_lidar_gt);
    EXPECT_EQ(b.T_world_lidar_gt->translation(), a.T_world_lidar_gt->translation());
    EXPECT_NEAR(b.T_world_lidar_gt->so3().minus(a.T_world_lidar_gt->so3()).norm(), 0.0, 1e-15);
    ASSERT_EQ(b.detections.size(), 2u);
    for (std::size_t j = 0; j < 2; ++j) {
      EXPECT_EQ(b.detections[j].cls, a.detections[j].cls);
      EXPECT_EQ(b.detections[j].box.center, a.detections[j].box.center);
      EXPECT_EQ(b.detections[j].box.size, a.detections[j].box.size);
      EXPECT_NEAR(b.detections[j].box.yaw, a.detections[j].box.yaw, 1e-12);
      EXPECT_EQ(b.detections[j].score, a.detections[j].score);
      EXPECT_EQ(b.detections[j].frame, static_cast<int>(i));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Compression, ConvertRoundTrip,
                         ::testing::Values(BagCompression::None, BagCompression::Bz2, BagCompression::Lz4),
                         write_compression_name);

TEST(WriteInterop, PythonRosbagReadsAConvertedBag) {
  LIOTRACK_REQUIRE_PYTHON_ROSBAG();
  const auto ds = sample_dataset();
  const auto bag = testing::temp_dir() / "converted.bag";
  ConvertConfig cfg;
  cfg.bag.compression = BagCompression::Lz4;
  cfg.bag.chunk_size = 2048;  // several chunks
  convert_to_bag(ds, bag, cfg);
  Spec spec;
  spec.topic("/points_raw", "sensor_msgs/PointCloud2", 4);
  spec.topic("/imu_raw", "sensor_msgs/Imu", 8);
  spec.topic("/gnss/fix", "sensor_msgs/NavSatFix", 4);
  spec.topic("/gnss/vel", "geometry_msgs/TwistStamped", 4);
  spec.topic("/ground_truth/odometry", "nav_msgs/Odometry", 4);
  spec.topic("/detections", "visualization_msgs/MarkerArray", 4);
  spec.topic("/tf_static", "tf2_msgs/TFMessage", 1);
  std::vector<std::int64_t> sweep_ns, imu_ns;
  for (const auto& f : ds.frames_) {
    sweep_ns.push_back(std::llround(f.stamp * 1e9));
    for (const auto& s : f.imu) imu_ns.push_back(std::llround(s.t * 1e9));
  }
  spec.stamp_list("/points_raw", sweep_ns);
  spec.stamp_list("/imu_raw", imu_ns);
  spec.stamp_list("/ground_truth/odometry", sweep_ns);
  const Frame f2 = ds.frame(2);
  spec.value("/points_raw", 2, "header.frame_id", quoted("velodyne"));
  spec.value("/points_raw", 2, "width", "50");
  spec.value("/imu_raw", 5, "linear_acceleration.x", num(f2.imu[1].acc.x()));
  spec.value("/imu_raw", 5, "angular_velocity.y", num(f2.imu[1].gyro.y()));
  spec.value("/imu_raw", 5, "header.frame_id", quoted("imu_link"));
  spec.value("/gnss/fix", 2, "latitude", num(f2.gnss[0].latitude));
  spec.value("/gnss/fix", 2, "position_covariance[4]", num(0.0625));
  spec.value("/gnss/vel", 2, "twist.linear.y", num(6.0));
  spec.value("/ground_truth/odometry", 2, "pose.pose.position.x", num(f2.T_world_lidar_gt->translation().x()));
  spec.value("/ground_truth/odometry", 2, "pose.pose.orientation.w", num(f2.T_world_lidar_gt->so3().quaternion().w()));
  spec.value("/ground_truth/odometry", 2, "child_frame_id", quoted("velodyne"));
  spec.value("/detections", 2, "markers[1].ns", quoted("Pedestrian"));
  spec.value("/detections", 2, "markers[1].type", "1");
  spec.value("/detections", 2, "markers[0].scale.x", num(4.1));
  spec.value("/detections", 2, "markers[0].pose.position.x", num(12.0));
  spec.value("/tf_static", 0, "transforms[0].header.frame_id", quoted("velodyne"));
  spec.value("/tf_static", 0, "transforms[0].child_frame_id", quoted("imu_link"));
  spec.value("/tf_static", 0, "transforms[0].transform.translation.z", num(-0.9));
  std::vector<std::vector<double>> pts;
  for (std::size_t k = 0; k < 3; ++k) {
    pts.push_back({f2.cloud.points[k].x(), f2.cloud.points[k].y(), f2.cloud.points[k].z(), f2.cloud.intensity[k],
                   f2.cloud.time[k], static_cast<double>(f2.cloud.ring[k])});
  }
  spec.first_points("/points_raw", 2, {"x", "y", "z", "intensity", "time", "ring"}, pts);
  expect_python_accepts(bag, spec);
}

TEST(WriteInterop, PythonRosbagReadsTheResultsBag) {
  LIOTRACK_REQUIRE_PYTHON_ROSBAG();
  const auto bag = testing::temp_dir() / "results.bag";
  RosbagOutputConfig cfg;
  cfg.lidar_frame = "velodyne";
  cfg.path_period = 0.25;
  cfg.bag.compression = BagCompression::Bz2;
  const SE3 T_base_lidar(SO3::rot_z(0.1), Vec3(0.3, 0.0, 1.2));
  std::vector<SE3> poses;
  {
    RosbagOutput out(bag, cfg, T_base_lidar);
    for (int i = 0; i < 5; ++i) {
      const double t = 10.0 + 0.1 * i;
      const SE3 T_odom_lidar(SO3::rot_z(0.2 * i), Vec3(1.0 * i, 0.5 * i, 0.0));
      poses.push_back(T_odom_lidar * T_base_lidar.inverse());
      out.write_pose(t, T_odom_lidar, Vec3(10.0, 5.0, 0.0));
      PointCloud sweep;
      sweep.points = {Vec3(1, 2, 3), Vec3(4, 5, 6)};
      out.write_sweep(t, sweep);
      Object3D track;
      track.id = 7;
      track.cls = ObjectClass::Car;
      track.box = Box3{Vec3(20.0 + i, 1.0, 0.0), Vec3(4.5, 1.9, 1.6), 0.25};
      track.velocity = Vec3(2.0, 0.5, 0.0);
      out.write_tracks(t, {track});
      EXPECT_THROW(out.write_pose(t, T_odom_lidar), std::invalid_argument);  // stamps must increase
    }
    PointCloud map;
    map.points = {Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(2, 2, 2)};
    out.write_map(10.4, map);
    out.close();
  }
  Spec spec;
  spec.topic("/liotrack/odometry", "nav_msgs/Odometry", 5);
  spec.topic("/liotrack/path", "nav_msgs/Path", 3);  // at 10.0 and 10.3 (period 0.25 s), and at close
  spec.topic("/liotrack/deskewed", "sensor_msgs/PointCloud2", 5);
  spec.topic("/liotrack/map", "sensor_msgs/PointCloud2", 1);
  spec.topic("/liotrack/tracks", "visualization_msgs/MarkerArray", 5);
  spec.topic("/tf", "tf2_msgs/TFMessage", 5);
  spec.topic("/tf_static", "tf2_msgs/TFMessage", 1);
  std::vector<std::int64_t> ns;
  for (int i = 0; i < 5; ++i) ns.push_back(10'000'000'000LL + 100'000'000LL * i);
  spec.stamp_list("/liotrack/odometry", ns);
  spec.stamp_list("/liotrack/deskewed", ns);
  spec.value("/liotrack/odometry", 3, "header.frame_id", quoted("odom"));
  spec.value("/liotrack/odometry", 3, "child_frame_id", quoted("base_link"));
  spec.value("/liotrack/odometry", 3, "pose.pose.position.x", num(poses[3].translation().x()));
  spec.value("/liotrack/odometry", 3, "pose.pose.orientation.z", num(poses[3].so3().quaternion().z()));
  const Vec3 v_base = poses[3].so3().inverse() * Vec3(10.0, 5.0, 0.0);
  spec.value("/liotrack/odometry", 3, "twist.twist.linear.x", num(v_base.x()));
  spec.value("/liotrack/path", 2, "poses[4].pose.position.y", num(poses[4].translation().y()));
  spec.value("/liotrack/path", 1, "header.stamp.secs", "10");
  spec.value("/tf", 1, "transforms[0].child_frame_id", quoted("base_link"));
  spec.value("/tf", 1, "transforms[0].transform.translation.x", num(poses[1].translation().x()));
  spec.value("/tf_static", 0, "transforms[0].header.frame_id", quoted("world"));
  spec.value("/tf_static", 0, "transforms[0].child_frame_id", quoted("odom"));
  spec.value("/tf_static", 0, "transforms[1].header.frame_id", quoted("base_link"));
  spec.value("/tf_static", 0, "transforms[1].child_frame_id", quoted("velodyne"));
  spec.value("/tf_static", 0, "transforms[1].transform.translation.z", num(1.2));
  spec.value("/liotrack/deskewed", 0, "header.frame_id", quoted("velodyne"));
  spec.value("/liotrack/map", 0, "header.frame_id", quoted("world"));
  spec.value("/liotrack/tracks", 2, "markers[0].action", "3");
  spec.value("/liotrack/tracks", 2, "markers[1].ns", quoted("Car"));
  spec.value("/liotrack/tracks", 2, "markers[1].id", "7");
  spec.value("/liotrack/tracks", 2, "markers[1].pose.position.x", num(22.0));
  spec.value("/liotrack/tracks", 2, "markers[1].scale.y", num(1.9));
  spec.value("/liotrack/tracks", 2, "markers[2].type", "0");
  spec.value("/liotrack/tracks", 2, "markers[2].points[1].x", num(24.0));
  spec.value("/liotrack/tracks", 2, "markers[3].type", "9");
  spec.value("/liotrack/tracks", 2, "markers[3].text", quoted("7"));
  spec.first_points("/liotrack/map", 0, {"x", "y", "z"}, {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}});
  expect_python_accepts(bag, spec);
  // And liotrack's own reader sees the same.
  const BagReader r(bag);
  EXPECT_TRUE(r.indexed());
  EXPECT_EQ(r.index().size(), 5u + 3 + 5 + 1 + 5 + 5 + 1);
}

// The md5 sums and definition texts liotrack writes are those of Debian's genpy messages: the
// generated table is what gen_definitions.py prints today.
TEST(WriteInterop, MessageDefinitionsMatchDebiansGenpy) {
  LIOTRACK_REQUIRE_PYTHON_ROSBAG();
  std::string generated;
  ASSERT_EQ(testing::run_python("gen_definitions.py", "", generated), 0) << generated;
  const auto source = std::filesystem::path(LIOTRACK_ROSBAG_SCRIPTS) / ".." / ".." / ".." / "src" / "rosbag" /
                      "message_definitions.cpp";
  std::ifstream f(source);
  std::stringstream committed;
  committed << f.rdbuf();
  EXPECT_EQ(generated, committed.str()) << "rerun tests/rosbag/fixtures/gen_definitions.py";
}

TEST(WriteInterop, OutputAndConvertConfigsValidate) {
  RosbagOutputConfig out;
  EXPECT_NO_THROW(out.validate());
  out.odometry_topic = "odom";
  EXPECT_THROW(out.validate(), ConfigError);
  out = {};
  out.base_frame = out.lidar_frame;
  EXPECT_THROW(out.validate(), ConfigError);
  ConvertConfig cfg;
  cfg.imu_frame = cfg.lidar_frame;
  EXPECT_THROW(cfg.validate(), ConfigError);
  // A negative stamp after the offset cannot be a ROS time.
  const auto ds = sample_dataset();
  ConvertConfig shifted;
  shifted.time_offset = -200.0;
  EXPECT_THROW(convert_to_bag(ds, testing::temp_dir() / "neg.bag", shifted), std::invalid_argument);
}

}  // namespace
}  // namespace liotrack
