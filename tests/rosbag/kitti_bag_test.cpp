// The real KITTI tracking sequence 0000 written to a bag and read back as a Dataset: every
// sweep bit-identical, IMU/GNSS/ground truth equal (to the 1 ns of ROS time and the rounding of
// a quaternion).

#include <gtest/gtest.h>

#include "liotrack/io/kitti_dataset.hpp"
#include "liotrack/rosbag/convert.hpp"
#include "liotrack/rosbag/rosbag_dataset.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

TEST(KittiBag, Sequence0000RoundTripsFrameForFrame) {
  LIOTRACK_REQUIRE_KITTI(dir);
  const KittiTrackingDataset kitti(dir, "0000");
  ASSERT_EQ(kitti.size(), 154u);
  const auto bag = testing::temp_dir() / "kitti_0000.bag";
  ConvertConfig cfg;
  cfg.time_offset = 1317000000.0;  // KITTI tracking stamps start at 0; ROS tools expect real times
  const ConvertStats stats = convert_to_bag(kitti, bag, cfg);
  EXPECT_EQ(stats.frames, 154u);
  EXPECT_EQ(stats.imu, 154u);
  EXPECT_EQ(stats.gnss, 154u);
  EXPECT_EQ(stats.gt, 154u);

  RosbagConfig rc;
  rc.gt_topic = cfg.gt_topic;
  rc.time_offset = -cfg.time_offset;
  std::vector<std::string> warnings;
  const RosbagDataset back(bag, rc, [&](const std::string& w) { warnings.push_back(w); });
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  ASSERT_EQ(back.size(), kitti.size());
  EXPECT_NEAR(back.info().lidar_rate, kitti.info().lidar_rate, 1e-6);
  EXPECT_EQ(back.info().has_imu, kitti.info().has_imu);
  EXPECT_EQ(back.info().has_gnss, kitti.info().has_gnss);
  EXPECT_EQ(back.info().has_gt_poses, kitti.info().has_gt_poses);
  EXPECT_EQ(back.extrinsic_source(), ExtrinsicSource::TfStatic);
  EXPECT_NEAR(back.calibration().T_lidar_imu.so3().minus(kitti.calibration().T_lidar_imu.so3()).norm(), 0.0, 1e-15);
  EXPECT_NEAR((back.calibration().T_lidar_imu.translation() - kitti.calibration().T_lidar_imu.translation()).norm(), 0.0,
              1e-15);
  std::size_t points = 0;
  for (std::size_t i = 0; i < kitti.size(); ++i) {
    const Frame a = kitti.frame(i);
    const Frame b = back.frame(i);
    ASSERT_NEAR(b.stamp, a.stamp, 1e-9) << i;
    ASSERT_EQ(b.cloud.size(), a.cloud.size()) << i;
    ASSERT_TRUE(b.cloud.points == a.cloud.points) << "sweep " << i << " differs";
    ASSERT_TRUE(b.cloud.intensity == a.cloud.intensity) << "sweep " << i << " intensity differs";
    points += b.cloud.size();
    ASSERT_EQ(b.imu.size(), a.imu.size()) << i;
    for (std::size_t j = 0; j < a.imu.size(); ++j) {
      EXPECT_NEAR(b.imu[j].t, a.imu[j].t, 1e-9);
      EXPECT_EQ(b.imu[j].acc, a.imu[j].acc);
      EXPECT_EQ(b.imu[j].gyro, a.imu[j].gyro);
    }
    ASSERT_EQ(b.gnss.size(), a.gnss.size()) << i;
    for (std::size_t j = 0; j < a.gnss.size(); ++j) {
      EXPECT_EQ(b.gnss[j].latitude, a.gnss[j].latitude);
      EXPECT_EQ(b.gnss[j].longitude, a.gnss[j].longitude);
      EXPECT_EQ(b.gnss[j].altitude, a.gnss[j].altitude);
      EXPECT_NEAR((b.gnss[j].position_std - a.gnss[j].position_std).norm(), 0.0, 1e-15);  // sqrt(std^2)
      ASSERT_EQ(b.gnss[j].rpy.has_value(), a.gnss[j].rpy.has_value());
      if (a.gnss[j].rpy) {
        EXPECT_NEAR((*b.gnss[j].rpy - *a.gnss[j].rpy).norm(), 0.0, 1e-12);  // through a quaternion
      }
      ASSERT_EQ(b.gnss[j].velocity_enu.has_value(), a.gnss[j].velocity_enu.has_value());
      if (a.gnss[j].velocity_enu) {
        EXPECT_EQ(*b.gnss[j].velocity_enu, *a.gnss[j].velocity_enu);
      }
    }
    ASSERT_TRUE(a.T_world_lidar_gt && b.T_world_lidar_gt);
    EXPECT_EQ(b.T_world_lidar_gt->translation(), a.T_world_lidar_gt->translation());
    EXPECT_NEAR(b.T_world_lidar_gt->so3().minus(a.T_world_lidar_gt->so3()).norm(), 0.0, 1e-15);
  }
  EXPECT_GT(points, 154u * 100000u);  // ~120k points a sweep
  std::filesystem::remove(bag);         // 300 MB
}

}  // namespace
}  // namespace liotrack
