#include "liotrack/eval/assignment.hpp"

#include <limits>
#include <stdexcept>

namespace liotrack {
namespace {

// Shortest augmenting path Hungarian method with row/column potentials (Kuhn 1955, Munkres
// 1957; the O(n^2 m) formulation of Jonker and Volgenant) for n <= m: each of the n rows is
// added in turn and a Dijkstra-like search over reduced costs finds the cheapest augmenting path.
std::vector<int> assign_rows_le_cols(const Eigen::MatrixXd& a) {
  const int n = static_cast<int>(a.rows());
  const int m = static_cast<int>(a.cols());
  const double inf = std::numeric_limits<double>::infinity();
  // 1-based arrays; index 0 is the virtual start column.
  std::vector<double> u(n + 1, 0.0);
  std::vector<double> v(m + 1, 0.0);
  std::vector<int> row_of_col(m + 1, 0);
  std::vector<int> way(m + 1, 0);
  for (int i = 1; i <= n; ++i) {
    row_of_col[0] = i;
    int j0 = 0;
    std::vector<double> minv(m + 1, inf);
    std::vector<char> used(m + 1, 0);
    do {
      used[j0] = 1;
      const int i0 = row_of_col[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double cur = a(i0 - 1, j - 1) - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used[j]) {
          u[row_of_col[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (row_of_col[j0] != 0);
    do {  // augment along the path
      const int j1 = way[j0];
      row_of_col[j0] = row_of_col[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> col_of_row(n, -1);
  for (int j = 1; j <= m; ++j) {
    if (row_of_col[j] != 0) col_of_row[row_of_col[j] - 1] = j - 1;
  }
  return col_of_row;
}

}  // namespace

std::vector<int> min_cost_assignment(const Eigen::MatrixXd& cost) {
  if (!cost.allFinite()) throw std::invalid_argument("min_cost_assignment: non-finite cost");
  const auto r = cost.rows();
  const auto c = cost.cols();
  if (r == 0 || c == 0) return std::vector<int>(static_cast<std::size_t>(r), -1);
  if (r <= c) return assign_rows_le_cols(cost);
  const Eigen::MatrixXd t = cost.transpose();
  const std::vector<int> row_of_col = assign_rows_le_cols(t);
  std::vector<int> col_of_row(static_cast<std::size_t>(r), -1);
  for (int j = 0; j < static_cast<int>(c); ++j) col_of_row[row_of_col[j]] = j;
  return col_of_row;
}

std::vector<int> max_score_assignment(const Eigen::MatrixXd& score) {
  if (!score.allFinite()) throw std::invalid_argument("max_score_assignment: non-finite score");
  return min_cost_assignment(-score);
}

}  // namespace liotrack
