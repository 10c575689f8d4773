// GNSS: the ENU reference and world alignment by hand, and GNSS holding a LiDAR-only drive
// along a corridor where the LiDAR cannot see the motion.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <numbers>

#include "liotrack/odometry/gnss_reference.hpp"
#include "liotrack/odometry/lio_odometry.hpp"
#include "synthetic.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {


// ENU (m) to WGS84 near (lat0, lon0) with the ellipsoid's radii of curvature: second order in
// the distance, below 1 cm within 300 m.
GnssFix fix_at(const Vec3& enu, double t, double lat0 = 49.0, double lon0 = 8.4, double alt0 = 110.0) {
  constexpr double a = 6378137.0;
  constexpr double e2 = 6.69437999014e-3;
  const double s = std::sin(lat0 * kPi / 180.0);
  const double N = a / std::sqrt(1.0 - e2 * s * s);
  const double M = N * (1.0 - e2) / (1.0 - e2 * s * s);
  GnssFix f;
  f.t = t;
  f.latitude = lat0 + enu.y() / M * 180.0 / kPi;
  f.longitude = lon0 + enu.x() / (N * std::cos(lat0 * kPi / 180.0)) * 180.0 / kPi;
  f.altitude = alt0 + enu.z() + (enu.x() * enu.x() + enu.y() * enu.y()) / (2.0 * N);
  f.position_std = Vec3::Constant(0.1);
  return f;
}

TEST(GnssReference, MeasuresInEnuAndAlignsWithTheAttitude) {
  GnssReference ref;
  GnssFix bad = fix_at(Vec3::Zero(), 0.0);
  bad.latitude = std::nan("");
  std::string why;
  EXPECT_FALSE(ref.measure(bad, 1.0, &why));
  EXPECT_NE(why.find("non-finite"), std::string::npos);
  bad = fix_at(Vec3::Zero(), 0.0);
  bad.position_std = Vec3(0.1, 0.0, 0.1);
  EXPECT_FALSE(ref.measure(bad, 1.0));

  GnssFix f0 = fix_at(Vec3::Zero(), 0.0);
  f0.rpy = Vec3(0.0, 0.0, kPi / 2);  // heading north
  const auto m0 = ref.measure(f0, 2.0);
  ASSERT_TRUE(m0);
  EXPECT_LT(m0->p_enu.norm(), 1e-9);                  // the first fix is the origin
  EXPECT_NEAR(m0->covariance(0, 0), 0.04, 1e-12);     // (2 * 0.1 m)^2
  const auto m1 = ref.measure(fix_at(Vec3(30.0, -40.0, 2.0), 1.0), 1.0);
  ASSERT_TRUE(m1);
  EXPECT_LT((m1->p_enu - Vec3(30.0, -40.0, 2.0)).norm(), 0.01);
  // The IMU is at the world origin with identity attitude, the antenna 1 m ahead (x).
  ASSERT_TRUE(ref.align(*m0, SE3(), Vec3(1.0, 0.0, 0.0)));
  // World x (the IMU's forward) is north and the IMU sits 1 m south of the first fix, so the
  // fix 40 m south of it is at x = -39; 30 m east is world y = -30 (left of north is west).
  const Vec3 p = ref.position_world(*m1);
  EXPECT_NEAR(p.x(), -39.0, 0.01);
  EXPECT_NEAR(p.y(), -30.0, 0.01);
  EXPECT_NEAR(p.z(), 2.0, 0.01);
  EXPECT_FALSE(ref.align(*m1, SE3(), Vec3::Zero()));  // no attitude
}

TEST(GnssReference, NedAttitudeIsConverted) {
  GnssFix f = fix_at(Vec3::Zero(), 0.0);
  f.attitude_convention = AttitudeConvention::NedFrd;
  f.rpy = Vec3(0.0, 0.0, 0.0);  // NED yaw 0 = north, body x forward
  const SO3 R = fix_attitude_enu(f);
  EXPECT_LT((R * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-12);  // forward = north
  EXPECT_LT((R * Vec3::UnitZ() - Vec3::UnitZ()).norm(), 1e-12);  // FLU up = ENU up
}

TEST(LioOdometryGnss, HoldsALidarOnlyDriveAlongACorridor) {
  testing::SequenceSpec s;
  s.scene = testing::corridor_scene();
  s.trajectory.v0 = Vec3(3.0, 0.0, 0.0);
  s.trajectory.amp = Vec3(0.5, 0.3, 0.0);
  s.trajectory.rpy_amp = Vec3(0.0, 0.0, 0.05);
  s.frames = 40;
  s.imu_rate = 0.0;
  std::vector<Frame> frames = make_sequence(s);
  std::normal_distribution<double> n(0.0, 0.05);
  const SE3 T_enu_world(SO3::rot_z(0.3), Vec3(5, -2, 0));  // ENU of the simulated world
  for (Frame& f : frames) {
    const SE3 T_world_imu = s.trajectory.pose(f.stamp);
    const Vec3 noise(n(testing::rng()), n(testing::rng()), n(testing::rng()));
    GnssFix g = fix_at(T_enu_world * T_world_imu.translation() + noise, f.stamp);
    g.position_std = Vec3::Constant(0.05);
    g.rpy = (T_enu_world.so3() * T_world_imu.so3()).rpy();
    f.gnss.push_back(g);
  }
  Calibration calib;
  calib.T_lidar_imu = s.T_body_lidar.inverse();
  const auto final_error = [&](bool use_gnss, std::vector<std::string>& warnings) {
    OdometryConfig cfg;
    cfg.mode = OdometryMode::LidarOnly;
    cfg.use_gnss = use_gnss;
    LioOdometry odom(cfg, calib, [&](const std::string& w) { warnings.push_back(w); });
    SE3 est;
    for (const Frame& f : frames) est = odom.process(f).T_world_lidar;
    const SE3 gt = frames.front().T_world_lidar_gt->inverse() * *frames.back().T_world_lidar_gt;
    return (est.translation() - gt.translation()).norm();
  };
  std::vector<std::string> w0;
  std::vector<std::string> w1;
  const double without = final_error(false, w0);
  const double with = final_error(true, w1);
  // The corridor hides the motion along it: without GNSS the estimate falls behind; the
  // fixes (5 cm noise) bring it to within 0.15 m after 12 m.
  EXPECT_GT(without, 0.3);
  EXPECT_LT(with, 0.15);
  EXPECT_TRUE(std::any_of(w1.begin(), w1.end(), [](const std::string& w) { return w.find("degenerate") != std::string::npos; }));
}

// Five LiDAR-only sweeps, each with a fix at the origin (no attitude) `offset` s after its
// stamp; the warnings of the run.
std::vector<std::string> warnings_with_fixes(double offset) {
  std::vector<Frame> frames = make_sequence([] {
    testing::SequenceSpec s;
    s.frames = 5;
    s.imu_rate = 0.0;
    return s;
  }());
  for (Frame& f : frames) f.gnss.push_back(fix_at(Vec3::Zero(), f.stamp + offset));
  OdometryConfig cfg;
  cfg.mode = OdometryMode::LidarOnly;
  cfg.use_gnss = true;
  std::vector<std::string> warnings;
  LioOdometry odom(cfg, Calibration{}, [&](const std::string& w) { warnings.push_back(w); });
  for (const Frame& f : frames) (void)odom.process(f);
  return warnings;
}

std::ptrdiff_t count_with(const std::vector<std::string>& warnings, const char* what) {
  return std::count_if(warnings.begin(), warnings.end(),
                       [&](const std::string& w) { return w.find(what) != std::string::npos; });
}

TEST(LioOdometryGnss, FixesWithoutAttitudeAreNotUsedWithAWarning) {
  EXPECT_EQ(count_with(warnings_with_fixes(0.0), "carry no attitude"), 1);
}

// A fix taken farther from its sweep's stamp than gnss_max_time_offset (0.05 s) is not used,
// and the first one is reported (KITTI on scanner stamps delivers about half its fixes
// 0.1 s before the next sweep; docs/kitti.md).
TEST(LioOdometryGnss, AFixFarFromItsSweepIsNotUsedWithAWarning) {
  const std::vector<std::string> w = warnings_with_fixes(-0.08);
  EXPECT_EQ(count_with(w, "more than gnss_max_time_offset"), 1);
  // Not used at all: the attitude check is not reached either.
  EXPECT_EQ(count_with(w, "carry no attitude"), 0);
}

}  // namespace
}  // namespace liotrack
