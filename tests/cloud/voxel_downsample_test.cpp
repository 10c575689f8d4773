#include "liotrack/cloud/voxel_downsample.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <stdexcept>
#include <tuple>

#include "liotrack/cloud/voxel_key.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

using Key = std::tuple<long, long, long>;

Key reference_key(const Vec3& p, double voxel_size) {
  const double inv = 1.0 / voxel_size;
  return {static_cast<long>(std::floor(p.x() * inv)), static_cast<long>(std::floor(p.y() * inv)),
          static_cast<long>(std::floor(p.z() * inv))};
}

// Brute force: every point grouped by voxel in a std::map, voxels ordered by first point.
struct Reference {
  std::map<Key, std::vector<std::size_t>> members;
  std::vector<Key> order;  // first-occupied order
};

Reference reference(const std::vector<Vec3>& pts, double s) {
  Reference r;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!pts[i].allFinite()) continue;
    const Key k = reference_key(pts[i], s);
    auto& m = r.members[k];
    if (m.empty()) r.order.push_back(k);
    m.push_back(i);
  }
  return r;
}

std::vector<Vec3> random_cloud(std::size_t n, double extent) {
  std::uniform_real_distribution<double> u(-extent, extent);
  std::vector<Vec3> pts(n);
  for (auto& p : pts) p = {u(testing::rng()), u(testing::rng()), 0.2 * u(testing::rng())};
  return pts;
}

std::size_t argmin_distance(const std::vector<Vec3>& pts, const std::vector<std::size_t>& members,
                            const Vec3& target) {
  std::size_t best = members.front();
  for (std::size_t i : members) {
    if ((pts[i] - target).norm() < (pts[best] - target).norm()) best = i;
  }
  return best;
}

class VoxelDownsampleRandom : public ::testing::TestWithParam<double> {};

TEST_P(VoxelDownsampleRandom, FirstMatchesBruteForce) {
  const double s = GetParam();
  const auto pts = random_cloud(20000, 10.0);
  const Reference ref = reference(pts, s);
  const auto idx = voxel_downsample_indices(pts, s);
  ASSERT_EQ(idx.size(), ref.order.size());
  for (std::size_t v = 0; v < idx.size(); ++v) EXPECT_EQ(idx[v], ref.members.at(ref.order[v]).front());
}

TEST_P(VoxelDownsampleRandom, NearestCenterMatchesBruteForce) {
  const double s = GetParam();
  const auto pts = random_cloud(20000, 10.0);
  const Reference ref = reference(pts, s);
  const auto idx = voxel_downsample_indices(pts, s, VoxelSelect::NearestCenter);
  ASSERT_EQ(idx.size(), ref.order.size());
  for (std::size_t v = 0; v < idx.size(); ++v) {
    const Key k = ref.order[v];
    const Vec3 centre((std::get<0>(k) + 0.5) * s, (std::get<1>(k) + 0.5) * s, (std::get<2>(k) + 0.5) * s);
    EXPECT_EQ(idx[v], argmin_distance(pts, ref.members.at(k), centre));
  }
}

TEST_P(VoxelDownsampleRandom, CentroidMatchesBruteForce) {
  const double s = GetParam();
  const auto pts = random_cloud(20000, 10.0);
  const Reference ref = reference(pts, s);
  const auto means = voxel_downsample(std::span<const Vec3>(pts), s, VoxelSelect::Centroid);
  const auto idx = voxel_downsample_indices(pts, s, VoxelSelect::Centroid);
  ASSERT_EQ(means.size(), ref.order.size());
  ASSERT_EQ(idx.size(), ref.order.size());
  for (std::size_t v = 0; v < means.size(); ++v) {
    const auto& m = ref.members.at(ref.order[v]);
    Vec3 mean = Vec3::Zero();
    for (std::size_t i : m) mean += pts[i];
    mean /= static_cast<double>(m.size());
    EXPECT_LT((means[v] - mean).norm(), 1e-12);
    // A voxel with two points has its mean exactly between them: a tie broken by rounding.
    const std::size_t best = argmin_distance(pts, m, mean);
    EXPECT_NEAR((pts[idx[v]] - mean).norm(), (pts[best] - mean).norm(), 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(VoxelSizes, VoxelDownsampleRandom, ::testing::Values(0.05, 0.5, 1.0, 3.7));

TEST(VoxelDownsample, HalfOpenVoxelsByHand) {
  // voxel 1.0: 0.0 and 0.999 share voxel 0; 1.0 starts voxel 1; -0.001 is voxel -1.
  const std::vector<Vec3> pts{{0.0, 0.0, 0.0}, {0.999, 0.5, 0.5}, {1.0, 0.0, 0.0},
                              {-0.001, 0.0, 0.0}, {0.5, 0.5, 0.5}};
  EXPECT_EQ(voxel_downsample_indices(pts, 1.0), (std::vector<std::size_t>{0, 2, 3}));
  // Nearest the centre (0.5, 0.5, 0.5) of voxel 0 is point 4.
  EXPECT_EQ(voxel_downsample_indices(pts, 1.0, VoxelSelect::NearestCenter),
            (std::vector<std::size_t>{4, 2, 3}));
}

TEST(VoxelDownsample, DuplicatesKeepTheFirst) {
  const std::vector<Vec3> pts(5, Vec3(0.3, -0.2, 4.0));
  for (auto sel : {VoxelSelect::First, VoxelSelect::NearestCenter, VoxelSelect::Centroid}) {
    EXPECT_EQ(voxel_downsample_indices(pts, 0.1, sel), (std::vector<std::size_t>{0}));
  }
}

TEST(VoxelDownsample, BadVoxelSizeThrows) {
  const std::vector<Vec3> pts{{0.0, 0.0, 0.0}};
  for (double s : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                   std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW((void)voxel_downsample_indices(pts, s), std::invalid_argument) << s;
    EXPECT_THROW((void)voxel_downsample(PointCloud{}, s), std::invalid_argument) << s;
  }
}

TEST(VoxelDownsample, NonFiniteAndOutOfRangePointsAreSkipped) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Vec3> pts{{nan, 0.0, 0.0}, {1.0, 2.0, 3.0}, {0.0, inf, 0.0}, {1e300, 0.0, 0.0},
                              {1.01, 2.01, 3.01}, {-5.0, 0.0, -inf}};
  // Points 1 and 4 share voxel (2, 4, 6) of edge 0.5, whose centre (1.25, 2.25, 3.25) is
  // nearer point 4.
  EXPECT_EQ(voxel_downsample_indices(pts, 0.5), (std::vector<std::size_t>{1}));
  EXPECT_EQ(voxel_downsample_indices(pts, 0.5, VoxelSelect::NearestCenter), (std::vector<std::size_t>{4}));
  const auto means = voxel_downsample(std::span<const Vec3>(pts), 0.5, VoxelSelect::Centroid);
  ASSERT_EQ(means.size(), 1U);
  EXPECT_LT((means[0] - Vec3(1.005, 2.005, 3.005)).norm(), 1e-12);
}

TEST(VoxelDownsample, EmptyInput) {
  EXPECT_TRUE(voxel_downsample_indices(std::vector<Vec3>{}, 1.0).empty());
  EXPECT_TRUE(voxel_downsample(PointCloud{}, 1.0, VoxelSelect::Centroid).empty());
}

PointCloud cloud_with_fields() {
  PointCloud c;
  // voxel 1.0: points 0, 1, 3 share voxel (0,0,0); point 2 is alone in (2,0,0).
  c.points = {{0.1, 0.1, 0.1}, {0.5, 0.5, 0.5}, {2.5, 0.5, 0.5}, {0.8, 0.8, 0.8}};
  c.intensity = {0.1F, 0.2F, 0.3F, 0.6F};
  c.time = {0.01F, 0.02F, 0.03F, 0.04F};
  c.ring = {1, 2, 3, 4};
  c.label = {0, 7, 8, 9};
  c.semantic = {Semantic::Ground, Semantic::Vehicle, Semantic::Pole, Semantic::Building};
  return c;
}

TEST(VoxelDownsample, CloudKeepsEveryField) {
  const PointCloud c = cloud_with_fields();
  const PointCloud first = voxel_downsample(c, 1.0);
  ASSERT_EQ(first.size(), 2U);
  first.check_consistent();
  EXPECT_EQ(first.points[0], c.points[0]);
  EXPECT_EQ(first.points[1], c.points[2]);
  EXPECT_EQ(first.intensity, (std::vector<float>{0.1F, 0.3F}));
  EXPECT_EQ(first.time, (std::vector<float>{0.01F, 0.03F}));
  EXPECT_EQ(first.ring, (std::vector<std::uint16_t>{1, 3}));
  EXPECT_EQ(first.label, (std::vector<std::int32_t>{0, 8}));
  EXPECT_EQ(first.semantic, (std::vector<Semantic>{Semantic::Ground, Semantic::Pole}));

  const PointCloud near = voxel_downsample(c, 1.0, VoxelSelect::NearestCenter);
  ASSERT_EQ(near.size(), 2U);
  EXPECT_EQ(near.points[0], c.points[1]);  // (0.5, 0.5, 0.5) is the centre itself
  EXPECT_EQ(near.label, (std::vector<std::int32_t>{7, 8}));
}

TEST(VoxelDownsample, CentroidAveragesPositionAndIntensity) {
  const PointCloud c = cloud_with_fields();
  const PointCloud cen = voxel_downsample(c, 1.0, VoxelSelect::Centroid);
  ASSERT_EQ(cen.size(), 2U);
  cen.check_consistent();
  // Mean of (0.1, 0.5, 0.8) per axis = 1.4 / 3.
  EXPECT_NEAR((cen.points[0] - Vec3::Constant(1.4 / 3.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(cen.intensity[0], (0.1 + 0.2 + 0.6) / 3.0, 1e-6);
  // The point nearest 0.4667 is (0.5, 0.5, 0.5): its other fields are kept.
  EXPECT_EQ(cen.label[0], 7);
  EXPECT_EQ(cen.ring[0], 2);
  EXPECT_EQ(cen.semantic[0], Semantic::Vehicle);
  EXPECT_EQ(cen.points[1], c.points[2]);
  EXPECT_FLOAT_EQ(cen.intensity[1], 0.3F);
}

TEST(VoxelDownsample, InconsistentCloudThrows) {
  PointCloud c = cloud_with_fields();
  c.intensity.pop_back();
  EXPECT_THROW((void)voxel_downsample(c, 1.0), std::logic_error);
}

TEST(VoxelKey, FloorToIntMatchesStdFloor) {
  for (double v : {0.0, -0.0, 0.5, -0.5, 1.0, -1.0, 2.999999, -2.000001, 1e9, -1e9, -1e-300}) {
    EXPECT_EQ(floor_to_int(v), static_cast<std::int32_t>(std::floor(v))) << v;
  }
}

TEST(VoxelKey, HashSpreadsNeighbouringKeysOverLowBits) {
  // 32^3 neighbouring keys into 2^16 buckets by the low 16 bits of the hash: a random hash
  // fills 65536 (1 - exp(-0.5)) = 25786 buckets on average (sd ~ 70).
  std::vector<char> used(1 << 16, 0);
  VoxelKeyHash h;
  for (int x = -16; x < 16; ++x)
    for (int y = -16; y < 16; ++y)
      for (int z = -16; z < 16; ++z) used[h(VoxelKey{x, y, z}) & 0xFFFF] = 1;
  std::size_t filled = 0;
  for (char u : used) filled += u;
  EXPECT_GT(filled, 25000U);
}

}  // namespace
}  // namespace liotrack
