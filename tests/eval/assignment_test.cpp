#include "liotrack/eval/assignment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>
#include <set>

#include "testing/testing.hpp"

namespace liotrack {
namespace {

// Brute force: the least total cost over every way of assigning min(r, c) pairs.
double brute_force_min(const Eigen::MatrixXd& c) {
  const bool transpose = c.rows() > c.cols();
  const Eigen::MatrixXd m = transpose ? Eigen::MatrixXd(c.transpose()) : c;
  std::vector<int> cols(static_cast<std::size_t>(m.cols()));
  std::iota(cols.begin(), cols.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {  // every permutation of the columns; the first rows() of them are the assignment
    double sum = 0.0;
    for (int i = 0; i < m.rows(); ++i) sum += m(i, cols[static_cast<std::size_t>(i)]);
    best = std::min(best, sum);
  } while (std::next_permutation(cols.begin(), cols.end()));
  return best;
}

double total(const Eigen::MatrixXd& c, const std::vector<int>& a) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] >= 0) sum += c(static_cast<Eigen::Index>(i), a[i]);
  }
  return sum;
}

void expect_valid(const Eigen::MatrixXd& c, const std::vector<int>& a) {
  ASSERT_EQ(a.size(), static_cast<std::size_t>(c.rows()));
  std::set<int> used;
  int assigned = 0;
  for (const int j : a) {
    if (j < 0) continue;
    ++assigned;
    EXPECT_LT(j, c.cols());
    EXPECT_TRUE(used.insert(j).second) << "column " << j << " assigned twice";
  }
  EXPECT_EQ(assigned, std::min(c.rows(), c.cols()));
}

TEST(Assignment, MatchesBruteForceOnRandomMatrices) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> size(1, 6);
  auto& rng = testing::rng();
  for (int trial = 0; trial < 300; ++trial) {
    Eigen::MatrixXd c(size(rng), size(rng));
    for (Eigen::Index i = 0; i < c.size(); ++i) {
      // Some integer-valued matrices to provoke ties.
      c.data()[i] = trial % 3 == 0 ? std::floor(u(rng) * 3.0) : u(rng);
    }
    const std::vector<int> a = min_cost_assignment(c);
    expect_valid(c, a);
    EXPECT_NEAR(total(c, a), brute_force_min(c), 1e-12) << c;
    const std::vector<int> b = max_score_assignment(c);
    expect_valid(c, b);
    EXPECT_NEAR(total(c, b), -brute_force_min(-c), 1e-12) << c;
  }
}

TEST(Assignment, HandExample) {
  Eigen::MatrixXd c(3, 3);
  c << 4, 1, 3,  //
      2, 0, 5,   //
      3, 2, 2;
  // Optimum 5: (0,1) + (1,0) + (2,2).
  EXPECT_EQ(min_cost_assignment(c), (std::vector<int>{1, 0, 2}));
}

TEST(Assignment, EmptyAndNonFinite) {
  EXPECT_TRUE(min_cost_assignment(Eigen::MatrixXd(0, 3)).empty());
  EXPECT_EQ(min_cost_assignment(Eigen::MatrixXd(2, 0)), (std::vector<int>{-1, -1}));
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(2, 2);
  c(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)min_cost_assignment(c), std::invalid_argument);
  c(1, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW((void)max_score_assignment(c), std::invalid_argument);
}

}  // namespace
}  // namespace liotrack
