#include "liotrack/cloud/clustering.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <string>
#include <tuple>

#include "testing/testing.hpp"

namespace liotrack {
namespace {

// Brute force: union-find over every pair within the pair's tolerance, then the documented
// output order (members increasing, larger clusters first, ties by smallest index).
std::vector<Cluster> brute_force(const std::vector<Vec3>& pts, const ClusteringConfig& c) {
  const std::size_t n = pts.size();
  auto coords = [&](const Vec3& p) { return c.space == ClusterSpace::Xy ? Vec3(p.x(), p.y(), 0.0) : p; };
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](std::size_t a) {
    while (parent[a] != a) a = parent[a];
    return a;
  };
  auto tol = [&](const Vec3& p) { return std::max(c.tolerance, c.range_alpha * coords(p).norm()); };
  for (std::size_t i = 0; i < n; ++i) {
    if (!pts[i].allFinite()) continue;
    for (std::size_t j = i + 1; j < n; ++j) {
      if (!pts[j].allFinite()) continue;
      const double t = std::max(tol(pts[i]), tol(pts[j]));
      // Squared, as documented (|p - q|^2 <= t^2), so that exact ties round the same way.
      if ((coords(pts[i]) - coords(pts[j])).squaredNorm() <= t * t) parent[find(i)] = find(j);
    }
  }
  std::map<std::size_t, Cluster> by_root;
  for (std::size_t i = 0; i < n; ++i) {
    if (pts[i].allFinite()) by_root[find(i)].push_back(i);
  }
  std::vector<Cluster> out;
  for (auto& [root, members] : by_root) {
    if (members.size() >= c.min_cluster_size && members.size() <= c.max_cluster_size) out.push_back(members);
  }
  std::sort(out.begin(), out.end(), [](const Cluster& a, const Cluster& b) {
    return a.size() != b.size() ? a.size() > b.size() : a.front() < b.front();
  });
  return out;
}

// Blobs of random size and spread plus uniform clutter: components of many sizes.
std::vector<Vec3> random_scene(std::size_t num_blobs, std::size_t clutter) {
  auto& g = testing::rng();
  std::uniform_real_distribution<double> u(-15.0, 15.0);
  std::uniform_real_distribution<double> uz(-1.0, 2.0);
  std::uniform_int_distribution<int> size(1, 120);
  std::uniform_real_distribution<double> spread(0.1, 0.8);
  std::vector<Vec3> pts;
  for (std::size_t b = 0; b < num_blobs; ++b) {
    const Vec3 centre(u(g), u(g), uz(g));
    std::normal_distribution<double> nd(0.0, spread(g));
    const int m = size(g);
    for (int k = 0; k < m; ++k) pts.push_back(centre + Vec3(nd(g), nd(g), 0.5 * nd(g)));
  }
  for (std::size_t k = 0; k < clutter; ++k) pts.emplace_back(u(g), u(g), uz(g));
  std::shuffle(pts.begin(), pts.end(), g);
  return pts;
}

using Params = std::tuple<ClusterSpace, ClusterSearch, double /*tolerance*/, double /*alpha*/>;

class ClusteringBruteForce : public ::testing::TestWithParam<Params> {};

TEST_P(ClusteringBruteForce, IdenticalClustersOnRandomScenes) {
  const auto [space, search, tolerance, alpha] = GetParam();
  for (int scene = 0; scene < 4; ++scene) {
    auto pts = random_scene(25, 600);
    if (scene == 3) {  // exact duplicates and non-finite points
      pts.push_back(pts[0]);
      pts.push_back(pts[5]);
      pts.emplace_back(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);
      pts.emplace_back(1.0, 1.0, std::numeric_limits<double>::infinity());
    }
    ClusteringConfig c;
    c.space = space;
    c.search = search;
    c.tolerance = tolerance;
    c.range_alpha = alpha;
    c.min_cluster_size = scene == 1 ? 3 : 1;
    c.max_cluster_size = scene == 2 ? 60 : std::numeric_limits<std::size_t>::max();
    const auto expected = brute_force(pts, c);
    ASSERT_GT(expected.size(), 5U);
    EXPECT_EQ(euclidean_clusters(pts, c), expected) << "scene " << scene;
    if (space == ClusterSpace::Xy) {
      std::vector<Vec2> xy;
      for (const auto& p : pts) xy.push_back(p.allFinite() ? Vec2(p.head<2>()) : Vec2::Constant(std::nan("")));
      EXPECT_EQ(euclidean_clusters(xy, c), expected) << "2D input, scene " << scene;
    }
  }
}

std::string space_search_name(ClusterSpace space, ClusterSearch search) {
  return std::string(space == ClusterSpace::Xyz ? "xyz" : "xy") + (search == ClusterSearch::Grid ? "_grid" : "_kdtree");
}

INSTANTIATE_TEST_SUITE_P(
    AllVariants, ClusteringBruteForce,
    ::testing::Combine(::testing::Values(ClusterSpace::Xyz, ClusterSpace::Xy),
                       ::testing::Values(ClusterSearch::Grid, ClusterSearch::KdTree),
                       ::testing::Values(0.3, 0.7), ::testing::Values(0.0, 0.04)),
    [](const ::testing::TestParamInfo<Params>& info) {
      // std::get, not a structured binding: its commas would split the macro's arguments.
      return space_search_name(std::get<0>(info.param), std::get<1>(info.param)) + "_tol" +
             std::to_string(static_cast<int>(std::get<2>(info.param) * 10)) +
             (std::get<3>(info.param) > 0.0 ? "_adaptive" : "_fixed");
    });

class ClusteringLattice : public ::testing::TestWithParam<std::tuple<ClusterSpace, ClusterSearch>> {};

TEST_P(ClusteringLattice, IdenticalClustersOnSparseLattice) {
  // Lattice spacing 0.5 m (exact in binary) with 35 % of the sites occupied: every link is a
  // distance exactly at a tolerance of 0.5 (or sqrt(2) * 0.5, ...), on cell faces.
  const auto [space, search] = GetParam();
  std::bernoulli_distribution keep(0.35);
  std::vector<Vec3> pts;
  for (int x = -6; x < 6; ++x)
    for (int y = -6; y < 6; ++y)
      for (int z = 0; z < 4; ++z)
        if (keep(testing::rng())) pts.emplace_back(0.5 * x, 0.5 * y, 0.5 * z);
  ClusteringConfig c;
  c.space = space;
  c.search = search;
  for (double t : {0.5, 0.5 * std::sqrt(2.0), 0.3, 0.7}) {
    c.tolerance = t;
    EXPECT_EQ(euclidean_clusters(pts, c), brute_force(pts, c)) << "tolerance " << t;
  }
}

INSTANTIATE_TEST_SUITE_P(AllVariants, ClusteringLattice,
                         ::testing::Combine(::testing::Values(ClusterSpace::Xyz, ClusterSpace::Xy),
                                            ::testing::Values(ClusterSearch::Grid, ClusterSearch::KdTree)),
                         [](const auto& info) {
                           return space_search_name(std::get<0>(info.param), std::get<1>(info.param));
                         });

ClusteringConfig config(double tolerance, ClusterSpace space = ClusterSpace::Xyz,
                        ClusterSearch search = ClusterSearch::Grid) {
  ClusteringConfig c;
  c.tolerance = tolerance;
  c.space = space;
  c.search = search;
  return c;
}

class ClusteringHandMade : public ::testing::TestWithParam<std::tuple<ClusterSpace, ClusterSearch>> {};

TEST_P(ClusteringHandMade, TwoSeparatedBlobs) {
  const auto [space, search] = GetParam();
  std::vector<Vec3> pts;
  // Blob A: 4 points within 0.2 m of (0,0,0); blob B: 3 points around (5,0,0); interleaved.
  pts = {{0.0, 0.0, 0.0}, {5.0, 0.0, 0.0}, {0.2, 0.0, 0.0}, {5.1, 0.1, 0.0},
         {0.0, 0.2, 0.1}, {5.0, -0.1, 0.1}, {0.1, 0.1, -0.1}};
  const auto clusters = euclidean_clusters(pts, config(0.5, space, search));
  ASSERT_EQ(clusters.size(), 2U);
  EXPECT_EQ(clusters[0], (Cluster{0, 2, 4, 6}));
  EXPECT_EQ(clusters[1], (Cluster{1, 3, 5}));
}

TEST_P(ClusteringHandMade, ChainAtExactlyTheTolerance) {
  const auto [space, search] = GetParam();
  // Ten points 0.25 m apart (exact in binary): linked at tolerance 0.25 (inclusive),
  // all apart just below it.
  std::vector<Vec3> pts;
  for (int k = 0; k < 10; ++k) pts.emplace_back(1.0 + 0.25 * k, -2.0, 0.5);
  const auto chain = euclidean_clusters(pts, config(0.25, space, search));
  ASSERT_EQ(chain.size(), 1U);
  EXPECT_EQ(chain[0].size(), 10U);
  const auto apart = euclidean_clusters(pts, config(0.25 * (1.0 - 1e-12), space, search));
  ASSERT_EQ(apart.size(), 10U);
  for (std::size_t k = 0; k < 10; ++k) EXPECT_EQ(apart[k], (Cluster{k}));  // equal sizes: by index
}

TEST_P(ClusteringHandMade, SizeLimitsAreInclusiveAndDropWithoutSplitting) {
  const auto [space, search] = GetParam();
  // Tight blobs of 3, 5 and 7 points, 10 m apart.
  std::vector<Vec3> pts;
  for (int blob = 0; blob < 3; ++blob) {
    for (int k = 0; k < 3 + 2 * blob; ++k) pts.emplace_back(10.0 * blob + 0.05 * k, 0.0, 0.0);
  }
  auto sizes = [&](std::size_t lo, std::size_t hi) {
    ClusteringConfig c = config(0.2, space, search);
    c.min_cluster_size = lo;
    c.max_cluster_size = hi;
    std::vector<std::size_t> s;
    for (const auto& cl : euclidean_clusters(pts, c)) s.push_back(cl.size());
    return s;
  };
  EXPECT_EQ(sizes(1, 100), (std::vector<std::size_t>{7, 5, 3}));
  EXPECT_EQ(sizes(3, 7), (std::vector<std::size_t>{7, 5, 3}));
  EXPECT_EQ(sizes(5, 5), (std::vector<std::size_t>{5}));
  EXPECT_EQ(sizes(4, 6), (std::vector<std::size_t>{5}));
  EXPECT_EQ(sizes(8, 100), (std::vector<std::size_t>{}));
  EXPECT_EQ(sizes(1, 6), (std::vector<std::size_t>{5, 3}));  // the 7-blob is dropped, not split
}

TEST_P(ClusteringHandMade, BirdsEyeIgnoresHeight) {
  const auto [space, search] = GetParam();
  const std::vector<Vec3> pts{{0.0, 0.0, 0.0}, {0.1, 0.0, 3.0}};
  const auto clusters = euclidean_clusters(pts, config(0.5, space, search));
  EXPECT_EQ(clusters.size(), space == ClusterSpace::Xy ? 1U : 2U);
}

INSTANTIATE_TEST_SUITE_P(AllVariants, ClusteringHandMade,
                         ::testing::Combine(::testing::Values(ClusterSpace::Xyz, ClusterSpace::Xy),
                                            ::testing::Values(ClusterSearch::Grid, ClusterSearch::KdTree)),
                         [](const auto& info) {
                           return space_search_name(std::get<0>(info.param), std::get<1>(info.param));
                         });

TEST(Clustering, AdaptiveToleranceJoinsFarSparsePoints) {
  // Points 1 m apart at 50 m range: apart with a fixed 0.5 m tolerance, one cluster once the
  // tolerance grows to 0.03 * 50 = 1.5 m; near points 1 m apart stay apart (0.03 * 5 < 0.5).
  std::vector<Vec3> pts{{50.0, 0.0, 0.0}, {50.0, 1.0, 0.0}, {50.0, 2.0, 0.0}, {5.0, 0.0, 0.0}, {5.0, 1.0, 0.0}};
  ClusteringConfig c = config(0.5);
  EXPECT_EQ(euclidean_clusters(pts, c).size(), 5U);
  c.range_alpha = 0.03;
  const auto clusters = euclidean_clusters(pts, c);
  ASSERT_EQ(clusters.size(), 3U);
  EXPECT_EQ(clusters[0], (Cluster{0, 1, 2}));
  EXPECT_EQ(clusters[1], (Cluster{3}));
  EXPECT_EQ(clusters[2], (Cluster{4}));
}

TEST(Clustering, AdaptivePairLinkedByTheLargerToleranceOnly) {
  // t(P) = 0.5 * 10 = 5 m reaches Q 4 m away; t(Q) = 3 m does not reach P. Listed first, P
  // occupies the first cell: the pair must be found from P's side.
  const std::vector<Vec3> pts{{10.0, 0.0, 0.0}, {6.0, 0.0, 0.0}, {0.0, 30.0, 0.0}};
  for (auto space : {ClusterSpace::Xyz, ClusterSpace::Xy}) {
    for (auto search : {ClusterSearch::Grid, ClusterSearch::KdTree}) {
      ClusteringConfig c = config(0.3, space, search);
      c.range_alpha = 0.5;
      const auto clusters = euclidean_clusters(pts, c);
      ASSERT_EQ(clusters.size(), 2U);
      EXPECT_EQ(clusters[0], (Cluster{0, 1}));
      EXPECT_EQ(clusters[1], (Cluster{2}));
      EXPECT_EQ(clusters, brute_force(pts, c));
    }
  }
}

TEST(Clustering, EmptyAndAllNonFinite) {
  EXPECT_TRUE(euclidean_clusters(std::vector<Vec3>{}, ClusteringConfig{}).empty());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Vec3> bad{{nan, 0.0, 0.0}, {0.0, nan, 0.0}, {0.0, 0.0, nan}};
  for (auto space : {ClusterSpace::Xyz, ClusterSpace::Xy}) {
    EXPECT_TRUE(euclidean_clusters(bad, config(0.5, space)).empty());
  }
}

TEST(Clustering, ValidateNamesTheField) {
  auto field_of = [](ClusteringConfig c) {
    try {
      c.validate();
    } catch (const ConfigError& e) {
      return e.field();
    }
    return std::string("none");
  };
  ClusteringConfig c;
  EXPECT_EQ(field_of(c), "none");
  c.tolerance = 0.0;
  EXPECT_EQ(field_of(c), "tolerance");
  c.tolerance = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(field_of(c), "tolerance");
  c = ClusteringConfig{};
  c.min_cluster_size = 0;
  EXPECT_EQ(field_of(c), "min_cluster_size");
  c = ClusteringConfig{};
  c.min_cluster_size = 10;
  c.max_cluster_size = 9;
  EXPECT_EQ(field_of(c), "max_cluster_size");
  c = ClusteringConfig{};
  c.range_alpha = -0.1;
  EXPECT_EQ(field_of(c), "range_alpha");
  c.tolerance = -1.0;
  EXPECT_THROW((void)euclidean_clusters(std::vector<Vec3>{Vec3::Zero()}, c), ConfigError);
}

}  // namespace
}  // namespace liotrack
