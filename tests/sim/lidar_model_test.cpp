// LiDAR model: static geometry is the same from every pose, per-point times and rings follow
// the scan pattern, the return count on flat ground is the hand-computed one, and range
// noise and dropouts reproduce their configuration.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "liotrack/sim/lidar_model.hpp"
#include "liotrack/sim/scenario_config.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

World test_world() {
  World w;
  GroundModel g;
  g.z0 = 0.0;
  g.slope = Vec2(0.01, 0.0);
  g.waves = {{0.03, Vec2(0.5, 0.3), 0.2}};
  w.scene.ground = g;
  Primitive wall;
  wall.center = Vec3(12, 0, 2);
  wall.half_size = Vec3(0.3, 8, 3);
  wall.yaw = 0.3;
  wall.semantic = Semantic::Building;
  wall.reflectivity = 0.5f;
  Primitive pole;
  pole.kind = PrimitiveKind::Cylinder;
  pole.center = Vec3(-4, 5, 3);
  pole.half_size = Vec3(0.2, 0.2, 3.5);
  pole.semantic = Semantic::Pole;
  Primitive tree;
  tree.kind = PrimitiveKind::Foliage;
  tree.center = Vec3(-6, -7, 3.5);
  tree.half_size = Vec3(2.5, 2.5, 2);
  tree.fill = 0.12f;
  tree.semantic = Semantic::Vegetation;
  tree.reflectivity = 0.5f;
  w.scene.primitives = {wall, pole, tree};
  w.scene.seed = 4;
  w.scene.build();
  return w;
}

LidarConfig clean_config() {
  LidarConfig c = lidar_preset("vlp16");
  c.range_noise = 0.0;
  c.dropout = 0.0;
  c.intensity_noise = 0.0;
  c.azimuth_steps = 900;
  return c;
}

TEST(LidarModel, StaticPointIsTheSameFromAnotherPose) {
  const World w = test_world();
  const LidarModel lidar(clean_config());
  const SE3 A = SE3(SO3::from_rpy(0.02, -0.03, 0.4), Vec3(0.5, -1.0, 1.8));
  const SE3 B = SE3(SO3::from_rpy(-0.05, 0.01, -1.2), Vec3(3.0, 2.0, 2.1));
  const PointCloud a = lidar.render(w, [&](double) { return A; }, 0.0, 0.1, 0.1, 1);
  ASSERT_GT(a.size(), 5000u);
  int checked = 0;
  int same = 0;
  std::array<int, 16> by_semantic{};
  for (std::size_t i = 0; i < a.size(); i += 7) {
    const Vec3 p = A * a.points[i];
    const Vec3 o = B.translation();
    const double dist = (p - o).norm();
    const auto h = w.cast(o, (p - o) / dist, dist + 1.0, {});
    ASSERT_TRUE(h);                       // the surface is there from B too ...
    ASSERT_LE(h->t, dist + 1e-6);         // ... and nothing is seen behind it
    ++checked;
    if (std::abs(h->t - dist) < 1e-6) {   // unless occluded from B, it is the same point
      ++same;
      ++by_semantic[static_cast<std::size_t>(a.semantic[i])];
    }
  }
  EXPECT_GT(same, checked * 6 / 10);
  EXPECT_GT(by_semantic[static_cast<std::size_t>(Semantic::Ground)], 100);
  EXPECT_GT(by_semantic[static_cast<std::size_t>(Semantic::Building)], 20);
  EXPECT_GT(by_semantic[static_cast<std::size_t>(Semantic::Vegetation)], 5);
}

TEST(LidarModel, MovingSensorPointsLieOnTheSurfacesAtTheirOwnTimes) {
  // The sensor moves at 15 m/s and turns at 0.5 rad/s during the sweep: every point, placed in
  // the world with the pose at its own capture time, lies on the static surface it hit.
  const World w = test_world();
  const LidarModel lidar(clean_config());
  auto pose = [](double t) { return SE3(SO3::rot_z(0.5 * t), Vec3(15.0 * t - 2.0, 0.3 * t, 1.75)); };
  const double t0 = 0.3;
  const double stamp = 0.4;
  const PointCloud c = lidar.render(w, pose, t0, 0.1, stamp, 2);
  ASSERT_TRUE(c.has_time());
  double max_err = 0.0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    ASSERT_GE(c.time[i], -0.1f - 1e-6f);
    ASSERT_LE(c.time[i], 1e-6f);
    const SE3 T = pose(stamp + static_cast<double>(c.time[i]));
    const Vec3 o = T.translation();
    const Vec3 p = T * c.points[i];
    const double dist = (p - o).norm();
    const auto h = w.cast(o, (p - o) / dist, dist + 1.0, {});
    ASSERT_TRUE(h);
    max_err = std::max(max_err, std::abs(h->t - dist));
  }
  // float time stamps (~1e-8 s) and float storage only.
  EXPECT_LT(max_err, 2e-3);
}

TEST(LidarModel, RingsTimesAndAzimuthsFollowTheScanPattern) {
  const World w = test_world();
  const LidarConfig cfg = clean_config();
  const LidarModel lidar(cfg);
  const SE3 A = SE3::from_translation(Vec3(0, 0, 1.8));
  const PointCloud c = lidar.render(w, [&](double) { return A; }, 0.0, 0.1, 0.1, 3);
  const auto elev = cfg.elevation_table();
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Vec3& p = c.points[i];
    const double e = std::atan2(p.z(), std::hypot(p.x(), p.y())) * 180.0 / std::numbers::pi;
    EXPECT_NEAR(e, elev[c.ring[i]], 1e-4);
    // Column from the capture time; its azimuth is clockwise from behind.
    const double frac = (static_cast<double>(c.time[i]) + 0.1) / 0.1;
    const int k = static_cast<int>(std::floor(frac * cfg.azimuth_steps));
    const double az = std::atan2(p.y(), p.x());
    EXPECT_NEAR(std::remainder(az - lidar.column_azimuth(k), 2 * std::numbers::pi), 0.0, 1e-4) << i;
  }
}

TEST(LidarModel, FlatGroundReturnCountIsHandComputed) {
  // Flat ground 1.8 m below: a downward beam at elevation e returns at r = 1.8 / sin(-e) when
  // r <= max_range * sqrt(rho (0.5 + 0.5 sin(-e)) / reference), in every column.
  World w;
  GroundModel g;
  g.reflectivity = 0.2f;
  w.scene.ground = g;
  w.scene.build();
  LidarConfig cfg = clean_config();
  cfg.elevations = {-15, -10, -5, -3, -2, -1, -0.5, -0.2, 0.5, 1, 2, 3, 5, 7, 9, 11};
  const LidarModel lidar(cfg);
  std::size_t expected = 0;
  for (double e : cfg.elevations) {
    if (e >= 0) continue;
    const double s = std::sin(-e * std::numbers::pi / 180);
    const double r = 1.8 / s;
    const double limit = cfg.max_range * std::sqrt(std::min(1.0, 0.2 * (0.5 + 0.5 * s) / cfg.reference_reflectivity));
    if (r <= limit && r <= cfg.max_range) expected += static_cast<std::size_t>(cfg.azimuth_steps);
  }
  const PointCloud c = lidar.render(w, [](double) { return SE3::from_translation(Vec3(0, 0, 1.8)); }, 0.0, 0.1, 0.1, 1);
  EXPECT_EQ(c.size(), expected);
  EXPECT_GT(expected, 0u);
  for (const auto s : c.semantic) EXPECT_EQ(s, Semantic::Ground);
}

TEST(LidarModel, RangeNoiseAndDropoutMatchTheConfig) {
  LidarConfig cfg = clean_config();
  cfg.range_noise = 0.03;
  cfg.dropout = 0.1;
  const LidarModel lidar(cfg);
  // A closed room of six walls around the sensor: every ray returns.
  World room;
  for (int a = 0; a < 3; ++a) {
    for (const double s : {-1.0, 1.0}) {
      Primitive p;
      p.center = Vec3::Zero();
      p.center[a] = s * 20.5;
      p.half_size = Vec3::Constant(21.0);
      p.half_size[a] = 0.5;
      p.reflectivity = 1.0f;
      room.scene.primitives.push_back(p);
    }
  }
  room.scene.build();
  const SE3 pose = SE3::from_translation(Vec3(0.3, -0.2, 0.1));
  const PointCloud noisy = lidar.render(room, [&](double) { return pose; }, 0.0, 0.1, 0.1, 11);
  LidarConfig clean = cfg;
  clean.range_noise = 0.0;
  clean.dropout = 0.0;
  const PointCloud ref = LidarModel(clean).render(room, [&](double) { return pose; }, 0.0, 0.1, 0.1, 11);
  const std::size_t rays = static_cast<std::size_t>(cfg.azimuth_steps) * 16;
  ASSERT_EQ(ref.size(), rays);
  // Dropout: binomial(14400, 0.1) -> sigma 0.0025; 4 sigma.
  EXPECT_NEAR(1.0 - static_cast<double>(noisy.size()) / rays, 0.1, 0.01);
  // Range noise: the true range along each noisy point's ray, from a clean cast.
  double sum2 = 0.0;
  for (std::size_t i = 0; i < noisy.size(); ++i) {
    const Vec3 d = noisy.points[i].normalized();
    const auto h = room.cast(pose.translation(), pose.so3() * d, 100.0, {});
    ASSERT_TRUE(h);
    const double e = noisy.points[i].norm() - h->t;
    sum2 += e * e;
  }
  // ~13000 draws: std within ~1.3 % at 2 sigma (float storage adds < 1e-5 m).
  EXPECT_NEAR(std::sqrt(sum2 / noisy.size()), 0.03, 0.03 * 0.03);
}

TEST(LidarConfig, ValidatesFields) {
  LidarConfig c = lidar_preset("vlp16");
  c.elevations.pop_back();
  try {
    c.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "lidar.elevations");
  }
  EXPECT_THROW(lidar_preset("hdl32"), ConfigError);
  EXPECT_EQ(hdl64e_elevations().size(), 64u);
  EXPECT_NEAR(hdl64e_elevations().front(), -24.33, 1e-12);
  EXPECT_NEAR(hdl64e_elevations().back(), 2.0, 1e-12);
  EXPECT_EQ(lidar_preset("helios32").elevation_table().size(), 32u);
}

}  // namespace
}  // namespace liotrack
