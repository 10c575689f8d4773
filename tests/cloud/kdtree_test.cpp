#include "liotrack/cloud/kdtree.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <stdexcept>

#include "testing/testing.hpp"

namespace liotrack {
namespace {

template <int Dim>
using Pt = Eigen::Matrix<double, Dim, 1>;

// Exhaustive reference: every point sorted by (squared distance, index).
template <int Dim>
std::vector<Neighbor> brute_force_sorted(const std::vector<Pt<Dim>>& pts, const Pt<Dim>& q) {
  std::vector<Neighbor> all;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (pts[i].allFinite()) all.push_back({i, (pts[i] - q).squaredNorm()});
  }
  std::sort(all.begin(), all.end(), [](const Neighbor& a, const Neighbor& b) {
    return a.squared_distance < b.squared_distance ||
           (a.squared_distance == b.squared_distance && a.index < b.index);
  });
  return all;
}

template <int Dim>
std::vector<Neighbor> brute_force_knn(const std::vector<Pt<Dim>>& pts, const Pt<Dim>& q, std::size_t k) {
  auto all = brute_force_sorted<Dim>(pts, q);
  all.resize(std::min(k, all.size()));
  return all;
}

template <int Dim>
std::vector<Neighbor> kd_brute_force_radius(const std::vector<Pt<Dim>>& pts, const Pt<Dim>& q, double r) {
  auto all = brute_force_sorted<Dim>(pts, q);
  std::erase_if(all, [&](const Neighbor& n) { return n.squared_distance > r * r; });
  return all;
}

template <int Dim>
std::vector<Pt<Dim>> kd_random_points(std::size_t n, double extent) {
  std::uniform_real_distribution<double> u(-extent, extent);
  std::vector<Pt<Dim>> pts(n);
  for (auto& p : pts) {
    for (int d = 0; d < Dim; ++d) p[d] = u(testing::rng());
  }
  return pts;
}

// Integer lattice points, each twice: many exact distance ties and duplicates.
template <int Dim>
std::vector<Pt<Dim>> lattice_with_duplicates() {
  std::vector<Pt<Dim>> pts;
  std::uniform_int_distribution<int> u(-4, 4);
  for (int i = 0; i < 600; ++i) {
    Pt<Dim> p;
    for (int d = 0; d < Dim; ++d) p[d] = u(testing::rng());
    pts.push_back(p);
    if (i % 3 == 0) pts.push_back(p);
  }
  return pts;
}

template <class T>
class KdTreeTest : public ::testing::Test {};
using Dims = ::testing::Types<std::integral_constant<int, 2>, std::integral_constant<int, 3>>;
TYPED_TEST_SUITE(KdTreeTest, Dims);

TYPED_TEST(KdTreeTest, KnnMatchesBruteForceOnRandomCloud) {
  constexpr int D = TypeParam::value;
  for (std::size_t leaf : {1U, 4U, 12U, 64U}) {
    const auto pts = kd_random_points<D>(3000, 20.0);
    const KdTree<D> tree(pts, leaf);
    ASSERT_EQ(tree.size(), pts.size());
    const auto queries = kd_random_points<D>(100, 25.0);
    for (const auto& q : queries) {
      for (std::size_t k : {1U, 5U, 20U}) {
        EXPECT_EQ(tree.knn(q, k), brute_force_knn<D>(pts, q, k)) << "k=" << k << " leaf=" << leaf;
      }
    }
  }
}

TYPED_TEST(KdTreeTest, RadiusMatchesBruteForceOnRandomCloud) {
  constexpr int D = TypeParam::value;
  const auto pts = kd_random_points<D>(3000, 20.0);
  const KdTree<D> tree(pts);
  const auto queries = kd_random_points<D>(100, 25.0);
  std::vector<Neighbor> unsorted;
  for (const auto& q : queries) {
    for (double r : {0.0, 0.5, 2.0, 7.5}) {
      const auto expected = kd_brute_force_radius<D>(pts, q, r);
      EXPECT_EQ(tree.radius(q, r), expected) << "r=" << r;
      tree.radius(q, r, unsorted, false);
      ASSERT_EQ(unsorted.size(), expected.size());
      std::sort(unsorted.begin(), unsorted.end(),
                [](const Neighbor& a, const Neighbor& b) { return a.index < b.index; });
      auto by_index = expected;
      std::sort(by_index.begin(), by_index.end(),
                [](const Neighbor& a, const Neighbor& b) { return a.index < b.index; });
      EXPECT_EQ(unsorted, by_index);
    }
  }
}

TYPED_TEST(KdTreeTest, TiesAndDuplicatesAreOrderedByIndex) {
  constexpr int D = TypeParam::value;
  const auto pts = lattice_with_duplicates<D>();
  const KdTree<D> tree(pts, 4);
  for (const auto& q : lattice_with_duplicates<D>()) {
    for (std::size_t k : {1U, 5U, 20U}) EXPECT_EQ(tree.knn(q, k), brute_force_knn<D>(pts, q, k));
    // Lattice spacing 1: radius 1 and sqrt(2) lie exactly on neighbour distances (inclusive).
    for (double r : {1.0, std::sqrt(2.0)}) EXPECT_EQ(tree.radius(q, r), kd_brute_force_radius<D>(pts, q, r));
  }
}

TYPED_TEST(KdTreeTest, AllPointsIdentical) {
  constexpr int D = TypeParam::value;
  const std::vector<Pt<D>> pts(100, Pt<D>::Constant(1.5));
  const KdTree<D> tree(pts, 3);
  const auto nn = tree.knn(Pt<D>::Zero(), 5);
  ASSERT_EQ(nn.size(), 5U);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(nn[i].index, i);
    EXPECT_DOUBLE_EQ(nn[i].squared_distance, D * 2.25);
  }
  EXPECT_EQ(tree.radius(Pt<D>::Constant(1.5), 0.0).size(), 100U);
}

TYPED_TEST(KdTreeTest, EmptyTreeAndSmallTrees) {
  constexpr int D = TypeParam::value;
  const KdTree<D> empty(std::vector<Pt<D>>{});
  EXPECT_TRUE(empty.empty());
  EXPECT_TRUE(empty.knn(Pt<D>::Zero(), 3).empty());
  EXPECT_TRUE(empty.radius(Pt<D>::Zero(), 10.0).empty());
  // k larger than the tree: every point.
  const std::vector<Pt<D>> two{Pt<D>::Constant(1.0), Pt<D>::Constant(-2.0)};
  const KdTree<D> small(two);
  const auto nn = small.knn(Pt<D>::Zero(), 10);
  ASSERT_EQ(nn.size(), 2U);
  EXPECT_EQ(nn[0].index, 0U);
  EXPECT_EQ(nn[1].index, 1U);
  EXPECT_TRUE(small.knn(Pt<D>::Zero(), 0).empty());
}

TYPED_TEST(KdTreeTest, NonFinitePointsAreLeftOut) {
  constexpr int D = TypeParam::value;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto pts = kd_random_points<D>(200, 5.0);
  pts[3][0] = nan;
  pts[50][D - 1] = std::numeric_limits<double>::infinity();
  const KdTree<D> tree(pts, 4);
  EXPECT_EQ(tree.size(), 198U);
  for (const auto& q : kd_random_points<D>(20, 6.0)) {
    EXPECT_EQ(tree.knn(q, 20), brute_force_knn<D>(pts, q, 20));
    EXPECT_EQ(tree.radius(q, 2.0), kd_brute_force_radius<D>(pts, q, 2.0));
  }
  EXPECT_TRUE(tree.knn(Pt<D>::Constant(nan), 3).empty());
  EXPECT_TRUE(tree.radius(Pt<D>::Constant(nan), 1.0).empty());
}

TYPED_TEST(KdTreeTest, BadArgumentsThrow) {
  constexpr int D = TypeParam::value;
  const std::vector<Pt<D>> pts{Pt<D>::Zero()};
  EXPECT_THROW(KdTree<D>(pts, 0), std::invalid_argument);
  const KdTree<D> tree(pts);
  EXPECT_THROW((void)tree.radius(Pt<D>::Zero(), -1.0), std::invalid_argument);
  EXPECT_THROW((void)tree.radius(Pt<D>::Zero(), std::numeric_limits<double>::quiet_NaN()),
               std::invalid_argument);
}

TEST(KdTree2, FromXyDropsZ) {
  const std::vector<Vec3> pts{{0.0, 0.0, 100.0}, {1.0, 0.0, -50.0}, {5.0, 5.0, 0.0}};
  const auto tree = KdTree2::from_xy(pts);
  const auto nn = tree.knn(Vec2(0.9, 0.0), 2);
  ASSERT_EQ(nn.size(), 2U);
  EXPECT_EQ(nn[0].index, 1U);
  EXPECT_NEAR(nn[0].squared_distance, 0.01, 1e-12);
  EXPECT_EQ(nn[1].index, 0U);
  EXPECT_NEAR(nn[1].squared_distance, 0.81, 1e-12);
}

}  // namespace
}  // namespace liotrack
