#include "liotrack/report/timing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "liotrack/geometry/types.hpp"

namespace liotrack::report {
namespace {


StageStats stats_of(std::string name, std::vector<double> v) {
  StageStats s;
  s.name = std::move(name);
  s.count = v.size();
  if (v.empty()) {
    s.median = s.p95 = s.mean = s.max = kNaN;
    return s;
  }
  s.median = quantile(v, 0.5);
  s.p95 = quantile(v, 0.95);
  s.total = std::accumulate(v.begin(), v.end(), 0.0);
  s.mean = s.total / static_cast<double>(v.size());
  s.max = *std::max_element(v.begin(), v.end());
  return s;
}

}  // namespace

void TimingLog::add(std::size_t frame, const std::string& stage, double seconds) {
  if (stage.empty()) throw std::invalid_argument("TimingLog::add: empty stage name");
  if (!std::isfinite(seconds) || seconds < 0.0) {
    throw std::invalid_argument("TimingLog::add: stage " + stage + ": time must be finite and >= 0");
  }
  auto it = std::find(stages_.begin(), stages_.end(), stage);
  const auto s = static_cast<std::size_t>(it - stages_.begin());
  if (it == stages_.end()) {
    stages_.push_back(stage);
    for (auto& row : seconds_) row.push_back(kNaN);
  }
  if (frame >= seconds_.size()) seconds_.resize(frame + 1, std::vector<double>(stages_.size(), kNaN));
  double& cell = seconds_[frame][s];
  cell = std::isnan(cell) ? seconds : cell + seconds;
}

double TimingLog::seconds(std::size_t frame, std::size_t stage) const {
  if (frame >= seconds_.size() || stage >= stages_.size()) {
    throw std::out_of_range("TimingLog::seconds: frame or stage out of range");
  }
  return seconds_[frame][stage];
}

double TimingLog::frame_total(std::size_t frame) const {
  if (frame >= seconds_.size()) throw std::out_of_range("TimingLog::frame_total: frame out of range");
  double sum = 0.0;
  for (const double v : seconds_[frame]) {
    if (!std::isnan(v)) sum += v;
  }
  return sum;
}

double quantile(std::span<const double> values, double q) {
  if (values.empty()) throw std::invalid_argument("quantile: no values");
  if (!(q >= 0.0 && q <= 1.0)) throw std::invalid_argument("quantile: q must be in [0, 1]");
  std::vector<double> v(values.begin(), values.end());
  for (const double x : v) {
    if (!std::isfinite(x)) throw std::invalid_argument("quantile: non-finite value");
  }
  std::sort(v.begin(), v.end());
  const double rank = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(rank));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  const double f = rank - static_cast<double>(lo);
  return v[lo] + f * (v[hi] - v[lo]);
}

TimingSummary summarize(const TimingLog& log) {
  TimingSummary out;
  for (std::size_t s = 0; s < log.stages().size(); ++s) {
    std::vector<double> v;
    for (std::size_t f = 0; f < log.frames(); ++f) {
      const double x = log.seconds(f, s);
      if (!std::isnan(x)) v.push_back(x);
    }
    out.stages.push_back(stats_of(log.stages()[s], std::move(v)));
  }
  std::vector<double> totals;
  for (std::size_t f = 0; f < log.frames(); ++f) totals.push_back(log.frame_total(f));
  out.per_frame = stats_of("total", std::move(totals));
  return out;
}

}  // namespace liotrack::report
