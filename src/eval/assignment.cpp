#include "liotrack/eval/assignment.hpp"

#include <stdexcept>

#include "liotrack/core/assignment.hpp"

namespace liotrack {

// Both are the core solver with every pair allowed: then it assigns exactly min(r, c) pairs at
// minimum total cost.
std::vector<int> min_cost_assignment(const Eigen::MatrixXd& cost) {
  if (!cost.allFinite()) throw std::invalid_argument("min_cost_assignment: non-finite cost");
  return solve_assignment(cost).col_of_row;
}

std::vector<int> max_score_assignment(const Eigen::MatrixXd& score) {
  if (!score.allFinite()) throw std::invalid_argument("max_score_assignment: non-finite score");
  return solve_assignment(-score).col_of_row;
}

}  // namespace liotrack
