#include "liotrack/eval/error_stats.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace liotrack {

ErrorStats compute_error_stats(std::span<const double> errors) {
  ErrorStats s;
  if (errors.empty()) return s;
  double sum = 0.0;
  double sse = 0.0;
  for (std::size_t i = 0; i < errors.size(); ++i) {
    const double e = errors[i];
    if (!std::isfinite(e)) {
      throw std::invalid_argument("compute_error_stats: error " + std::to_string(i) +
                                  " is not finite");
    }
    sum += e;
    sse += e * e;
  }
  const auto n = static_cast<double>(errors.size());
  s.count = errors.size();
  s.mean = sum / n;
  s.sse = sse;
  s.rmse = std::sqrt(sse / n);
  // Two-pass variance (numerically stable; numpy computes mean(|e - mean|^2) the same way).
  double var = 0.0;
  for (const double e : errors) var += (e - s.mean) * (e - s.mean);
  s.std = std::sqrt(var / n);
  std::vector<double> sorted(errors.begin(), errors.end());
  std::sort(sorted.begin(), sorted.end());
  s.min = sorted.front();
  s.max = sorted.back();
  const std::size_t mid = sorted.size() / 2;
  s.median = sorted.size() % 2 == 1 ? sorted[mid] : 0.5 * (sorted[mid - 1] + sorted[mid]);
  return s;
}

}  // namespace liotrack
