// Interoperability with the reference implementation, Debian's python3-rosbag: bags it writes
// (fixtures/make_fixtures.py: every driver layout, both endiannesses, none/bz2/lz4, a short
// LiDAR-IMU-GNSS recording, a recording cut mid-chunk) read as a RosbagDataset, against the
// values the script wrote.

#include <gtest/gtest.h>

#include <cmath>

#include "liotrack/core/errors.hpp"
#include "liotrack/rosbag/bag_info.hpp"
#include "liotrack/rosbag/bag_reader.hpp"
#include "liotrack/rosbag/rosbag_dataset.hpp"
#include "liotrack/rosbag/ros_messages.hpp"
#include "rosbag_test_helpers.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

constexpr double kT0 = 1600000000.0;

// The fixtures are written once per test process (ctest runs each test in its own), into a
// folder of that process that is removed at exit.
struct FixtureDir {
  std::filesystem::path dir;
  ~FixtureDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};

const std::filesystem::path& fixtures() {
  static const FixtureDir fixture{[] {
    const auto d = std::filesystem::temp_directory_path() / "liotrack_tests" /
                   ("rosbag_fixtures_" + std::to_string(::getpid()));
    std::string out;
    const int rc = testing::run_python("make_fixtures.py", "'" + d.string() + "'", out);
    if (rc != 0) ADD_FAILURE() << "make_fixtures.py failed (" << rc << "):\n" << out;
    return d;
  }()};
  return fixture.dir;
}

struct Collect {
  std::vector<std::string> messages;
  WarningSink sink() {
    return [this](const std::string& m) { messages.push_back(m); };
  }
  [[nodiscard]] bool has(const std::string& part) const {
    for (const auto& m : messages) {
      if (m.find(part) != std::string::npos) return true;
    }
    return false;
  }
};

Vec3 formula_point(int m, int k) { return {1 + 0.5 * k + m, -2 + 0.25 * k, 0.125 * k - 1}; }

class PythonClouds : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(PythonClouds, EveryDriverLayoutReadsTheWrittenValues) {
  LIOTRACK_REQUIRE_PYTHON_ROSBAG();
  const auto& [endian, compression] = GetParam();
  const auto bag = fixtures() / ("clouds_" + endian + "_" + compression + ".bag");
  for (const std::string layout : {"velodyne", "ouster", "hesai", "livox", "xyz", "xyzi", "xyz64"}) {
    RosbagConfig cfg;
    cfg.lidar_topic = "/" + layout;
    Collect w;
    const RosbagDataset ds(bag, cfg, w.sink());
    ASSERT_EQ(ds.size(), 3u) << layout;
    EXPECT_EQ(ds.lidar_frame_id(), "lidar");
    EXPECT_FALSE(ds.info().has_imu);
    EXPECT_NEAR(ds.info().lidar_rate, 10.0, 1e-6);
    const bool timed = layout != "xyz" && layout != "xyzi" && layout != "xyz64";
    for (int m = 0; m < 3; ++m) {
      const Frame f = ds.frame(static_cast<std::size_t>(m));
      EXPECT_NEAR(f.stamp, kT0 + 0.1 * m, 1e-6);
      ASSERT_EQ(f.cloud.size(), 10u) << layout;
      EXPECT_EQ(f.cloud.has_time(), timed) << layout;
      EXPECT_EQ(f.cloud.has_ring(), timed) << layout;
      EXPECT_EQ(f.cloud.has_intensity(), layout != "xyz" && layout != "xyz64") << layout;
      for (int k = 0; k < 10; ++k) {
        const auto i = static_cast<std::size_t>(k);
        EXPECT_EQ(f.cloud.points[i], formula_point(m, k)) << layout << " " << m << " " << k;
        if (timed) {
          EXPECT_NEAR(f.cloud.time[i], 0.01 * k, 1e-6) << layout;
          EXPECT_EQ(f.cloud.ring[i], k % 4) << layout;
          EXPECT_EQ(f.cloud.intensity[i], 10.0f + static_cast<float>(k)) << layout;
        }
      }
    }
    EXPECT_TRUE(w.messages.empty()) << w.messages.front();
  }
  // The organised cloud: 2 x 5 with 8 bytes of row padding and two NaN points.
  RosbagConfig cfg;
  cfg.lidar_topic = "/organised";
  Collect w;
  const RosbagDataset ds(bag, cfg, w.sink());
  const Frame f = ds.frame(1);
  ASSERT_EQ(f.cloud.size(), 8u);
  EXPECT_EQ(f.cloud.points[3], formula_point(1, 4));
  EXPECT_EQ(ds.dropped_points(), 2u);
  EXPECT_TRUE(w.has("2 points with NaN/inf"));
  // The reader's connection is the reference writer's.
  const BagReader r(bag);
  EXPECT_EQ(r.connections().front().md5sum, ros::md5sum(ros::kPointCloud2));
  EXPECT_EQ(r.connections().front().message_definition, ros::definition(ros::kPointCloud2));
}

INSTANTIATE_TEST_SUITE_P(Fixtures, PythonClouds,
                         ::testing::Combine(::testing::Values("little", "big"), ::testing::Values("none", "bz2", "lz4")));

TEST(PythonSensors, FramesCarryTheirImuGnssGroundTruthAndDetections) {
  LIOTRACK_REQUIRE_PYTHON_ROSBAG();
  RosbagConfig cfg;
  cfg.gt_topic = "/gt/odom";
  Collect w;
  const RosbagDataset ds(fixtures() / "sensors.bag", cfg, w.sink());
  EXPECT_EQ(ds.topics().lidar, "/velodyne_points");
  EXPECT_EQ(ds.topics().imu, "/imu/data");
  EXPECT_EQ(ds.topics().gnss, "/gnss/fix");
  EXPECT_EQ(ds.topics().detections, "/detections");
  EXPECT_TRUE(w.has("1 sweeps with a duplicate header stamp skipped"));
  EXPECT_TRUE(w.has("1 fixes with status NO_FIX skipped"));
  ASSERT_EQ(ds.size(), 5u);
  const auto& info = ds.info();
  EXPECT_TRUE(info.has_imu && info.has_gnss && info.has_gt_poses && info.has_detections);

  // tf_static: base_link -> velodyne (1, 0, 1.5), base_link -> imu_link (0.5, 0.2, 1.0) yaw 90 deg,
  // so T_lidar_imu = T_base_velodyne^-1 T_base_imu = translation (-0.5, 0.2, -0.5), yaw 90 deg.
  EXPECT_EQ(ds.extrinsic_source(), ExtrinsicSource::TfStatic);
  const SE3& T = ds.calibration().T_lidar_imu;
  EXPECT_NEAR((T.translation() - Vec3(-0.5, 0.2, -0.5)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(T.so3().yaw(), M_PI / 2, 1e-12);

  std::size_t imu_total = 0;
  for (std::size_t m = 0; m < 5; ++m) {
    const Frame f = ds.frame(m);
    EXPECT_NEAR(f.stamp, kT0 + 0.1 * static_cast<double>(m), 1e-6);
    // IMU i is stamped T0 + 2.5 ms i, i = -20..160: frame 0 takes i <= 0, frame m (40(m-1), 40m].
    ASSERT_EQ(f.imu.size(), m == 0 ? 21u : 40u) << m;
    const int first = m == 0 ? -20 : 40 * static_cast<int>(m) - 39;
    for (std::size_t j = 0; j < f.imu.size(); ++j) {
      const int i = first + static_cast<int>(j);
      EXPECT_NEAR(f.imu[j].t, kT0 + 0.0025 * i, 1e-6);
      EXPECT_NEAR(f.imu[j].acc.x(), 0.001 * i, 1e-12);
      EXPECT_DOUBLE_EQ(f.imu[j].acc.z(), 9.81);
      EXPECT_NEAR(f.imu[j].gyro.z(), 0.01 * i, 1e-12);
      EXPECT_GT(f.imu[j].t, m == 0 ? 0.0 : f.stamp - 0.1 - 1e-9);
      EXPECT_LE(f.imu[j].t, f.stamp + 1e-9);
    }
    imu_total += f.imu.size();
    // GNSS: one fix a frame but the last (NO_FIX); std from the diagonal covariance; rpy from
    // the INS orientation of the IMU message at the same stamp (yaw = 0.002 * 40 m).
    ASSERT_EQ(f.gnss.size(), m == 4 ? 0u : 1u);
    if (m < 4) {
      const GnssFix& g = f.gnss[0];
      EXPECT_DOUBLE_EQ(g.latitude, 49.0 + 1e-5 * static_cast<double>(m));
      EXPECT_DOUBLE_EQ(g.altitude, 110.0 + static_cast<double>(m));
      EXPECT_EQ(g.position_std, Vec3(0.5, 0.5, 1.0));
      ASSERT_TRUE(g.rpy.has_value());
      EXPECT_NEAR(g.rpy->z(), 0.08 * static_cast<double>(m), 1e-12);
      EXPECT_FALSE(g.velocity_enu.has_value());
    }
    // Ground truth of imu_link: T_world_lidar = T_world_imu * T_imu_lidar.
    ASSERT_TRUE(f.T_world_lidar_gt.has_value());
    const SE3 T_world_imu(SO3::rot_z(0.1 * static_cast<double>(m)), Vec3(2.0 * static_cast<double>(m), 0.5 * static_cast<double>(m), 0));
    const SE3 expect = T_world_imu * T.inverse();
    EXPECT_NEAR((f.T_world_lidar_gt->translation() - expect.translation()).norm(), 0.0, 1e-12);
    EXPECT_NEAR(f.T_world_lidar_gt->so3().minus(expect.so3()).norm(), 0.0, 1e-12);
    // Detections in sweeps 1 and 3: a Car and a Pedestrian (the ARROW marker is ignored).
    if (m == 1 || m == 3) {
      ASSERT_EQ(f.detections.size(), 2u);
      EXPECT_EQ(f.detections[0].cls, ObjectClass::Car);
      EXPECT_EQ(f.detections[1].cls, ObjectClass::Pedestrian);
      EXPECT_EQ(f.detections[0].id, -1);
      EXPECT_EQ(f.detections[1].box.center, Vec3(11, -3, 0.5));
      EXPECT_EQ(f.detections[0].box.size, Vec3(4.0, 1.8, 1.5));
      EXPECT_NEAR(f.detections[1].box.yaw, 1.3, 1e-12);
      EXPECT_DOUBLE_EQ(f.detections[0].score, 0.9);
      EXPECT_DOUBLE_EQ(f.detections[1].score, 0.8);
    } else {
      EXPECT_TRUE(f.detections.empty());
    }
  }
  EXPECT_EQ(imu_total, 181u);
}

TEST(PythonSensors, PoseStampedGroundTruthAndAccelerationInG) {
  LIOTRACK_REQUIRE_PYTHON_ROSBAG();
  RosbagConfig cfg;
  cfg.gt_topic = "/gt/pose";
  cfg.gt_body = GtBody::Imu;
  cfg.imu_acc_in_g = true;
  const RosbagDataset ds(fixtures() / "sensors.bag", cfg);
  const Frame f = ds.frame(2);
  EXPECT_DOUBLE_EQ(f.imu[0].acc.z(), 9.81 * 9.80665);
  const SE3 expect = SE3(SO3::rot_z(0.2), Vec3(4.0, 1.0, 0)) * ds.calibration().T_lidar_imu.inverse();
  EXPECT_NEAR((f.T_world_lidar_gt->translation() - expect.translation()).norm(), 0.0, 1e-12);
  // Without tf_static the extrinsic comes from the config.
  cfg.use_tf_static = false;
  cfg.t_lidar_imu = Vec3(0.1, 0.2, 0.3);
  const RosbagDataset no_tf(fixtures() / "sensors.bag", cfg);
  EXPECT_EQ(no_tf.extrinsic_source(), ExtrinsicSource::Config);
  EXPECT_EQ(no_tf.calibration().T_lidar_imu.translation(), Vec3(0.1, 0.2, 0.3));
}

TEST(PythonSensors, RecordingCutMidChunkKeepsTheCompleteFrames) {
  LIOTRACK_REQUIRE_PYTHON_ROSBAG();
  Collect w;
  const RosbagDataset cut(fixtures() / "cut.bag", {}, w.sink());
  EXPECT_TRUE(w.has("ends mid-chunk")) << (w.messages.empty() ? "" : w.messages.front());
  const RosbagDataset full(fixtures() / "multi_chunk.bag");
  ASSERT_GE(cut.size(), 1u);
  ASSERT_LE(cut.size(), full.size());
  for (std::size_t i = 0; i < cut.size(); ++i) {
    const Frame a = cut.frame(i);
    const Frame b = full.frame(i);
    EXPECT_EQ(a.stamp, b.stamp);
    EXPECT_EQ(a.cloud.points, b.cloud.points);
  }
  const BagInfo info = read_bag_info(fixtures() / "cut.bag");
  EXPECT_FALSE(info.indexed);
  EXPECT_LT(info.messages, read_bag_info(fixtures() / "multi_chunk.bag").messages);
}

TEST(PythonSensors, InfoListsTopicsCountsRatesAndSpan) {
  LIOTRACK_REQUIRE_PYTHON_ROSBAG();
  const BagInfo info = read_bag_info(fixtures() / "sensors.bag");
  EXPECT_TRUE(info.indexed);
  EXPECT_EQ(info.messages, 1u + 6 + 5 + 5 + 5 + 2 + 181);
  EXPECT_NEAR(info.start, kT0 - 0.05, 1e-6);
  EXPECT_NEAR(info.end, kT0 + 0.4, 1e-6);
  ASSERT_EQ(info.topics.size(), 7u);
  const auto find = [&](const std::string& t) {
    for (const auto& x : info.topics) {
      if (x.topic == t) return x;
    }
    return BagTopicInfo{};
  };
  EXPECT_EQ(find("/imu/data").type, "sensor_msgs/Imu");
  EXPECT_EQ(find("/imu/data").count, 181u);
  EXPECT_NEAR(find("/imu/data").rate, 400.0, 1e-3);  // 180 intervals over 0.45 s
  EXPECT_EQ(find("/velodyne_points").count, 6u);
  EXPECT_NEAR(find("/velodyne_points").rate, 12.5, 1e-3);  // 5 intervals (one duplicate) over 0.4 s
  const std::string text = format_bag_info(info);
  EXPECT_NE(text.find("/imu/data"), std::string::npos);
  EXPECT_NE(text.find("181 msgs"), std::string::npos);
  EXPECT_NE(text.find("sensor_msgs/PointCloud2"), std::string::npos);
}

TEST(PythonSensors, WrongTopicsAndCloudsWithoutXyzAreClearErrors) {
  LIOTRACK_REQUIRE_PYTHON_ROSBAG();
  const auto expect_error = [](const std::filesystem::path& bag, const RosbagConfig& cfg,
                               std::initializer_list<const char*> parts) {
    try {
      const RosbagDataset ds(bag, cfg);
      ADD_FAILURE() << "opened";
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), bag.string());
      for (const char* p : parts) EXPECT_NE(e.reason().find(p), std::string::npos) << e.what();
    }
  };
  const auto sensors = fixtures() / "sensors.bag";
  RosbagConfig cfg;
  cfg.lidar_topic = "/points";
  expect_error(sensors, cfg, {"topic /points", "is not in the bag", "/velodyne_points [sensor_msgs/PointCloud2]"});
  cfg = {};
  cfg.imu_topic = "/velodyne_points";
  expect_error(sensors, cfg, {"topic /velodyne_points", "has type sensor_msgs/PointCloud2, expected sensor_msgs/Imu"});
  cfg = {};
  cfg.gt_topic = "/imu/data";
  expect_error(sensors, cfg, {"expected nav_msgs/Odometry or geometry_msgs/PoseStamped"});
  const auto clouds = fixtures() / "clouds_little_none.bag";
  expect_error(clouds, {}, {"several sensor_msgs/PointCloud2 topics", "bag.lidar_topic"});
  cfg = {};
  cfg.lidar_topic = "/no_xyz";
  expect_error(clouds, cfg, {"topic /no_xyz", "no x, y and z fields (fields: a b c)"});
}

}  // namespace
}  // namespace liotrack
