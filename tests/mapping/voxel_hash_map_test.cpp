// VoxelHashMap against brute force: k-nearest queries, the per-voxel bound, removal of far
// voxels and flat memory over a long synthetic run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

#include "liotrack/core/errors.hpp"
#include "liotrack/mapping/voxel_hash_map.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

using liotrack::testing::rng;

std::vector<Vec3> random_points(std::size_t n, const Vec3& lo, const Vec3& hi) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> pts(n);
  for (auto& p : pts) {
    for (int a = 0; a < 3; ++a) p[a] = lo[a] + u(rng()) * (hi[a] - lo[a]);
  }
  return pts;
}

std::tuple<int, int, int> key_of(const Vec3& p, double s) {
  return {static_cast<int>(std::floor(p.x() / s)), static_cast<int>(std::floor(p.y() / s)),
          static_cast<int>(std::floor(p.z() / s))};
}

TEST(VoxelHashMap, KnnEqualsBruteForce) {
  VoxelHashMapConfig cfg;
  cfg.voxel_size = 0.5;
  cfg.max_points_per_voxel = 1000;  // keep everything so that brute force sees the same set
  VoxelHashMap map(cfg);
  // Points in float precision, as the map stores them, so that distances compare exactly.
  std::vector<Vec3> pts = random_points(20000, Vec3(-5, -5, -2), Vec3(5, 5, 2));
  for (auto& p : pts) p = p.cast<float>().cast<double>();
  map.insert(pts);
  ASSERT_EQ(map.num_points(), pts.size());

  std::vector<MapNeighbor> out(10);
  const auto queries = random_points(300, Vec3(-6, -6, -3), Vec3(6, 6, 3));
  for (const double range : {0.1, 0.3, 0.5}) {
    for (const std::size_t k : {1UL, 5UL, 10UL}) {
      for (const Vec3& q : queries) {
        const std::size_t n = map.knn(q, k, range, out);
        std::vector<double> d2;
        for (const Vec3& p : pts) {
          const double d = (p.cast<float>() - q.cast<float>()).squaredNorm();
          if (d <= range * range) d2.push_back(d);
        }
        std::sort(d2.begin(), d2.end());
        ASSERT_EQ(n, std::min(k, d2.size())) << "range " << range << " k " << k;
        for (std::size_t i = 0; i < n; ++i) {
          EXPECT_NEAR(out[i].distance2, d2[i], 1e-9);
          EXPECT_NEAR((out[i].point - q).squaredNorm(), d2[i], 1e-5);
        }
      }
    }
  }
}

TEST(VoxelHashMap, BoundedPointsPerVoxelAndSpacing) {
  VoxelHashMapConfig cfg;
  cfg.voxel_size = 1.0;
  cfg.max_points_per_voxel = 7;
  cfg.min_point_distance = 0.1;
  VoxelHashMap map(cfg);
  const auto pts = random_points(50000, Vec3(0, 0, 0), Vec3(4, 3, 2));  // 24 voxels
  map.insert(pts);
  EXPECT_EQ(map.num_voxels(), 24U);
  EXPECT_EQ(map.num_points(), 24U * 7U);  // dense input: every voxel fills up
  std::map<std::tuple<int, int, int>, std::vector<Vec3>> per_voxel;
  for (const Vec3& p : map.points()) per_voxel[key_of(p, 1.0)].push_back(p);
  EXPECT_EQ(per_voxel.size(), 24U);
  for (const auto& [key, v] : per_voxel) {
    EXPECT_LE(v.size(), 7U);
    for (std::size_t i = 0; i < v.size(); ++i) {
      for (std::size_t j = i + 1; j < v.size(); ++j) EXPECT_GE((v[i] - v[j]).norm(), 0.1 - 1e-6);
    }
  }
  // The first points to arrive are kept: a second insert changes nothing.
  map.insert(pts);
  EXPECT_EQ(map.num_points(), 24U * 7U);
}

TEST(VoxelHashMap, IgnoresNonFinitePoints) {
  VoxelHashMap map;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Vec3> pts = {Vec3(nan, 0, 0), Vec3(0, inf, 0), Vec3(0.5, 0.5, 0.5)};
  map.insert(pts);
  EXPECT_EQ(map.num_points(), 1U);
  std::vector<MapNeighbor> out(3);
  EXPECT_EQ(map.knn(Vec3(nan, 0, 0), 3, 1.0, out), 0U);
}

TEST(VoxelHashMap, RemovesFarVoxels) {
  VoxelHashMapConfig cfg;
  cfg.voxel_size = 1.0;
  cfg.max_points_per_voxel = 1000;
  cfg.max_distance = 10.0;
  VoxelHashMap map(cfg);
  const auto pts = random_points(20000, Vec3(-30, -30, -1), Vec3(30, 30, 1));
  map.insert(pts);
  const Vec3 origin(7.3, -2.1, 0.2);
  map.remove_far(origin);
  // Brute force: a point survives when the centre of its voxel is within 10 m.
  std::size_t expected = 0;
  for (const Vec3& p : pts) {
    const auto [x, y, z] = key_of(p, 1.0);
    const Vec3 c(x + 0.5, y + 0.5, z + 0.5);
    expected += (c - origin).norm() <= 10.0 ? 1 : 0;
  }
  EXPECT_EQ(map.num_points(), expected);
  for (const Vec3& p : map.points()) EXPECT_LE((p - origin).norm(), 10.0 + std::sqrt(3.0) / 2 + 1e-6);
  // Queries only see surviving points.
  std::vector<MapNeighbor> out(1);
  EXPECT_EQ(map.knn(Vec3(-25, 25, 0), 1, 1.0, out), 0U);
}

TEST(VoxelHashMap, MemoryStaysFlatOverALongRun) {
  VoxelHashMapConfig cfg;
  cfg.voxel_size = 1.0;
  cfg.max_points_per_voxel = 20;
  cfg.max_distance = 30.0;
  VoxelHashMap map(cfg);
  std::size_t peak_after_warmup = 0;
  std::size_t max_voxels = 0;
  // 3000 sweeps of a sensor driving 1 m a sweep through a corridor of random points.
  for (int i = 0; i < 3000; ++i) {
    const Vec3 origin(i * 1.0, 0.0, 0.0);
    const auto sweep = random_points(400, origin + Vec3(-40, -10, -2), origin + Vec3(40, 10, 2));
    map.update(sweep, origin);
    max_voxels = std::max(max_voxels, map.num_voxels());
    if (i == 200) peak_after_warmup = map.memory_bytes();
    if (i > 200) {
      ASSERT_LE(map.memory_bytes(), peak_after_warmup * 3 / 2) << "sweep " << i;
    }
  }
  // Bound: voxels within 30 m + half a diagonal of the corridor's 20 x 4 m section.
  EXPECT_LE(max_voxels, static_cast<std::size_t>(2 * 31 * 21 * 5));
  for (const Vec3& p : map.points()) EXPECT_LE((p - Vec3(2999, 0, 0)).norm(), 31.0);
}

TEST(VoxelHashMap, ConfigValidation) {
  VoxelHashMapConfig cfg;
  cfg.voxel_size = 0.0;
  EXPECT_THROW(cfg.validate(), ConfigError);
  cfg = {};
  cfg.max_points_per_voxel = 0;
  try {
    VoxelHashMap map(cfg);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "max_points_per_voxel");
  }
}

}  // namespace
}  // namespace liotrack
