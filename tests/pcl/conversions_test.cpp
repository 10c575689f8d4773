#include "liotrack/pcl/conversions.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "testing/testing.hpp"

namespace liotrack {
namespace {

PointCloud random_cloud(std::size_t n) {
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  std::uniform_real_distribution<float> ui(0.0F, 1.0F);
  PointCloud c;
  for (std::size_t i = 0; i < n; ++i) {
    c.points.emplace_back(u(testing::rng()), u(testing::rng()), u(testing::rng()));
    c.intensity.push_back(ui(testing::rng()));
  }
  return c;
}

TEST(PclConversions, RoundTripXyzi) {
  const PointCloud c = random_cloud(500);
  const auto p = to_pcl(c);
  ASSERT_EQ(p.size(), c.size());
  EXPECT_EQ(p.width, 500U);
  EXPECT_EQ(p.height, 1U);
  EXPECT_TRUE(p.is_dense);
  const PointCloud back = from_pcl(p);
  ASSERT_EQ(back.size(), c.size());
  ASSERT_TRUE(back.has_intensity());
  for (std::size_t i = 0; i < c.size(); ++i) {
    // Float rounding: exactly the float nearest each coordinate.
    for (int d = 0; d < 3; ++d) EXPECT_EQ(back.points[i][d], static_cast<double>(static_cast<float>(c.points[i][d])));
    EXPECT_LE((back.points[i] - c.points[i]).norm(), 50.0 * std::sqrt(3.0) * 6e-8);
    EXPECT_EQ(back.intensity[i], c.intensity[i]);
  }
  // A second round trip is exact.
  const PointCloud again = from_pcl(to_pcl(back));
  EXPECT_EQ(again.points, back.points);
  EXPECT_EQ(again.intensity, back.intensity);
}

TEST(PclConversions, RoundTripXyzAndMissingIntensity) {
  PointCloud c = random_cloud(50);
  c.intensity.clear();
  c.ring.assign(50, 3);  // not representable in PCL: dropped
  const auto xyz = to_pcl_xyz(c);
  const PointCloud back = from_pcl(xyz);
  EXPECT_FALSE(back.has_intensity());
  EXPECT_FALSE(back.has_ring());
  for (std::size_t i = 0; i < c.size(); ++i) EXPECT_FLOAT_EQ(static_cast<float>(back.points[i].y()), xyz[i].y);
  const auto xyzi = to_pcl(c);
  for (const auto& p : xyzi) EXPECT_EQ(p.intensity, 0.0F);
}

TEST(PclConversions, NonFinitePointsKeepTheirIndexAndClearIsDense) {
  PointCloud c = random_cloud(5);
  c.points[2].x() = std::numeric_limits<double>::quiet_NaN();
  const auto p = to_pcl(c);
  EXPECT_FALSE(p.is_dense);
  ASSERT_EQ(p.size(), 5U);
  EXPECT_TRUE(std::isnan(p[2].x));
  EXPECT_TRUE(std::isnan(from_pcl(p).points[2].x()));
  EXPECT_TRUE(to_pcl_xyz(std::vector<Vec3>{}).empty());
}

TEST(PclConversions, InconsistentCloudThrows) {
  PointCloud c = random_cloud(5);
  c.intensity.pop_back();
  EXPECT_THROW((void)to_pcl(c), std::logic_error);
}

}  // namespace
}  // namespace liotrack
