// The assignment solver against brute force over every partial matching, on random square and
// rectangular matrices with forbidden pairs; the greedy variant against its definition.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "liotrack/core/assignment.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

using liotrack::testing::rng;

struct Best {
  int count = 0;
  double cost = 0.0;
};

// Every matching of rows to distinct allowed columns (a row may stay unmatched): the one with
// the most pairs and, among those, the least cost.
void brute_force(const Eigen::MatrixXd& c, int row, std::vector<char>& used, int count,
                 double cost, Best& best) {
  if (row == c.rows()) {
    if (count > best.count || (count == best.count && cost < best.cost)) best = {count, cost};
    return;
  }
  brute_force(c, row + 1, used, count, cost, best);  // row unmatched
  for (int j = 0; j < c.cols(); ++j) {
    if (used[j] || !std::isfinite(c(row, j))) continue;
    used[j] = 1;
    brute_force(c, row + 1, used, count + 1, cost + c(row, j), best);
    used[j] = 0;
  }
}

Best brute_force(const Eigen::MatrixXd& c) {
  std::vector<char> used(c.cols(), 0);
  Best best;
  brute_force(c, 0, used, 0, 0.0, best);
  return best;
}

Eigen::MatrixXd random_matrix(int n, int m, double p_forbidden, bool integer_costs) {
  std::uniform_real_distribution<double> u(-5.0, 20.0);
  std::uniform_int_distribution<int> k(0, 4);  // few distinct values: many ties
  std::bernoulli_distribution forbid(p_forbidden);
  Eigen::MatrixXd c(n, m);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      c(i, j) = forbid(rng()) ? kForbidden : (integer_costs ? k(rng()) : u(rng()));
    }
  }
  return c;
}

void expect_consistent(const Assignment& a, const Eigen::MatrixXd& c) {
  ASSERT_EQ(a.col_of_row.size(), static_cast<std::size_t>(c.rows()));
  ASSERT_EQ(a.row_of_col.size(), static_cast<std::size_t>(c.cols()));
  int count = 0;
  double cost = 0.0;
  for (int i = 0; i < c.rows(); ++i) {
    const int j = a.col_of_row[i];
    if (j < 0) continue;
    ASSERT_LT(j, c.cols());
    EXPECT_EQ(a.row_of_col[j], i);
    EXPECT_TRUE(std::isfinite(c(i, j))) << "forbidden pair (" << i << ", " << j << ") assigned";
    ++count;
    cost += c(i, j);
  }
  for (int j = 0; j < c.cols(); ++j) {
    if (a.row_of_col[j] >= 0) {
      EXPECT_EQ(a.col_of_row[a.row_of_col[j]], j);
    }
  }
  EXPECT_EQ(a.num_assigned, count);
  EXPECT_NEAR(a.total_cost, cost, 1e-9);
  EXPECT_EQ(a.pairs().size(), static_cast<std::size_t>(count));
}

TEST(Assignment, OptimalMatchesBruteForceOnRandomMatrices) {
  int cases = 0;
  for (int n = 0; n <= 6; ++n) {
    for (int m = 0; m <= 6; ++m) {
      for (const double p : {0.0, 0.3, 0.7}) {
        for (const bool integer_costs : {false, true}) {
          for (int rep = 0; rep < 6; ++rep) {
            const Eigen::MatrixXd c = random_matrix(n, m, p, integer_costs);
            const Assignment a = solve_assignment(c);
            const Best b = brute_force(c);
            expect_consistent(a, c);
            ASSERT_EQ(a.num_assigned, b.count) << "n=" << n << " m=" << m << "\n" << c;
            ASSERT_NEAR(a.total_cost, b.cost, 1e-9) << "n=" << n << " m=" << m << "\n" << c;
            ++cases;
          }
        }
      }
    }
  }
  EXPECT_EQ(cases, 7 * 7 * 3 * 2 * 6);
}

TEST(Assignment, HandComputedCases) {
  // c(i, j) = (i + 1)(j + 1). The six permutations cost 14, 13, 13, 11, 11 and 10; the optimum
  // is the anti-diagonal 3 + 4 + 3 = 10 (rearrangement inequality). Greedy takes the 1 at (0, 0)
  // first, then 4 at (1, 1) and 9 at (2, 2): 14.
  Eigen::MatrixXd c(3, 3);
  c << 1, 2, 3,  //
      2, 4, 6,   //
      3, 6, 9;
  const Assignment a = solve_assignment(c);
  EXPECT_DOUBLE_EQ(a.total_cost, 10.0);
  EXPECT_EQ(a.col_of_row, (std::vector<int>{2, 1, 0}));
  EXPECT_DOUBLE_EQ(solve_assignment(c, AssignmentMethod::Greedy).total_cost, 14.0);
  // A rectangular case where a forbidden pair forces the second-best column:
  //   row 0 can only take col 1; row 1 prefers col 1 but must take col 0 or 2.
  Eigen::MatrixXd r(2, 3);
  r << kForbidden, 5.0, kForbidden,  //
      3.0, 1.0, 2.0;
  const Assignment b = solve_assignment(r);
  EXPECT_EQ(b.num_assigned, 2);
  EXPECT_EQ(b.col_of_row[0], 1);
  EXPECT_EQ(b.col_of_row[1], 2);
  EXPECT_DOUBLE_EQ(b.total_cost, 7.0);
  // Cardinality first: one pair of cost 1 loses to two pairs of cost 10 each.
  Eigen::MatrixXd d(2, 2);
  d << 1.0, 10.0,  //
      10.0, kForbidden;
  const Assignment e = solve_assignment(d);
  EXPECT_EQ(e.num_assigned, 2);
  EXPECT_DOUBLE_EQ(e.total_cost, 20.0);
}

TEST(Assignment, EverythingForbiddenOrEmpty) {
  Eigen::MatrixXd c = Eigen::MatrixXd::Constant(3, 4, kForbidden);
  const Assignment a = solve_assignment(c);
  EXPECT_EQ(a.num_assigned, 0);
  EXPECT_EQ(a.col_of_row, std::vector<int>(3, -1));
  EXPECT_EQ(a.row_of_col, std::vector<int>(4, -1));
  const Assignment e = solve_assignment(Eigen::MatrixXd(0, 5));
  EXPECT_EQ(e.num_assigned, 0);
  EXPECT_EQ(e.row_of_col.size(), 5u);
  const Assignment g = solve_assignment(Eigen::MatrixXd(4, 0), AssignmentMethod::Greedy);
  EXPECT_EQ(g.col_of_row.size(), 4u);
}

TEST(Assignment, InvalidCostsThrow) {
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(2, 2);
  c(1, 0) = std::nan("");
  EXPECT_THROW((void)solve_assignment(c), std::invalid_argument);
  c(1, 0) = -std::numeric_limits<double>::infinity();
  EXPECT_THROW((void)solve_assignment(c, AssignmentMethod::Greedy), std::invalid_argument);
}

// Greedy by definition: repeatedly take the cheapest allowed pair whose ends are both free.
Best greedy_reference(Eigen::MatrixXd c) {
  Best best;
  while (true) {
    Eigen::Index bi = -1;
    Eigen::Index bj = -1;
    double bc = kForbidden;
    for (Eigen::Index i = 0; i < c.rows(); ++i) {
      for (Eigen::Index j = 0; j < c.cols(); ++j) {
        if (c(i, j) < bc) {
          bc = c(i, j);
          bi = i;
          bj = j;
        }
      }
    }
    if (bi < 0) return best;
    ++best.count;
    best.cost += bc;
    c.row(bi).setConstant(kForbidden);
    c.col(bj).setConstant(kForbidden);
  }
}

TEST(Assignment, GreedyMatchesItsDefinitionAndIsNeverBetterThanOptimal) {
  for (int rep = 0; rep < 300; ++rep) {
    std::uniform_int_distribution<int> size(0, 7);
    const Eigen::MatrixXd c = random_matrix(size(rng()), size(rng()), 0.3, false);
    const Assignment g = solve_assignment(c, AssignmentMethod::Greedy);
    expect_consistent(g, c);
    const Best ref = greedy_reference(c);
    EXPECT_EQ(g.num_assigned, ref.count);
    EXPECT_NEAR(g.total_cost, ref.cost, 1e-9);
    const Assignment o = solve_assignment(c);
    EXPECT_GE(o.num_assigned, g.num_assigned);
    if (o.num_assigned == g.num_assigned) {
      EXPECT_LE(o.total_cost, g.total_cost + 1e-9);
    }
  }
}

TEST(Assignment, LargerRandomMatricesAgreeWithBruteForce) {
  // 8 x 9 with half the pairs gated: few enough partial matchings to enumerate.
  for (int rep = 0; rep < 10; ++rep) {
    const Eigen::MatrixXd c = random_matrix(8, 9, 0.5, false);
    const Assignment a = solve_assignment(c);
    const Best b = brute_force(c);
    EXPECT_EQ(a.num_assigned, b.count);
    EXPECT_NEAR(a.total_cost, b.cost, 1e-9);
  }
}

}  // namespace
}  // namespace liotrack
