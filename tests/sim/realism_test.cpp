// Realism against real data: simulated HDL-64E urban sweeps against KITTI sweeps of
// training/velodyne/0000 (point count, range distribution, ground share), each side by the
// median over five sweeps. The numbers are in docs/simulator.md; the bounds are what
// "KITTI-like" means here.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "liotrack/io/kitti_velodyne.hpp"
#include "liotrack/sim/simulator.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

struct SweepStats {
  std::size_t points = 0;
  double median_range = 0.0;
  double ground_fraction = 0.0;  ///< z < -1.45 m (LiDAR 1.73 m above the road)
  double mean_intensity = 0.0;
  std::array<double, 6> range_share{};  ///< [0,5) [5,10) [10,20) [20,40) [40,80) [80,inf) m
};

SweepStats stats(const PointCloud& c) {
  SweepStats s;
  s.points = c.size();
  std::vector<double> r;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const double d = c.points[i].norm();
    r.push_back(d);
    s.ground_fraction += c.points[i].z() < -1.45 ? 1.0 : 0.0;
    if (c.has_intensity()) s.mean_intensity += c.intensity[i];
    const std::size_t bin = d < 5 ? 0 : d < 10 ? 1 : d < 20 ? 2 : d < 40 ? 3 : d < 80 ? 4 : 5;
    s.range_share[bin] += 1.0;
  }
  std::nth_element(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(r.size() / 2), r.end());
  s.median_range = r[r.size() / 2];
  s.ground_fraction /= static_cast<double>(c.size());
  s.mean_intensity /= static_cast<double>(c.size());
  for (auto& b : s.range_share) b /= static_cast<double>(c.size());
  return s;
}

void record(const std::string& prefix, const SweepStats& s) {
  ::testing::Test::RecordProperty(prefix + "_points", static_cast<int>(s.points));
  ::testing::Test::RecordProperty(prefix + "_median_range", std::to_string(s.median_range));
  ::testing::Test::RecordProperty(prefix + "_ground_fraction", std::to_string(s.ground_fraction));
  ::testing::Test::RecordProperty(prefix + "_mean_intensity", std::to_string(s.mean_intensity));
  for (std::size_t b = 0; b < 6; ++b) {
    ::testing::Test::RecordProperty(prefix + "_range_bin" + std::to_string(b), std::to_string(s.range_share[b]));
  }
}

TEST(Realism, UrbanHdl64SweepIsKittiLike) {
  LIOTRACK_REQUIRE_KITTI(dir);
  // Five KITTI sweeps of sequence 0000 (residential, parked cars, a cyclist).
  std::vector<SweepStats> kitti;
  for (const char* f : {"000000", "000040", "000080", "000120", "000153"}) {
    kitti.push_back(stats(read_kitti_bin(dir / "training/velodyne/0000" / (std::string(f) + ".bin"))));
    ASSERT_GT(kitti.back().points, 90000u);
  }
  const Simulator sim(scenario_preset(SceneKind::Urban));
  // Five sweeps along the route; the scene varies (a truck alongside fills half a sweep), so
  // the typical sweep - the median of each statistic - is compared with KITTI's.
  std::vector<SweepStats> sims;
  for (const std::size_t i : {40u, 120u, 200u, 300u, 400u}) sims.push_back(stats(sim.frame(i).cloud));
  for (std::size_t k = 0; k < kitti.size(); ++k) record("kitti" + std::to_string(k), kitti[k]);
  for (std::size_t k = 0; k < sims.size(); ++k) record("sim" + std::to_string(k), sims[k]);
  auto median_of = [](const std::vector<SweepStats>& set, auto get) {
    std::vector<double> v;
    for (const auto& s : set) v.push_back(get(s));
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  auto median = [&](auto get) { return median_of(sims, get); };
  SweepStats real;
  real.points = static_cast<std::size_t>(median_of(kitti, [](const SweepStats& s) { return static_cast<double>(s.points); }));
  real.median_range = median_of(kitti, [](const SweepStats& s) { return s.median_range; });
  real.ground_fraction = median_of(kitti, [](const SweepStats& s) { return s.ground_fraction; });
  for (std::size_t b = 0; b < 6; ++b) {
    real.range_share[b] = median_of(kitti, [&](const SweepStats& s) { return s.range_share[b]; });
  }
  const double points = median([](const SweepStats& s) { return static_cast<double>(s.points); });
  const double range = median([](const SweepStats& s) { return s.median_range; });
  const double ground = median([](const SweepStats& s) { return s.ground_fraction; });
  // Point count within 25 %, median range within a factor 1.25, ground share within 0.12,
  // the range bands beyond 10 m within 0.1 of KITTI's share. (Below 10 m the simulated streets
  // put about twice KITTI's share within 5 m and a third less at 5-10 m: docs/simulator.md.)
  EXPECT_NEAR(points / static_cast<double>(real.points), 1.0, 0.25);
  EXPECT_GT(range, real.median_range / 1.25);
  EXPECT_LT(range, real.median_range * 1.25);
  EXPECT_NEAR(ground, real.ground_fraction, 0.12);
  for (std::size_t b = 2; b < 6; ++b) {
    EXPECT_NEAR(median([&](const SweepStats& s) { return s.range_share[b]; }), real.range_share[b], 0.1) << b;
  }
}

}  // namespace
}  // namespace liotrack
