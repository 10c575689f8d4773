// RangeImage against brute force: pixel indices worked out by hand, the per-pixel minimum, the
// window and the azimuth wrap, and the config checks.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <random>

#include "liotrack/core/errors.hpp"
#include "liotrack/mapping/range_image.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

constexpr double kRad = std::numbers::pi / 180.0;

Vec3 direction(double azimuth_deg, double elevation_deg, double range) {
  const double a = azimuth_deg * kRad;
  const double e = elevation_deg * kRad;
  return range * Vec3(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
}

TEST(RangeImage, PixelsOfHandPickedDirections) {
  RangeImageConfig c;  // 0.5 x 0.5 deg, elevation [-30, 20): 720 x 100
  const RangeImage img(c, {});
  EXPECT_EQ(img.cols(), 720);
  EXPECT_EQ(img.rows(), 100);
  // Azimuth 0.2 deg: column floor(180.2 / 0.5) = 360; elevation -1.2 deg: row floor(28.8 / 0.5) = 57.
  auto px = img.pixel(direction(0.2, -1.2, 10.0));
  ASSERT_TRUE(px);
  EXPECT_EQ(px->col, 360);
  EXPECT_EQ(px->row, 57);
  // Azimuth -179.9 deg: column 0; azimuth 179.9: column 719; elevation 19.9: the last row.
  px = img.pixel(direction(-179.9, 19.9, 5.0));
  ASSERT_TRUE(px);
  EXPECT_EQ(px->col, 0);
  EXPECT_EQ(px->row, 99);
  px = img.pixel(direction(179.9, -29.9, 5.0));
  ASSERT_TRUE(px);
  EXPECT_EQ(px->col, 719);
  EXPECT_EQ(px->row, 0);
  // Outside the elevation span, at the origin, NaN: no pixel.
  EXPECT_FALSE(img.pixel(direction(10.0, 25.0, 5.0)));
  EXPECT_FALSE(img.pixel(direction(10.0, -31.0, 5.0)));
  EXPECT_FALSE(img.pixel(Vec3::Zero()));
  EXPECT_FALSE(img.pixel(Vec3(std::nan(""), 1.0, 0.0)));
  // A span that is not a whole number of rows: [-10, 10.3) in 1-deg rows, 21 rows; 10.4 deg
  // (inside the last row's extent, beyond max_elevation) has no pixel, 10.2 deg is row 20.
  RangeImageConfig odd;
  odd.elevation_step = 1.0;
  odd.min_elevation = -10.0;
  odd.max_elevation = 10.3;
  const RangeImage o(odd, {});
  EXPECT_EQ(o.rows(), 21);
  EXPECT_FALSE(o.pixel(direction(0.0, 10.4, 5.0)));
  ASSERT_TRUE(o.pixel(direction(0.0, 10.2, 5.0)));
  EXPECT_EQ(o.pixel(direction(0.0, 10.2, 5.0))->row, 20);
}

TEST(RangeImage, MinRangeEqualsBruteForce) {
  RangeImageConfig c;
  c.azimuth_step = 2.0;
  c.elevation_step = 1.5;
  c.min_elevation = -20.0;
  c.max_elevation = 10.0;
  c.min_range = 0.5;
  std::uniform_real_distribution<double> az(-180.0, 180.0);
  std::uniform_real_distribution<double> el(-25.0, 15.0);
  std::uniform_real_distribution<double> rr(0.1, 80.0);
  std::vector<Vec3> pts;
  for (int i = 0; i < 20000; ++i) pts.push_back(direction(az(testing::rng()), el(testing::rng()), rr(testing::rng())));
  const RangeImage img(c, pts);
  // Brute force: the minimum range of the stored points per (row, col) computed independently.
  std::map<std::pair<int, int>, double> best;
  for (const Vec3& p : pts) {
    const double r = p.norm();
    if (r < c.min_range) continue;
    const double e = std::atan2(p.z(), std::hypot(p.x(), p.y())) / kRad;
    if (e < c.min_elevation || e >= c.max_elevation) continue;
    const int row = static_cast<int>(std::floor((e - c.min_elevation) / c.elevation_step));
    const int col = static_cast<int>(std::floor((std::atan2(p.y(), p.x()) / kRad + 180.0) / c.azimuth_step)) % 180;
    auto [it, fresh] = best.try_emplace({row, col}, r);
    if (!fresh) it->second = std::min(it->second, r);
  }
  int filled = 0;
  for (int row = 0; row < img.rows(); ++row) {
    for (int col = 0; col < img.cols(); ++col) {
      const auto it = best.find({row, col});
      if (it == best.end()) {
        EXPECT_TRUE(std::isinf(img.at({row, col})));
      } else {
        EXPECT_NEAR(img.at({row, col}), it->second, 1e-4);
        ++filled;
      }
    }
  }
  EXPECT_GT(filled, 3000);
  // min_range(q, 1) is the minimum over the 3 x 3 pixels around q's pixel (columns wrap).
  for (int i = 0; i < 200; ++i) {
    const Vec3 q = direction(az(testing::rng()), el(testing::rng()) * 0.5, 10.0);
    const auto px = img.pixel(q);
    if (!px) continue;
    double expect = std::numeric_limits<double>::infinity();
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        const int row = px->row + dr;
        if (row < 0 || row >= img.rows()) continue;
        const int col = (px->col + dc + img.cols()) % img.cols();
        const auto it = best.find({row, col});
        if (it != best.end()) expect = std::min(expect, it->second);
      }
    }
    if (std::isinf(expect)) {
      EXPECT_TRUE(std::isinf(img.min_range(q, 1)));
    } else {
      EXPECT_NEAR(img.min_range(q, 1), expect, 1e-4);
    }
    EXPECT_EQ(img.min_range(q, 0), img.at(*px));
  }
}

TEST(RangeImage, WindowWrapsAcrossTheBackwardAzimuth) {
  RangeImageConfig c;
  const Vec3 behind = direction(179.9, 0.1, 7.0);  // last column
  const RangeImage img(c, std::vector<Vec3>{behind});
  EXPECT_TRUE(std::isinf(img.min_range(direction(-179.9, 0.1, 1.0), 0)));
  EXPECT_NEAR(img.min_range(direction(-179.9, 0.1, 1.0), 1), 7.0, 1e-5);
  // Points closer than min_range (the platform) are left out.
  const RangeImage near(c, std::vector<Vec3>{direction(30.0, 0.0, 0.5)});
  EXPECT_TRUE(std::isinf(near.min_range(direction(30.0, 0.0, 3.0))));
}

TEST(RangeImage, RejectsBadConfigs) {
  const auto bad = [](auto edit, const char* field) {
    RangeImageConfig c;
    edit(c);
    try {
      const RangeImage img(c, {});
      ADD_FAILURE() << "accepted " << field;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  bad([](RangeImageConfig& c) { c.azimuth_step = 0.0; }, "azimuth_step");
  bad([](RangeImageConfig& c) { c.elevation_step = std::nan(""); }, "elevation_step");
  bad([](RangeImageConfig& c) { c.max_elevation = c.min_elevation; }, "max_elevation");
  bad([](RangeImageConfig& c) { c.min_elevation = -91.0; }, "min_elevation");
  bad([](RangeImageConfig& c) { c.min_range = -1.0; }, "min_range");
}

}  // namespace
}  // namespace liotrack
