#include "liotrack/detection/box_fitting.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

#include "testing/testing.hpp"

namespace liotrack {
namespace {


// The two sides of an upright box that face the sensor at the origin, as LiDAR returns: points
// every 5 cm along the visible sides, at heights `zs` above the ground z0, with Gaussian noise.
std::vector<Vec3> visible_sides(const Box3& b, double z0, std::initializer_list<double> zs, double sigma,
                                int* sides_seen = nullptr) {
  std::normal_distribution<double> n(0.0, sigma);
  const Vec2 c = b.center.head<2>();
  const Vec2 e1(std::cos(b.yaw), std::sin(b.yaw));
  const Vec2 e2(-e1.y(), e1.x());
  const double hl = 0.5 * b.length();
  const double hw = 0.5 * b.width();
  std::vector<Vec3> out;
  if (sides_seen) *sides_seen = 0;
  for (const double z : zs) {
    // Sides x = +-hl (normal e1) and y = +-hw (normal e2); a side is visible when its outward
    // normal points towards the sensor.
    for (const double s : {-1.0, 1.0}) {
      if ((s * e1).dot(-c - s * hl * e1) > 0.0) {
        if (sides_seen && z == *zs.begin()) ++*sides_seen;
        for (double t = -hw; t <= hw + 1e-9; t += 0.05) {
          const Vec2 p = c + s * hl * e1 + t * e2;
          out.emplace_back(p.x() + n(testing::rng()), p.y() + n(testing::rng()), z0 + z);
        }
      }
      if ((s * e2).dot(-c - s * hw * e2) > 0.0) {
        if (sides_seen && z == *zs.begin()) ++*sides_seen;
        for (double t = -hl; t <= hl + 1e-9; t += 0.05) {
          const Vec2 p = c + t * e1 + s * hw * e2;
          out.emplace_back(p.x() + n(testing::rng()), p.y() + n(testing::rng()), z0 + z);
        }
      }
    }
  }
  return out;
}

std::vector<float> heights_above(const std::vector<Vec3>& pts, double ground_z) {
  std::vector<float> h;
  for (const Vec3& p : pts) h.push_back(static_cast<float>(p.z() - ground_z));
  return h;
}

// Corner points of car-sized boxes with 2 cm noise, all around the sensor, both sides seen: the
// L-shape heading is within 2 degrees (modulo pi) and the completed box is where the car is.
TEST(BoxFitting, VisibleCornersOfACarGiveTheHeadingWithinTwoDegrees) {
  BoxFitConfig config;
  std::uniform_real_distribution<double> yaw(-std::numbers::pi, std::numbers::pi);
  std::uniform_real_distribution<double> az(-std::numbers::pi, std::numbers::pi);
  std::uniform_real_distribution<double> range(6.0, 30.0);
  int corners = 0;
  double worst_heading = 0.0;
  double worst_center = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    const double a = az(testing::rng());
    const double r = range(testing::rng());
    const Box3 truth{Vec3(r * std::cos(a), r * std::sin(a), -1.73 + 0.75), Vec3(4.4, 1.8, 1.5), yaw(testing::rng())};
    int sides = 0;
    const std::vector<Vec3> pts = visible_sides(truth, -1.73, {0.3, 0.7, 1.1, 1.45}, 0.02, &sides);
    if (sides < 2) continue;  // one face only: see RearFaceIsCompletedAwayFromTheSensor
    ++corners;
    const ClusterShape shape = cluster_shape(pts, heights_above(pts, -1.73), config);
    ASSERT_TRUE(shape.lshape) << trial;
    const double dh = std::abs(angle_diff_mod_pi(shape.rect.heading, truth.yaw));
    EXPECT_LE(dh, 2.0 * kDeg) << "trial " << trial;
    EXPECT_NEAR(shape.ground_z, -1.73, 1e-6);  // heights are stored as float
    EXPECT_NEAR(shape.height(), 1.45, 1e-6);
    EXPECT_EQ(shape.num_points, pts.size());
    const Box3 box = complete_box(shape, BoxPrior{});
    EXPECT_LE(std::abs(angle_diff_mod_pi(box.yaw, truth.yaw)), 2.0 * kDeg) << "trial " << trial;
    const double dc = (box.center.head<2>() - truth.center.head<2>()).norm();
    EXPECT_LT(dc, 0.15) << "trial " << trial;
    worst_heading = std::max(worst_heading, dh);
    worst_center = std::max(worst_center, dc);
  }
  EXPECT_GT(corners, 50);
  RecordProperty("worst_heading_deg", std::to_string(worst_heading / kDeg));
  RecordProperty("worst_center_m", std::to_string(worst_center));
}

// Only the rear of a car ahead (a 1.8 m face across the ray): the heading turns by 90 degrees,
// the length becomes the typical one and the box grows away from the sensor.
TEST(BoxFitting, RearFaceIsCompletedAwayFromTheSensor) {
  std::vector<Vec3> pts;
  for (int k = -18; k <= 18; ++k) {
    for (const double z : {0.4, 0.8, 1.2}) pts.emplace_back(12.0, 0.05 * k, -1.73 + z);
  }
  const ClusterShape shape = cluster_shape(pts, heights_above(pts, -1.73), BoxFitConfig{});
  EXPECT_NEAR(std::abs(shape.rect.heading), 0.5 * std::numbers::pi, 1e-6);
  const BoxPrior prior;  // typical 4.2 x 1.7, complete below 3.2 x 1.4, face up to 2.2
  const Box3 box = complete_box(shape, prior);
  EXPECT_NEAR(angle_diff_mod_pi(box.yaw, 0.0), 0.0, 1e-6);
  EXPECT_NEAR(box.length(), 4.2, 1e-9);
  EXPECT_NEAR(box.width(), 1.8, 1e-9);
  // The visible face is the near end: centre = 12 + 4.2 / 2 along x.
  EXPECT_NEAR(box.center.x(), 12.0 + 2.1, 1e-9);
  EXPECT_NEAR(box.center.y(), 0.0, 1e-9);
  EXPECT_NEAR(box.center.z(), -1.73 + 0.6, 1e-6);  // heights are stored as float
  EXPECT_NEAR(box.height(), 1.2, 1e-6);

  // The same face seen edge-on (along the ray, a side): no turn, the width grows away.
  std::vector<Vec3> side;
  for (int k = 0; k <= 40; ++k) side.emplace_back(10.0 + 0.05 * k, 3.0, -1.0);
  const ClusterShape s2 = cluster_shape(side, heights_above(side, -1.73), BoxFitConfig{});
  const Box3 b2 = complete_box(s2, prior);
  EXPECT_NEAR(angle_diff_mod_pi(b2.yaw, 0.0), 0.0, 1e-6);
  EXPECT_NEAR(b2.length(), 4.2, 1e-9);
  EXPECT_NEAR(b2.width(), 1.7, 1e-9);
  EXPECT_NEAR(b2.center.x(), 11.0 + 0.5 * (4.2 - 2.0), 1e-9);  // grows away along +x
  EXPECT_NEAR(b2.center.y(), 3.0 + 0.85, 1e-9);                // and away along +y
}

TEST(BoxFitting, SmallClustersUsePca) {
  std::vector<Vec3> pts;
  std::normal_distribution<double> n(0.0, 0.12);
  for (int k = 0; k < 60; ++k) pts.emplace_back(8.0 + n(testing::rng()), 2.0 + 0.5 * n(testing::rng()), -1.73 + 0.03 * k);
  const ClusterShape shape = cluster_shape(pts, heights_above(pts, -1.73), BoxFitConfig{});
  EXPECT_FALSE(shape.lshape);
  EXPECT_LE(std::abs(angle_diff_mod_pi(shape.rect.heading, 0.0)), 10.0 * kDeg);  // the wider spread is along x
  const Box3 v = visible_box(shape);
  EXPECT_NEAR(v.length(), shape.rect.length, 1e-12);
  EXPECT_NEAR(v.height(), shape.top_z + 1.73, 1e-9);
}

TEST(BoxFitting, GroundFromHeightsOrLowestPoint) {
  const std::vector<Vec3> pts{Vec3(5.0, 0.0, -1.0), Vec3(5.5, 0.0, -0.5), Vec3(5.0, 0.5, 0.0)};
  // Heights from planes that disagree a little: the ground is their mean.
  const std::vector<float> h{0.7f, 1.3f, 1.75f};
  const ClusterShape s = cluster_shape(pts, h, BoxFitConfig{});
  EXPECT_NEAR(s.ground_z, ((-1.0 - 0.7) + (-0.5 - 1.3) + (0.0 - 1.75)) / 3.0, 1e-6);
  EXPECT_NEAR(s.bottom_z, -1.0, 1e-12);
  EXPECT_NEAR(s.top_z, 0.0, 1e-12);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const ClusterShape unknown = cluster_shape(pts, std::vector<float>{nan, nan, nan}, BoxFitConfig{});
  EXPECT_NEAR(unknown.ground_z, -1.0, 1e-12);
  EXPECT_NEAR(unknown.clearance(), 0.0, 1e-12);
}

TEST(BoxFitting, BadInputThrows) {
  EXPECT_THROW((void)cluster_shape({}, {}, BoxFitConfig{}), std::invalid_argument);
  const std::vector<Vec3> one{Vec3(1.0, 2.0, 0.0)};
  EXPECT_THROW((void)cluster_shape(one, {}, BoxFitConfig{}), std::invalid_argument);
  const std::vector<Vec3> bad{Vec3(std::numeric_limits<double>::quiet_NaN(), 2.0, 0.0)};
  EXPECT_THROW((void)cluster_shape(bad, std::vector<float>{0.0f}, BoxFitConfig{}), std::invalid_argument);
  BoxFitConfig c;
  c.bev_cell = 0.0;
  try {
    c.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "bev_cell");
  }
  c = {};
  c.lshape.angle_step = 0.0;
  EXPECT_THROW(c.validate(), ConfigError);
}

}  // namespace
}  // namespace liotrack
