// The IMU buffer (validation, interpolation, integration of intervals) and the static and
// dynamic initialisation against known gravity, biases and velocities.
#include <gtest/gtest.h>

#include "liotrack/odometry/imu_initializer.hpp"
#include "synthetic.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

using testing::AnalyticTrajectory;

TEST(ImuBuffer, RejectsBadSamplesWithAReason) {
  ImuBuffer b;
  EXPECT_FALSE(b.push({1.0, Vec3(0, 0, 9.8), Vec3::Zero()}));
  const auto dup = b.push({1.0, Vec3(0, 0, 9.8), Vec3::Zero()});
  ASSERT_TRUE(dup);
  EXPECT_NE(dup->find("not after"), std::string::npos);
  const auto nan = b.push({2.0, Vec3(std::nan(""), 0, 0), Vec3::Zero()});
  ASSERT_TRUE(nan);
  EXPECT_NE(nan->find("non-finite"), std::string::npos);
  EXPECT_EQ(b.size(), 1U);
}

TEST(ImuBuffer, InterpolatesHoldsAndFindsGaps) {
  ImuBuffer b;
  b.push({0.0, Vec3(0, 0, 0), Vec3(0, 0, 1)});
  b.push({1.0, Vec3(2, 0, 0), Vec3(0, 0, 3)});
  b.push({3.0, Vec3(2, 0, 0), Vec3(0, 0, 3)});
  EXPECT_NEAR(b.at(0.25).acc.x(), 0.5, 1e-12);
  EXPECT_NEAR(b.at(0.5).gyro.z(), 2.0, 1e-12);
  EXPECT_NEAR(b.at(-1.0).gyro.z(), 1.0, 1e-12);  // held before the first
  EXPECT_NEAR(b.at(9.0).acc.x(), 2.0, 1e-12);    // held after the last
  EXPECT_NEAR(b.max_gap(0.0, 3.0), 2.0, 1e-12);
  EXPECT_NEAR(b.max_gap(0.5, 0.9), 0.4, 1e-12);  // no sample inside
  EXPECT_NEAR(b.max_gap(0.5, 4.0), 2.0, 1e-12);
  b.discard_before(2.0);
  EXPECT_EQ(b.size(), 2U);  // keeps the sample at 1.0 for interpolation
  EXPECT_NEAR(b.front_time(), 1.0, 1e-12);
}

TEST(ImuBuffer, IntegrationEqualsTheTrapezoidOfTheSamples) {
  // Gyro rate linear in time (0 -> 1 rad/s about z over 1 s): the rotation is exactly 0.5 rad.
  ImuBuffer b;
  for (int k = 0; k <= 10; ++k) b.push({0.1 * k, Vec3(0, 0, 9.81), Vec3(0, 0, 0.1 * k)});
  ImuPreintegration pre;
  b.integrate(pre, 0.0, 1.0);
  EXPECT_NEAR(pre.delta_t(), 1.0, 1e-12);
  EXPECT_NEAR(pre.delta_R().log().z(), 0.5, 1e-12);
  // A sub-interval not aligned with the samples.
  ImuPreintegration part;
  b.integrate(part, 0.25, 0.75);
  EXPECT_NEAR(part.delta_R().log().z(), 0.5 * (0.75 * 0.75 - 0.25 * 0.25), 1e-12);
}

TEST(ImuInit, StaticStartRecoversGravityAndGyroBias) {
  const SO3 R_world_body = SO3::from_rpy(0.05, -0.1, 1.0);
  const Vec3 g(0, 0, -9.81);
  const Vec3 bg(0.003, -0.002, 0.001);
  ImuBuffer b;
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const Vec3 na(n(testing::rng()), n(testing::rng()), n(testing::rng()));
    const Vec3 ng(n(testing::rng()), n(testing::rng()), n(testing::rng()));
    b.push({0.01 * k, R_world_body.inverse() * (-g) + 0.02 * na, bg + 0.001 * ng});
  }
  const ImuStillness still = imu_stillness(b, 0.0, 2.0);
  EXPECT_EQ(still.samples, 200U);
  EXPECT_NEAR(still.acc_std, 0.02, 0.004);
  const ImuInitResult r = static_imu_init(b, 0.0, 2.0, R_world_body, 9.81);
  ASSERT_TRUE(r.success);
  EXPECT_TRUE(r.static_start);
  // Mean of 200 samples: noise / sqrt(200) = 1.4e-3 m/s^2 (1e-4 rad of tilt), 7e-5 rad/s.
  EXPECT_LT((r.gravity_world - g).norm(), 5e-3);
  EXPECT_LT((r.bias.gyro - bg).norm(), 3e-4);
}

TEST(ImuInit, DynamicStartRecoversGravityVelocityAndGyroBias) {
  AnalyticTrajectory traj;
  traj.yaw_rate = 0.3;
  // The world of the odometry is not gravity aligned: tilt the whole trajectory.
  const SE3 T_map_world(SO3::from_rpy(0.1, -0.05, 0.7), Vec3(1, 2, 3));
  const ImuBiasEstimate bias{Vec3::Zero(), Vec3(0.004, -0.003, 0.002)};
  ImuBuffer b;
  for (int k = 0; k <= 1200; ++k) b.push(traj.imu(0.001 * k, bias));
  std::vector<StampedPose> poses;
  for (int k = 0; k <= 10; ++k) poses.push_back({0.1 * k, T_map_world * traj.pose(0.1 * k)});
  const ImuInitResult r = dynamic_imu_init(poses, b, {}, 1.0, 0.2);
  ASSERT_TRUE(r.success) << r.reason;
  EXPECT_FALSE(r.static_start);
  const Vec3 g_map = T_map_world.so3() * traj.gravity;
  EXPECT_LT((r.gravity_world - g_map).norm(), 0.01);
  EXPECT_LT((r.bias.gyro - bias.gyro).norm(), 1e-4);
  ASSERT_EQ(r.velocities.size(), poses.size());
  for (std::size_t k = 0; k < poses.size(); ++k) {
    EXPECT_LT((r.velocities[k] - T_map_world.so3() * traj.velocity(0.1 * k)).norm(), 0.01) << k;
  }
}

TEST(ImuInit, DynamicStartFailsOnInconsistentPoses) {
  AnalyticTrajectory traj;
  ImuBuffer b;
  for (int k = 0; k <= 1200; ++k) b.push(traj.imu(0.001 * k));
  // Poses of another, much faster motion: gravity cannot be explained.
  std::vector<StampedPose> poses;
  for (int k = 0; k <= 10; ++k) {
    const double t = 0.1 * k;
    poses.push_back({t, SE3(traj.rotation(t), Vec3(30.0 * t * t, 0, 0))});
  }
  const ImuInitResult r = dynamic_imu_init(poses, b, {}, 1.0, 0.2);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.reason.find("|g|"), std::string::npos);
}

}  // namespace
}  // namespace liotrack
