// De-skew: azimuth times by hand, and ray-cast sweeps taken during motion moved back onto the
// scene's surfaces with the true motion (constant twist, and IMU integration).
#include <gtest/gtest.h>

#include <numbers>

#include "liotrack/odometry/deskew.hpp"
#include "synthetic.hpp"

namespace liotrack {
namespace {

using testing::AnalyticTrajectory;
using testing::cast_sweep;
using testing::LidarModel;


TEST(Deskew, AzimuthTimesByHand) {
  DeskewConfig cfg;  // clockwise, 0.1 s, forward at the stamp
  const std::vector<Vec3> pts = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(-1, 1e-9, 0),
                                 Vec3(-1, -1e-9, 0)};
  const std::vector<float> t = azimuth_times(pts, cfg);
  EXPECT_NEAR(t[0], 0.0, 1e-7);     // forward: at the stamp
  EXPECT_NEAR(t[1], -0.025, 1e-7);  // left (+90 deg) is scanned a quarter turn before
  EXPECT_NEAR(t[2], 0.025, 1e-7);   // right, a quarter turn after
  EXPECT_NEAR(t[3], -0.05, 1e-6);   // just left of behind: the start of the sweep
  EXPECT_NEAR(t[4], 0.05, 1e-6);    // just right of behind: the end
  cfg.clockwise = false;
  cfg.reference_azimuth = kPi / 2;
  const std::vector<float> u = azimuth_times(pts, cfg);
  EXPECT_NEAR(u[1], 0.0, 1e-7);
  EXPECT_NEAR(u[0], -0.025, 1e-7);  // counter-clockwise: forward comes a quarter turn before left
}

// Largest distance of world-frame points to the scene's surfaces.
double max_surface_distance(const testing::Scene& scene, const SE3& T, const std::vector<Vec3>& pts) {
  double worst = 0.0;
  for (const Vec3& p : pts) worst = std::max(worst, scene.surface_distance(T * p));
  return worst;
}

TEST(Deskew, ConstantTwistMovesPointsToTheStampPose) {
  const testing::Scene scene = testing::street_scene(200.0);
  // Constant twist: 10 m/s forward, 0.5 rad/s yaw, 0.1 rad/s roll (LiDAR frame).
  Vec6 xi;
  xi << 10.0, 0.5, 0.2, 0.1, 0.0, 0.5;
  const SE3 T0(SO3::rot_z(0.1), Vec3(2.0, 0.5, 0.0));
  const auto pose = [&](double t) { return T0 * SE3::exp(t * xi); };
  LidarModel lidar;
  lidar.columns = 360;
  PointCloud sweep = cast_sweep(scene, lidar, 0.0, pose);
  ASSERT_GT(sweep.size(), 5000U);
  // Before: points taken as if captured at the stamp are up to v T / 2 = 0.5 m off.
  EXPECT_GT(max_surface_distance(scene, T0, sweep.points), 0.3);
  const SweepMotion motion = SweepMotion::constant_twist(xi, -0.05, 0.05, 100);
  EXPECT_LT((motion.at(0.03).matrix() - SE3::exp(0.03 * xi).matrix()).norm(), 1e-6);
  motion.apply(sweep.points, sweep.time);
  // After: on the surfaces to 1 mm (grid interpolation and float times).
  EXPECT_LT(max_surface_distance(scene, T0, sweep.points), 1e-3);
}

TEST(Deskew, ImuMotionMovesPointsToTheStampPose) {
  const testing::Scene scene = testing::street_scene(200.0);
  AnalyticTrajectory traj;
  traj.v0 = Vec3(8.0, 0.0, 0.0);
  traj.yaw_rate = 0.8;
  traj.rpy_amp = Vec3(0.05, 0.05, 0.4);
  traj.rpy_freq = Vec3(6.0, 5.0, 3.0);  // vibration-like: the twist is not constant
  const SE3 T_body_lidar(SO3::rot_z(0.02), Vec3(0.3, 0.0, 0.8));
  const double stamp = 2.0;
  const auto lidar_pose = [&](double t) { return traj.pose(t) * T_body_lidar; };
  LidarModel lidar;
  lidar.columns = 360;
  PointCloud sweep = cast_sweep(scene, lidar, stamp, lidar_pose);
  ImuBuffer imu;
  const ImuBiasEstimate bias{Vec3(0.1, -0.05, 0.02), Vec3(0.01, 0.0, -0.01)};
  for (int k = -100; k <= 100; ++k) ASSERT_FALSE(imu.push(traj.imu(stamp + 0.001 * k, bias)));
  NavState x = traj.state(stamp);
  x.bias = bias;
  const SweepMotion motion =
      SweepMotion::from_imu(imu, stamp, x, traj.gravity, T_body_lidar, -0.05, 0.05, 100);
  // The motion equals the trajectory's relative poses (1 kHz IMU: micrometres).
  for (const double t : {-0.05, -0.02, 0.01, 0.05}) {
    const SE3 truth = lidar_pose(stamp).inverse() * lidar_pose(stamp + t);
    EXPECT_LT((motion.at(t).matrix() - truth.matrix()).norm(), 1e-5) << t;
  }
  EXPECT_GT(max_surface_distance(scene, lidar_pose(stamp), sweep.points), 0.2);
  motion.apply(sweep.points, sweep.time);
  EXPECT_LT(max_surface_distance(scene, lidar_pose(stamp), sweep.points), 1e-3);
}

TEST(Deskew, IdentityMotionLeavesPoints) {
  std::vector<Vec3> pts = {Vec3(1, 2, 3)};
  const std::vector<float> t = {0.02F};
  SweepMotion().apply(pts, t);
  EXPECT_EQ(pts[0], Vec3(1, 2, 3));
}

TEST(Deskew, ConfigValidation) {
  DeskewConfig cfg;
  cfg.scan_period = 0.0;
  EXPECT_THROW(cfg.validate(), ConfigError);
}

}  // namespace
}  // namespace liotrack
