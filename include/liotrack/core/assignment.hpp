#pragma once
// Linear assignment between the rows (e.g. tracks) and the columns (e.g. detections) of a cost
// matrix, with forbidden (gated) pairs. Shared by the tracker and the camera-LiDAR fusion.
//
// Problem solved by the optimal method, for an n x m matrix (any shape, also empty):
//   among all matchings that use only allowed pairs (finite cost), take those with the most
//   pairs, and among them one with the least total cost.
// Forbidden pairs are +infinity. NaN and -infinity are invalid (std::invalid_argument).
// This is what "Hungarian with forbidden entries set to a large value, then drop the forbidden
// pairs" computes, without the caller choosing the large value.
//
// The optimal solver is a shortest-augmenting-path (Jonker-Volgenant style) method with dual
// potentials, O(r^2 c) for r = min(n, m) and c = max(n, m). The greedy method takes allowed
// pairs in increasing cost and keeps a pair when both of its ends are still free (ties broken
// by row, then column); it is not optimal, but it is what some baselines (AB3DMOT for
// pedestrians) use.

#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "liotrack/core/config.hpp"

namespace liotrack {

enum class AssignmentMethod : std::uint8_t {
  Optimal,  ///< maximum number of allowed pairs, then minimum total cost
  Greedy,   ///< increasing cost, first come first served
};

inline constexpr EnumNames<AssignmentMethod, 2> kAssignmentMethodNames{{
    {AssignmentMethod::Optimal, "optimal"},
    {AssignmentMethod::Greedy, "greedy"},
}};

/// Cost of a forbidden pair.
inline constexpr double kForbidden = std::numeric_limits<double>::infinity();

struct Assignment {
  std::vector<int> col_of_row;  ///< size n; the column assigned to each row, or -1
  std::vector<int> row_of_col;  ///< size m; the row assigned to each column, or -1
  double total_cost = 0.0;      ///< sum of the costs of the assigned pairs
  int num_assigned = 0;

  /// The assigned (row, col) pairs in increasing row order.
  [[nodiscard]] std::vector<std::pair<int, int>> pairs() const;
};

/// Solves the assignment problem above. Throws std::invalid_argument on NaN or -inf.
[[nodiscard]] Assignment solve_assignment(const Eigen::MatrixXd& cost,
                                          AssignmentMethod method = AssignmentMethod::Optimal);

}  // namespace liotrack
