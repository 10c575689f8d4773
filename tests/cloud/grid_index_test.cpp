#include "liotrack/cloud/grid_index.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>

#include "testing/testing.hpp"

namespace liotrack {
namespace {

template <int Dim>
using Pt = Eigen::Matrix<double, Dim, 1>;

template <int Dim>
std::vector<Pt<Dim>> random_points(std::size_t n, double extent) {
  std::uniform_real_distribution<double> u(-extent, extent);
  std::vector<Pt<Dim>> pts(n);
  for (auto& p : pts) {
    for (int d = 0; d < Dim; ++d) p[d] = u(testing::rng());
  }
  return pts;
}

template <int Dim>
std::vector<Neighbor> brute_force_radius(const std::vector<Pt<Dim>>& pts, const Pt<Dim>& q, double r) {
  std::vector<Neighbor> out;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double d2 = (pts[i] - q).squaredNorm();
    if (pts[i].allFinite() && d2 <= r * r) out.push_back({i, d2});
  }
  std::sort(out.begin(), out.end(), [](const Neighbor& a, const Neighbor& b) {
    return a.squared_distance < b.squared_distance ||
           (a.squared_distance == b.squared_distance && a.index < b.index);
  });
  return out;
}

template <class T>
class GridIndexTest : public ::testing::Test {};
using Dims = ::testing::Types<std::integral_constant<int, 2>, std::integral_constant<int, 3>>;
TYPED_TEST_SUITE(GridIndexTest, Dims);

TYPED_TEST(GridIndexTest, RadiusMatchesBruteForce) {
  constexpr int D = TypeParam::value;
  auto pts = random_points<D>(3000, 10.0);
  pts[7] = Pt<D>::Constant(std::numeric_limits<double>::quiet_NaN());
  pts.push_back(pts[11]);  // a duplicate
  for (double cell : {0.3, 1.0, 4.0}) {
    const GridIndex<D> grid(pts, cell);
    EXPECT_EQ(grid.size(), pts.size() - 1);
    for (const auto& q : random_points<D>(50, 12.0)) {
      for (double r : {0.0, 0.4, 1.0, 3.0, 100.0}) {
        EXPECT_EQ(grid.radius(q, r), brute_force_radius<D>(pts, q, r)) << "cell " << cell << " r " << r;
      }
    }
  }
}

TYPED_TEST(GridIndexTest, CellsPartitionThePointsByFloorKey) {
  constexpr int D = TypeParam::value;
  const auto pts = random_points<D>(2000, 5.0);
  const double cell = 0.7;
  const GridIndex<D> grid(pts, cell);
  std::set<std::size_t> seen;
  for (std::size_t c = 0; c < grid.num_cells(); ++c) {
    const auto members = grid.cell_members(c);
    ASSERT_FALSE(members.empty());
    EXPECT_TRUE(std::is_sorted(members.begin(), members.end()));
    for (std::size_t j = 0; j < members.size(); ++j) {
      const auto& p = pts[members[j]];
      EXPECT_EQ(grid.cell_points(c)[j], p);
      // Hand check of the key: floor(p / cell) per axis.
      EXPECT_EQ(grid.cell_key(c).x, static_cast<int>(std::floor(p[0] / cell)));
      EXPECT_EQ(grid.cell_key(c).y, static_cast<int>(std::floor(p[1] / cell)));
      EXPECT_EQ(grid.find_cell(grid.cell_key(c)), c);
      EXPECT_TRUE(seen.insert(members[j]).second);
    }
  }
  EXPECT_EQ(seen.size(), pts.size());
  typename GridIndex<D>::Key far;
  far.x = 1000;
  EXPECT_FALSE(grid.find_cell(far).has_value());
}

TYPED_TEST(GridIndexTest, EmptyAndBadArguments) {
  constexpr int D = TypeParam::value;
  const GridIndex<D> empty(std::vector<Pt<D>>{}, 1.0);
  EXPECT_EQ(empty.num_cells(), 0U);
  EXPECT_TRUE(empty.radius(Pt<D>::Zero(), 5.0).empty());
  const std::vector<Pt<D>> one{Pt<D>::Zero()};
  for (double bad : {0.0, -1.0, std::numeric_limits<double>::infinity(), std::nan("")}) {
    EXPECT_THROW(GridIndex<D>(one, bad), std::invalid_argument);
  }
  const GridIndex<D> grid(one, 1.0);
  EXPECT_THROW((void)grid.radius(Pt<D>::Zero(), -0.5), std::invalid_argument);
  EXPECT_TRUE(grid.radius(Pt<D>::Constant(std::nan("")), 1.0).empty());
}

TEST(GridIndex2, FromXyDropsZ) {
  const std::vector<Vec3> pts{{0.5, 0.5, 100.0}, {0.6, 0.5, -100.0}, {3.0, 3.0, 0.0}};
  const auto grid = GridIndex2::from_xy(pts, 1.0);
  EXPECT_EQ(grid.num_cells(), 2U);
  const auto nn = grid.radius(Vec2(0.5, 0.5), 0.2);
  ASSERT_EQ(nn.size(), 2U);
  EXPECT_EQ(nn[0].index, 0U);
  EXPECT_EQ(nn[1].index, 1U);
}

}  // namespace
}  // namespace liotrack
