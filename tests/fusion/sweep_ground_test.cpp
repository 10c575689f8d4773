// SweepMerger and ground removal.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "liotrack/fusion/ground_removal.hpp"
#include "liotrack/fusion/sweep_merger.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

TEST(SweepMerger, StaticPointsLineUpAfterMotionCompensation) {
  // A static landmark seen from two poses of a moving, turning platform.
  const Vec3 landmark_world(20.0, 5.0, 1.0);
  const SE3 T0 = SE3::from_xyz_yaw(Vec3(0, 0, 0), 0.0);
  const SE3 T1 = SE3(SO3::from_rpy(0.05, -0.03, 0.2), Vec3(1.5, 0.3, 0.1));
  SweepMerger m;  // M = 2
  m.add({T0.inverse() * landmark_world}, T0, 0.0);
  m.add({T1.inverse() * landmark_world, Vec3(1, 2, 3)}, T1, 0.1);
  const MergedSweeps out = m.merged();
  ASSERT_EQ(out.points.size(), 3u);
  EXPECT_EQ(out.num_sweeps, 2u);
  // Newest first, then the older sweep; both copies of the landmark coincide in the newest frame.
  EXPECT_TRUE(out.points[0].isApprox(T1.inverse() * landmark_world, 1e-12));
  EXPECT_TRUE(out.points[2].isApprox(T1.inverse() * landmark_world, 1e-12));
  EXPECT_TRUE(out.points[1].isApprox(Vec3(1, 2, 3), 1e-12));
  EXPECT_FLOAT_EQ(out.age[0], 0.0f);
  EXPECT_NEAR(out.age[2], 0.1f, 1e-6);
  EXPECT_EQ(out.source[2], 0u);
  EXPECT_EQ(out.source[1], 1u);
}

TEST(SweepMerger, KeepsMSweepsDropsOldOnesAndClearsOnTimeJumps) {
  SweepMergerConfig cfg;
  cfg.num_sweeps = 2;
  cfg.max_age = 0.35;
  SweepMerger m(cfg);
  std::vector<std::string> warnings;
  const WarningSink sink = [&](const std::string& w) { warnings.push_back(w); };
  m.add({Vec3(0, 0, 0)}, SE3(), 0.0, sink);
  m.add({Vec3(1, 0, 0)}, SE3(), 0.1, sink);
  m.add({Vec3(2, 0, 0)}, SE3(), 0.2, sink);
  EXPECT_EQ(m.size(), 2u);  // M = 2
  EXPECT_EQ(m.merged().points.size(), 2u);
  m.add({Vec3(3, 0, 0)}, SE3(), 1.0, sink);  // 0.8 s gap: the older sweep is not merged
  EXPECT_EQ(m.size(), 1u);
  EXPECT_TRUE(warnings.empty());
  m.add({Vec3(4, 0, 0)}, SE3(), 0.5, sink);  // back in time
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("time jump"), std::string::npos);
  EXPECT_EQ(m.size(), 1u);
  EXPECT_TRUE(m.merged().points[0].isApprox(Vec3(4, 0, 0)));
  m.add({Vec3(5, 0, 0)}, SE3(), std::numeric_limits<double>::quiet_NaN(), sink);
  EXPECT_EQ(m.size(), 0u);
  EXPECT_TRUE(m.merged().points.empty());
  SweepMergerConfig bad;
  bad.num_sweeps = 0;
  EXPECT_THROW(SweepMerger{bad}, ConfigError);
}

TEST(GroundRemoval, HeightBandByHand) {
  GroundRemovalConfig cfg;
  cfg.method = GroundMethod::HeightBand;
  cfg.sensor_height = 2.0;
  cfg.margin = 0.3;
  cfg.max_height = 3.0;
  // NED: up = -z; sensor at d = -2 (2 m above the water at d = 0).
  const Vec3 sensor(0, 0, -2);
  const Vec3 up(0, 0, -1);
  const std::vector<Vec3> pts = {{5, 0, 0.0}, {5, 0, -0.29}, {5, 0, -0.31}, {5, 0, -2.9}, {5, 0, -3.1}};
  const GroundPlane g = estimate_ground(pts, sensor, up, cfg);
  EXPECT_FALSE(g.fitted);
  EXPECT_NEAR(g.height(Vec3(0, 0, 0)), 0.0, 1e-12);
  EXPECT_NEAR(g.height(Vec3(0, 0, -1)), 1.0, 1e-12);
  EXPECT_EQ(remove_ground(pts, g, cfg), (std::vector<std::uint32_t>{2, 3}));
  cfg.method = GroundMethod::None;
  EXPECT_EQ(remove_ground(pts, g, cfg).size(), pts.size());
}

TEST(GroundRemoval, PlaneFitFollowsATiltedRoadAndFallsBackWithoutGround) {
  // A road rising 5 % along x, 0.2 m higher than expected, plus a car-sized box of points on it.
  GroundRemovalConfig cfg;
  cfg.method = GroundMethod::PlaneFit;
  cfg.sensor_height = 1.73;
  cfg.margin = 0.2;
  cfg.band = 0.6;
  std::normal_distribution<double> noise(0.0, 0.02);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> pts;
  auto road_z = [](double x) { return -1.73 + 0.2 + 0.05 * (x - 10.0); };
  for (int i = 0; i < 400; ++i) {
    const double x = 6.0 + 8.0 * u(testing::rng());
    const double y = -2.0 + 4.0 * u(testing::rng());
    pts.emplace_back(x, y, road_z(x) + noise(testing::rng()));
  }
  const std::size_t n_road = pts.size();
  for (int i = 0; i < 300; ++i) {
    const double x = 9.0 + 4.0 * u(testing::rng());
    pts.emplace_back(x, -0.9, road_z(x) + 0.3 + 1.2 * u(testing::rng()));
  }
  const GroundPlane g = estimate_ground(pts, Vec3::Zero(), Vec3::UnitZ(), cfg);
  ASSERT_TRUE(g.fitted);
  EXPECT_NEAR(g.height(Vec3(10.0, 0.0, road_z(10.0))), 0.0, 0.03);
  EXPECT_NEAR(std::atan(-g.normal.x() / g.normal.z()), std::atan(0.05), 0.01);
  const auto kept = remove_ground(pts, g, cfg);
  std::size_t road_kept = 0;
  std::size_t car_kept = 0;
  for (const auto i : kept) (i < n_road ? road_kept : car_kept)++;
  EXPECT_EQ(road_kept, 0u);       // 0.02 m noise is far below the 0.2 m margin
  EXPECT_GE(car_kept, 295u);      // car points are >= 0.3 m above the road
  // The expected plane alone (height band) keeps road points, as the road is 0.2 m too high
  // at x = 10 and rises: this is what the fit fixes.
  cfg.method = GroundMethod::HeightBand;
  const auto band_kept = remove_ground(pts, estimate_ground(pts, Vec3::Zero(), Vec3::UnitZ(), cfg), cfg);
  EXPECT_GT(band_kept.size(), kept.size() + 50);
  // No ground points in the band: the fit falls back to the expected plane.
  cfg.method = GroundMethod::PlaneFit;
  const std::vector<Vec3> only_car(pts.begin() + static_cast<long>(n_road), pts.end());
  EXPECT_FALSE(estimate_ground(only_car, Vec3(0, 0, 3), Vec3::UnitZ(), cfg).fitted);
  GroundRemovalConfig bad;
  bad.max_tilt = 95.0;
  EXPECT_THROW(bad.validate(), ConfigError);
}

}  // namespace
}  // namespace liotrack
