#pragma once
// Optimal one-to-one assignment for a rectangular matrix (the core solver of
// liotrack/core/assignment.hpp with every pair allowed),
// the matching step of every MOT metric: the KITTI devkit (munkres), TrackEval and AB3DMOT
// (scipy.optimize.linear_sum_assignment) all solve this problem.
//
// For an r x c matrix exactly min(r, c) pairs are assigned, each row and column at most once,
// so that the total cost is minimal (or the total score maximal). When several assignments are
// optimal, which one is returned is unspecified (as in the reference tools, whose tie-breaking
// differs from each other).

#include <Eigen/Core>
#include <vector>

namespace liotrack {

/// Column assigned to each row (-1 for a row left unassigned when r > c), minimising the sum of
/// cost(row, col). Entries must be finite (std::invalid_argument otherwise). O(n^2 m) with
/// n = min(r, c), m = max(r, c).
[[nodiscard]] std::vector<int> min_cost_assignment(const Eigen::MatrixXd& cost);

/// The same, maximising the sum of score(row, col).
[[nodiscard]] std::vector<int> max_score_assignment(const Eigen::MatrixXd& score);

}  // namespace liotrack
