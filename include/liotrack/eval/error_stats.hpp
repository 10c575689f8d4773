#pragma once
// Summary statistics of an error array, as evo reports them (evo.core.metrics.PE): RMSE, mean,
// median, standard deviation, min, max and the sum of squares.

#include <cstddef>
#include <limits>
#include <span>

namespace liotrack {

struct ErrorStats {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::size_t count = 0;  ///< number of errors; 0 means "no value", every statistic is then NaN
  double rmse = kNaN;     ///< sqrt(mean(e^2))
  double mean = kNaN;
  double median = kNaN;   ///< middle value; mean of the two middle values for an even count
  double std = kNaN;      ///< population standard deviation (numpy.std, ddof = 0)
  double min = kNaN;
  double max = kNaN;
  double sse = kNaN;      ///< sum of e^2

  [[nodiscard]] bool empty() const { return count == 0; }
};

/// Statistics of `errors`. Throws std::invalid_argument when an error is NaN or infinite (a
/// metric never silently averages garbage).
[[nodiscard]] ErrorStats compute_error_stats(std::span<const double> errors);

}  // namespace liotrack
