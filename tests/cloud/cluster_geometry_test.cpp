#include "liotrack/cloud/cluster_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

#include "testing/testing.hpp"

namespace liotrack {
namespace {


Vec2 dir(double a) { return {std::cos(a), std::sin(a)}; }

// Points every `step` m along the segment a -> b (both ends included), with Gaussian noise.
void add_segment(std::vector<Vec2>& pts, const Vec2& a, const Vec2& b, double step, double sigma) {
  std::normal_distribution<double> n(0.0, sigma);
  const int m = static_cast<int>(std::round((b - a).norm() / step));
  for (int k = 0; k <= m; ++k) {
    const Vec2 p = a + (b - a) * (static_cast<double>(k) / m);
    pts.push_back(sigma > 0.0 ? Vec2(p + Vec2(n(testing::rng()), n(testing::rng()))) : p);
  }
}

// The rectangle (centre c, heading h, l x w) as seen from the origin: the two sides that meet
// at the corner nearest the sensor.
std::vector<Vec2> visible_l(const Vec2& c, double h, double l, double w, double sigma) {
  const Vec2 e1 = dir(h);
  const Vec2 e2(-e1.y(), e1.x());
  Vec2 corner = c;
  double best = std::numeric_limits<double>::infinity();
  double s1 = 0.0;
  double s2 = 0.0;
  for (double a : {-1.0, 1.0}) {
    for (double b : {-1.0, 1.0}) {
      const Vec2 q = c + a * 0.5 * l * e1 + b * 0.5 * w * e2;
      if (q.norm() < best) {
        best = q.norm();
        corner = q;
        s1 = a;
        s2 = b;
      }
    }
  }
  std::vector<Vec2> pts;
  add_segment(pts, corner, corner - s1 * l * e1, 0.04, sigma);  // the long side
  add_segment(pts, corner, corner - s2 * w * e2, 0.04, sigma);  // the short side
  return pts;
}

std::vector<Vec2> outline(const Vec2& c, double h, double l, double w) {
  const Vec2 a = 0.5 * l * dir(h);
  const Vec2 b = 0.5 * w * dir(h + 0.5 * std::numbers::pi);
  std::vector<Vec2> pts;
  add_segment(pts, c + a + b, c - a + b, 0.1, 0.0);
  add_segment(pts, c - a + b, c - a - b, 0.1, 0.0);
  add_segment(pts, c - a - b, c + a - b, 0.1, 0.0);
  add_segment(pts, c + a - b, c + a + b, 0.1, 0.0);
  return pts;
}

void expect_convention(const OrientedRect& r) {
  EXPECT_GT(r.heading, -0.5 * std::numbers::pi);
  EXPECT_LE(r.heading, 0.5 * std::numbers::pi);
  EXPECT_GE(r.length, r.width);
}

TEST(LShapeFit, NoisyVisibleLGivesHeadingAndExtents) {
  // sigma 0.02 m: the extents grow by the noise at both ends (~3 sigma each) and by the
  // heading quantisation (<= 0.5 deg over 4.5 m = 0.04 m): 0.15 m tolerance.
  for (double h : {0.3, 1.2, -0.7, 2.5, 0.0, 0.5 * std::numbers::pi}) {
    for (const Vec2& c : {Vec2(12.0, 4.0), Vec2(-8.0, 15.0), Vec2(5.0, -20.0)}) {
      const auto pts = visible_l(c, h, 4.5, 1.8, 0.02);
      const OrientedRect r = lshape_fit(pts);
      expect_convention(r);
      EXPECT_LT(std::abs(angle_diff_mod_pi(r.heading, h)), 2.0 * kDeg) << "h " << h;
      EXPECT_NEAR(r.length, 4.5, 0.15);
      EXPECT_NEAR(r.width, 1.8, 0.15);
      EXPECT_LT((r.center - c).norm(), 0.15);
    }
  }
}

TEST(ClusterGeometry, FullOutlineAllMethods) {
  const Vec2 c(3.0, -2.0);
  const double h = 0.3;
  const auto pts = outline(c, h, 4.0, 2.0);
  // The outline is symmetric about its axes: PCA and the minimum-area rectangle are exact.
  for (const OrientedRect& r : {pca_rect(pts), min_area_rect(pts)}) {
    expect_convention(r);
    EXPECT_NEAR(angle_diff_mod_pi(r.heading, h), 0.0, 1e-9);
    EXPECT_NEAR(r.length, 4.0, 1e-9);
    EXPECT_NEAR(r.width, 2.0, 1e-9);
    EXPECT_LT((r.center - c).norm(), 1e-9);
  }
  const OrientedRect l = lshape_fit(pts);  // 1-degree grid: within half a step
  EXPECT_LE(std::abs(angle_diff_mod_pi(l.heading, h)), 0.5 * kDeg + 1e-12);
  EXPECT_NEAR(l.length, 4.0, 4.0 * (1.0 - std::cos(0.5 * kDeg)) + 2.0 * std::sin(0.5 * kDeg));
  EXPECT_NEAR(centroid(pts).x(), c.x(), 1e-9);
}

TEST(ClusterGeometry, LineAndCollinearPoints) {
  std::vector<Vec2> line;
  add_segment(line, Vec2(1.0, 1.0), Vec2(1.0, 1.0) + 3.0 * dir(0.7), 0.1, 0.0);
  for (const OrientedRect& r : {pca_rect(line), min_area_rect(line)}) {
    EXPECT_NEAR(r.heading, 0.7, 1e-9);
    EXPECT_NEAR(r.length, 3.0, 1e-9);
    EXPECT_NEAR(r.width, 0.0, 1e-9);
  }
  const OrientedRect l = lshape_fit(line);
  EXPECT_LE(std::abs(angle_diff_mod_pi(l.heading, 0.7)), 0.5 * kDeg + 1e-12);
  EXPECT_LE(l.width, 3.0 * std::sin(0.5 * kDeg) + 1e-9);
  // Vertical line: heading +pi/2 (the end of the (-pi/2, pi/2] range), three collinear points.
  const std::vector<Vec2> vertical{{2.0, 0.0}, {2.0, 5.0}, {2.0, 1.0}};
  for (const OrientedRect& r : {pca_rect(vertical), min_area_rect(vertical), lshape_fit(vertical)}) {
    EXPECT_NEAR(r.heading, 0.5 * std::numbers::pi, 1e-9);
    EXPECT_NEAR(r.length, 5.0, 1e-9);
    EXPECT_NEAR(r.width, 0.0, 1e-9);
    EXPECT_NEAR((r.center - Vec2(2.0, 2.5)).norm(), 0.0, 1e-9);
  }
}

TEST(ClusterGeometry, SinglePointAndDuplicates) {
  const std::vector<Vec2> one{{4.0, -1.0}};
  const std::vector<Vec2> same(5, Vec2(4.0, -1.0));
  for (const auto* pts : {&one, &same}) {
    for (const OrientedRect& r : {pca_rect(*pts), min_area_rect(*pts), lshape_fit(*pts)}) {
      EXPECT_EQ(r.center, Vec2(4.0, -1.0));
      EXPECT_EQ(r.heading, 0.0);
      EXPECT_EQ(r.length, 0.0);
      EXPECT_EQ(r.width, 0.0);
    }
  }
}

TEST(ClusterGeometry, EmptyAndNonFiniteInputThrow) {
  const std::vector<Vec2> empty;
  EXPECT_THROW((void)centroid(empty), std::invalid_argument);
  EXPECT_THROW((void)pca_rect(empty), std::invalid_argument);
  EXPECT_THROW((void)min_area_rect(empty), std::invalid_argument);
  EXPECT_THROW((void)lshape_fit(empty), std::invalid_argument);
  const std::vector<Vec2> bad{{0.0, 0.0}, {std::nan(""), 1.0}};
  EXPECT_THROW((void)pca_rect(bad), std::invalid_argument);
  EXPECT_THROW((void)min_area_rect(bad), std::invalid_argument);
  EXPECT_THROW((void)lshape_fit(bad), std::invalid_argument);
}

TEST(ClusterGeometry, MinAreaRectMatchesFineAngleSweep) {
  // Brute force: the smallest axis-aligned box over headings every 0.001 deg. The optimum is
  // at most that sweep's minimum, and no heading beats it.
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<Vec2> pts(30);
    for (auto& p : pts) p = {u(testing::rng()), 0.4 * u(testing::rng())};
    const OrientedRect r = min_area_rect(pts);
    expect_convention(r);
    double sweep_min = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 90000; ++k) {
      const double t = k * 0.001 * kDeg;
      const Vec2 e1 = dir(t);
      const Vec2 e2(-e1.y(), e1.x());
      double lo1 = 1e9, hi1 = -1e9, lo2 = 1e9, hi2 = -1e9;
      for (const auto& p : pts) {
        lo1 = std::min(lo1, p.dot(e1));
        hi1 = std::max(hi1, p.dot(e1));
        lo2 = std::min(lo2, p.dot(e2));
        hi2 = std::max(hi2, p.dot(e2));
      }
      sweep_min = std::min(sweep_min, (hi1 - lo1) * (hi2 - lo2));
    }
    EXPECT_LE(r.area(), sweep_min + 1e-12);
    EXPECT_GT(r.area(), sweep_min * (1.0 - 1e-4));
    // Every point inside the rectangle.
    const Vec2 e1 = dir(r.heading);
    const Vec2 e2(-e1.y(), e1.x());
    for (const auto& p : pts) {
      EXPECT_LE(std::abs((p - r.center).dot(e1)), 0.5 * r.length + 1e-9);
      EXPECT_LE(std::abs((p - r.center).dot(e2)), 0.5 * r.width + 1e-9);
    }
  }
}

TEST(ClusterGeometry, CornersByHand) {
  OrientedRect r;
  r.center = {1.0, 2.0};
  r.heading = 0.5 * std::numbers::pi;
  r.length = 4.0;
  r.width = 2.0;
  const auto c = r.corners();
  EXPECT_NEAR((c[0] - Vec2(0.0, 4.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((c[1] - Vec2(0.0, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((c[2] - Vec2(2.0, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((c[3] - Vec2(2.0, 4.0)).norm(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.area(), 8.0);
}

TEST(ClusterGeometry, BevPointsSelectsXy) {
  const std::vector<Vec3> pts{{1.0, 2.0, 3.0}, {4.0, 5.0, 6.0}};
  const std::vector<std::size_t> idx{1};
  EXPECT_EQ(bev_points(pts, idx), (std::vector<Vec2>{{4.0, 5.0}}));
  EXPECT_EQ(bev_points(pts).size(), 2U);
  const std::vector<std::size_t> bad{2};
  EXPECT_THROW((void)bev_points(pts, bad), std::invalid_argument);
}

TEST(LShapeConfig, ValidateNamesTheField) {
  LShapeConfig c;
  EXPECT_NO_THROW(c.validate());
  c.angle_step = 0.0;
  try {
    c.validate();
    ADD_FAILURE() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "angle_step");
  }
  c = LShapeConfig{};
  c.min_distance = -1.0;
  try {
    c.validate();
    ADD_FAILURE() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "min_distance");
  }
}

}  // namespace
}  // namespace liotrack
