#include "liotrack/core/assignment.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>

namespace liotrack {

namespace {

void check_costs(const Eigen::MatrixXd& cost) {
  for (Eigen::Index i = 0; i < cost.rows(); ++i) {
    for (Eigen::Index j = 0; j < cost.cols(); ++j) {
      const double c = cost(i, j);
      if (std::isnan(c) || c == -std::numeric_limits<double>::infinity()) {
        throw std::invalid_argument("solve_assignment: cost(" + std::to_string(i) + ", " +
                                    std::to_string(j) + ") is NaN or -inf");
      }
    }
  }
}

// Shortest augmenting path for a dense n x m matrix with n <= m and every entry finite: assigns
// every row. One Dijkstra-like search per row over reduced costs c(i,j) - u(i) - v(j) >= 0,
// then the duals are updated so that the reduced costs stay non-negative and the assigned
// pairs keep a zero reduced cost (Jonker and Volgenant 1987; Crouse 2016 for the rectangular
// case).
std::vector<int> augmenting_path_solve(const Eigen::MatrixXd& c) {
  const int n = static_cast<int>(c.rows());
  const int m = static_cast<int>(c.cols());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n, 0.0);
  std::vector<double> v(m, 0.0);
  std::vector<double> shortest(m);
  std::vector<int> path(m);
  std::vector<int> col_of_row(n, -1);
  std::vector<int> row_of_col(m, -1);
  std::vector<char> row_seen(n);
  std::vector<char> col_seen(m);

  for (int start = 0; start < n; ++start) {
    std::fill(shortest.begin(), shortest.end(), inf);
    std::fill(path.begin(), path.end(), -1);
    std::fill(row_seen.begin(), row_seen.end(), 0);
    std::fill(col_seen.begin(), col_seen.end(), 0);
    int i = start;
    int sink = -1;
    double min_val = 0.0;
    while (sink < 0) {
      row_seen[i] = 1;
      int best = -1;
      double best_val = inf;
      for (int j = 0; j < m; ++j) {
        if (col_seen[j]) continue;
        const double r = min_val + c(i, j) - u[i] - v[j];
        if (r < shortest[j]) {
          shortest[j] = r;
          path[j] = i;
        }
        // Among equal distances prefer a free column: it ends the search sooner.
        if (shortest[j] < best_val || (shortest[j] == best_val && best >= 0 &&
                                       row_of_col[best] >= 0 && row_of_col[j] < 0)) {
          best_val = shortest[j];
          best = j;
        }
      }
      min_val = best_val;
      col_seen[best] = 1;
      if (row_of_col[best] < 0) {
        sink = best;
      } else {
        i = row_of_col[best];
      }
    }
    // Dual update.
    u[start] += min_val;
    for (int r = 0; r < n; ++r) {
      if (row_seen[r] && r != start) u[r] += min_val - shortest[col_of_row[r]];
    }
    for (int j = 0; j < m; ++j) {
      if (col_seen[j]) v[j] -= min_val - shortest[j];
    }
    // Augment along the path back to the start row.
    int j = sink;
    while (true) {
      const int r = path[j];
      row_of_col[j] = r;
      std::swap(col_of_row[r], j);
      if (r == start) break;
    }
  }
  return col_of_row;
}

Assignment optimal(const Eigen::MatrixXd& cost) {
  const int n = static_cast<int>(cost.rows());
  const int m = static_cast<int>(cost.cols());
  const bool transpose = n > m;
  const Eigen::MatrixXd c = transpose ? Eigen::MatrixXd(cost.transpose()) : cost;
  const int rows = static_cast<int>(c.rows());
  const int cols = static_cast<int>(c.cols());

  // Forbidden entries become F > r * (max - min) above the smallest allowed cost: then a full
  // assignment with fewer forbidden pairs is always cheaper, whatever its allowed costs, so
  // the optimum maximises the number of allowed pairs first and their cost second.
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 0; k < c.size(); ++k) {
    const double x = c.data()[k];
    if (std::isfinite(x)) {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  }
  Assignment out;
  out.col_of_row.assign(n, -1);
  out.row_of_col.assign(m, -1);
  if (rows == 0 || !std::isfinite(lo)) return out;  // empty, or nothing allowed

  const double forbidden = (rows + 1.0) * (hi - lo) + 1.0;
  Eigen::MatrixXd shifted(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      shifted(i, j) = std::isfinite(c(i, j)) ? c(i, j) - lo : forbidden;
    }
  }
  const std::vector<int> col_of = augmenting_path_solve(shifted);
  for (int i = 0; i < rows; ++i) {
    const int j = col_of[i];
    if (j < 0 || !std::isfinite(c(i, j))) continue;
    const int row = transpose ? j : i;
    const int col = transpose ? i : j;
    out.col_of_row[row] = col;
    out.row_of_col[col] = row;
    out.total_cost += cost(row, col);
    ++out.num_assigned;
  }
  return out;
}

Assignment greedy(const Eigen::MatrixXd& cost) {
  const int n = static_cast<int>(cost.rows());
  const int m = static_cast<int>(cost.cols());
  std::vector<std::tuple<double, int, int>> allowed;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      if (std::isfinite(cost(i, j))) allowed.emplace_back(cost(i, j), i, j);
    }
  }
  std::sort(allowed.begin(), allowed.end());
  Assignment out;
  out.col_of_row.assign(n, -1);
  out.row_of_col.assign(m, -1);
  for (const auto& [c, i, j] : allowed) {
    if (out.col_of_row[i] >= 0 || out.row_of_col[j] >= 0) continue;
    out.col_of_row[i] = j;
    out.row_of_col[j] = i;
    out.total_cost += c;
    ++out.num_assigned;
  }
  return out;
}

}  // namespace

std::vector<std::pair<int, int>> Assignment::pairs() const {
  std::vector<std::pair<int, int>> out;
  out.reserve(num_assigned);
  for (int i = 0; i < static_cast<int>(col_of_row.size()); ++i) {
    if (col_of_row[i] >= 0) out.emplace_back(i, col_of_row[i]);
  }
  return out;
}

Assignment solve_assignment(const Eigen::MatrixXd& cost, AssignmentMethod method) {
  check_costs(cost);
  return method == AssignmentMethod::Greedy ? greedy(cost) : optimal(cost);
}

}  // namespace liotrack
