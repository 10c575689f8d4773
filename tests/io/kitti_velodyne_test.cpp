// KITTI .bin sweeps: reader/writer, bad input, and the derived per-point time and ring,
// checked on hand-built sweeps and on the real sweeps of tracking sequence 0000.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <numbers>

#include "liotrack/core/errors.hpp"
#include "liotrack/io/kitti_velodyne.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

namespace fs = std::filesystem;

std::string bin_bytes(const std::vector<std::array<float, 4>>& pts) {
  std::string s(pts.size() * 16, '\0');
  for (std::size_t i = 0; i < pts.size(); ++i) std::memcpy(s.data() + 16 * i, pts[i].data(), 16);
  return s;
}

TEST(KittiBin, RoundTripIsExactInFloat32) {
  const auto dir = testing::temp_dir();
  PointCloud c;
  std::uniform_real_distribution<double> u(-80.0, 80.0);
  for (int i = 0; i < 1000; ++i) {
    c.points.emplace_back(u(testing::rng()), u(testing::rng()), 0.1 * u(testing::rng()));
    c.intensity.push_back(static_cast<float>(i % 100) / 100.0f);
  }
  write_kitti_bin(dir / "a.bin", c);
  EXPECT_EQ(fs::file_size(dir / "a.bin"), 16000u);
  const PointCloud r = read_kitti_bin(dir / "a.bin");
  ASSERT_EQ(r.size(), c.size());
  for (std::size_t i = 0; i < c.size(); ++i) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(r.points[i][k], static_cast<double>(static_cast<float>(c.points[i][k])));
    EXPECT_EQ(r.intensity[i], c.intensity[i]);
  }
}

TEST(KittiBin, HandWrittenRecords) {
  const auto dir = testing::temp_dir();
  testing::write_file(dir / "h.bin", bin_bytes({{1.5f, -2.0f, 0.25f, 0.5f}, {0.0f, 0.0f, 0.0f, 0.0f}}));
  const PointCloud r = read_kitti_bin(dir / "h.bin");
  ASSERT_EQ(r.size(), 2u);  // the all-zero record is kept by the reader
  EXPECT_EQ(r.points[0], Vec3(1.5, -2.0, 0.25));
  EXPECT_EQ(r.intensity[0], 0.5f);
  EXPECT_FALSE(r.has_time());
  EXPECT_FALSE(r.has_ring());
}

TEST(KittiBin, TruncatedFileIsAnInputError) {
  const auto dir = testing::temp_dir();
  std::string bytes = bin_bytes({{1, 2, 3, 0.5f}, {4, 5, 6, 0.5f}});
  bytes.resize(bytes.size() - 5);
  testing::write_file(dir / "t.bin", bytes);
  try {
    (void)read_kitti_bin(dir / "t.bin");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), (dir / "t.bin").string());
    EXPECT_NE(e.reason().find("truncated"), std::string::npos) << e.what();
  }
}

TEST(KittiBin, MissingFileIsAnInputError) {
  EXPECT_THROW((void)read_kitti_bin(testing::temp_dir() / "nope.bin"), InputError);
}

TEST(KittiBin, NonFinitePointsAreDroppedWithOneWarning) {
  const auto dir = testing::temp_dir();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  testing::write_file(dir / "n.bin", bin_bytes({{1, 2, 3, 0.1f}, {nan, 0, 0, 0.2f}, {4, 5, 6, 0.3f},
                                                 {0, inf, 0, 0.4f}, {7, 8, 9, nan}, {1, 1, 1, 0.6f}}));
  std::vector<std::string> warnings;
  const PointCloud r = read_kitti_bin(dir / "n.bin", [&](const std::string& w) { warnings.push_back(w); });
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r.points[1], Vec3(4, 5, 6));
  EXPECT_EQ(r.intensity[2], 0.6f);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("dropped 3 of 6"), std::string::npos) << warnings[0];
}

// A sweep in KITTI order: rings top to bottom, each from azimuth 0 counter-clockwise to 360.
PointCloud synthetic_sweep(int rings, int per_ring) {
  PointCloud c;
  for (int r = 0; r < rings; ++r) {
    const double el = (2.0 - 0.4 * r) * kPi / 180.0;
    for (int k = 0; k < per_ring; ++k) {
      const double az = 2.0 * kPi * (k + 0.5) / per_ring;  // (0, 2 pi)
      c.points.emplace_back(10.0 * std::cos(el) * std::cos(az), 10.0 * std::cos(el) * std::sin(az), 10.0 * std::sin(el));
    }
  }
  return c;
}

TEST(KittiSweep, TimeFollowsAHandComputedClockwiseSpin) {
  // Forward = stamp (t = 0); clockwise from above, so the left (+90 deg) was scanned a quarter
  // turn before the stamp: t = -T/4 = -0.025 s; the right (-90 deg) after: +0.025 s; just left
  // of behind (+179 deg): -179/360 T = -0.0497222 s.
  PointCloud c;
  c.points = {{10, 0, 0}, {0, 10, 0}, {0, -10, 0}, {-10, 10 * std::tan(kPi / 180.0), 0}, {-10, -1e-9, 0}};
  derive_kitti_time_ring(c);
  ASSERT_TRUE(c.has_time());
  EXPECT_NEAR(c.time[0], 0.0, 1e-7);
  EXPECT_NEAR(c.time[1], -0.025, 1e-7);
  EXPECT_NEAR(c.time[2], 0.025, 1e-7);
  EXPECT_NEAR(c.time[3], -179.0 / 360.0 * 0.1, 1e-7);
  EXPECT_NEAR(c.time[4], 0.05, 1e-7);
  KittiSweepConfig ccw;
  ccw.clockwise = false;
  ccw.sweep_period = 0.2;
  derive_kitti_time_ring(c, ccw);
  EXPECT_NEAR(c.time[1], 0.05, 1e-7);
  EXPECT_NEAR(c.time[2], -0.05, 1e-7);
}

TEST(KittiSweep, RingsFromThePointOrder) {
  PointCloud c = synthetic_sweep(5, 200);
  KittiSweepConfig cfg;
  cfg.num_rings = 5;
  const auto res = derive_kitti_time_ring(c, cfg);
  EXPECT_EQ(res.rings_found, 5u);
  for (std::size_t i = 0; i < c.size(); ++i) EXPECT_EQ(c.ring[i], 4 - i / 200) << i;  // top block = ring 4
  for (float t : c.time) {
    EXPECT_GE(t, -0.05f);
    EXPECT_LE(t, 0.05f);
  }
}

TEST(KittiSweep, ShortBlocksAndOriginPointsJoinTheirNeighbours) {
  // Between the two rings, 3 stray points at 100-102 deg (a block of its own by the azimuth
  // drops around it, too short for a laser); after the last ring, 3 points overrunning 360 deg
  // and the all-zero record that ends KITTI sweeps.
  PointCloud c = synthetic_sweep(2, 100);
  std::vector<Vec3> pts(c.points.begin(), c.points.begin() + 100);
  for (double deg : {100.0, 101.0, 102.0}) pts.emplace_back(10 * std::cos(deg * kPi / 180), 10 * std::sin(deg * kPi / 180), 0.3);
  pts.insert(pts.end(), c.points.begin() + 100, c.points.end());
  pts.emplace_back(10, 0.01, -0.3);
  pts.emplace_back(10, 0.02, -0.3);
  pts.emplace_back(10, 0.03, -0.3);
  pts.emplace_back(0, 0, 0);
  c.points = pts;
  KittiSweepConfig cfg;
  cfg.num_rings = 2;
  const auto res = derive_kitti_time_ring(c, cfg);
  EXPECT_EQ(res.rings_found, 2u);
  EXPECT_EQ(res.origin_points, 1u);
  for (std::size_t i = 0; i < 103; ++i) EXPECT_EQ(c.ring[i], 1) << i;
  for (std::size_t i = 103; i < c.size(); ++i) EXPECT_EQ(c.ring[i], 0) << i;
  EXPECT_EQ(c.time.back(), 0.0f);
  EXPECT_NEAR(c.time[100], -100.0 / 360.0 * 0.1, 1e-7);
}

TEST(KittiSweep, BadConfigIsAConfigError) {
  PointCloud c = synthetic_sweep(1, 10);
  KittiSweepConfig cfg;
  cfg.sweep_period = 0.0;
  try {
    derive_kitti_time_ring(c, cfg);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "sweep_period");
  }
}

// ---- Real sweeps of sequence 0000 ----

fs::path sweep_file(const fs::path& kitti, int i) {
  char name[16];
  std::snprintf(name, sizeof(name), "%06d.bin", i);
  return kitti / "training" / "velodyne" / "0000" / name;
}

TEST(KittiSweepReal, EverySweepReadsWith120kPointsAnd64Rings) {
  LIOTRACK_REQUIRE_KITTI(kitti);
  std::vector<std::size_t> sizes;
  for (int i = 0; i < 154; ++i) {
    std::vector<std::string> warnings;
    PointCloud c = read_kitti_bin(sweep_file(kitti, i), [&](const std::string& w) { warnings.push_back(w); });
    EXPECT_TRUE(warnings.empty());
    sizes.push_back(c.size());
    EXPECT_EQ(c.points.back(), Vec3::Zero()) << "every sweep ends with one all-zero record, frame " << i;
    const auto res = derive_kitti_time_ring(c);
    EXPECT_EQ(res.origin_points, 1u);
    // The last sweep stops in the middle of laser block 53 (98532 points): 53 blocks.
    EXPECT_EQ(res.rings_found, i == 153 ? 53u : 64u) << "frame " << i;
  }
  std::sort(sizes.begin(), sizes.end());
  EXPECT_GT(sizes[77], 120000u);
  EXPECT_LT(sizes[77], 125000u);
  EXPECT_EQ(sizes.front(), 98533u);  // frame 153
  EXPECT_GT(sizes[1], 115000u);
}

TEST(KittiSweepReal, RingElevationsDecreaseFromTopToBottom) {
  LIOTRACK_REQUIRE_KITTI(kitti);
  PointCloud c = read_kitti_bin(sweep_file(kitti, 50));
  derive_kitti_time_ring(c);
  std::vector<std::vector<double>> el(64);
  for (std::size_t i = 0; i + 1 < c.size(); ++i) {
    const Vec3& p = c.points[i];
    const double r = std::hypot(p.x(), p.y());
    if (r > 3.0) el[c.ring[i]].push_back(std::atan2(p.z(), r) * 180.0 / kPi);
  }
  double prev = -90.0;
  for (int r = 0; r < 64; ++r) {
    ASSERT_GT(el[static_cast<std::size_t>(r)].size(), 300u) << r;
    auto& v = el[static_cast<std::size_t>(r)];
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    const double med = v[v.size() / 2];
    EXPECT_GT(med, prev + 0.2) << "ring " << r;  // adjacent lasers are 0.33-0.5 deg apart
    prev = med;
  }
  EXPECT_NEAR(prev, 2.5, 0.3);  // the top laser
}

// The sweeps are motion-compensated: consecutive points across the rear azimuth (180 deg),
// where the scan of a revolution starts and ends, are as continuous as any neighbours. Without
// compensation the ~4.5 m/s ego motion would put a 0.45 m step there.
TEST(KittiSweepReal, NoDiscontinuityBehindTheCar) {
  LIOTRACK_REQUIRE_KITTI(kitti);
  std::vector<double> seam;
  std::vector<double> control;
  for (int f = 30; f < 154; f += 6) {
    PointCloud c = read_kitti_bin(sweep_file(kitti, f));
    derive_kitti_time_ring(c);
    for (std::size_t i = 3; i + 1 < c.size(); ++i) {
      if (c.ring[i] != c.ring[i - 1] || c.ring[i] < 24) continue;  // the upper 40 lasers see structure behind
      const double a0 = std::atan2(c.points[i - 1].y(), c.points[i - 1].x());
      const double a1 = std::atan2(c.points[i].y(), c.points[i].x());
      if (!(a0 > 0.0 && a0 > 3.1 && a1 < -3.1)) continue;  // crossing +pi -> -pi
      const double r0 = c.points[i - 1].head<2>().norm();
      const double r1 = c.points[i].head<2>().norm();
      const double r2 = c.points[i - 3].head<2>().norm();
      const double r3 = c.points[i - 2].head<2>().norm();
      if (r0 < 4.0 || std::abs(r1 - r0) > 1.5) continue;
      seam.push_back(std::abs(r1 - r0));
      control.push_back(std::abs(r3 - r2));
    }
  }
  ASSERT_GT(seam.size(), 300u);
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  std::cout << "[ measured ] " << seam.size() << " rear crossings: median |dr| " << median(seam)
            << " m; the steps two points earlier: " << median(control) << " m\n";
  EXPECT_LT(median(seam), 0.1);
  EXPECT_LT(median(seam), 2.0 * median(control) + 0.02);
}

}  // namespace
}  // namespace liotrack
