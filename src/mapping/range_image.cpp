#include "liotrack/mapping/range_image.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace liotrack {

void RangeImageConfig::validate() const {
  require(std::isfinite(azimuth_step) && azimuth_step > 0.0 && azimuth_step <= 90.0, "azimuth_step",
          "must be in (0, 90] deg");
  require(std::isfinite(elevation_step) && elevation_step > 0.0 && elevation_step <= 90.0, "elevation_step",
          "must be in (0, 90] deg");
  require(std::isfinite(min_elevation) && min_elevation >= -90.0, "min_elevation", "must be >= -90 deg");
  require(std::isfinite(max_elevation) && max_elevation <= 90.0 && max_elevation > min_elevation, "max_elevation",
          "must be in (min_elevation, 90] deg");
  require(std::isfinite(min_range) && min_range >= 0.0, "min_range", "must be >= 0 m");
}

RangeImage::RangeImage(const RangeImageConfig& config, std::span<const Vec3> points_sensor) : config_(config) {
  config_.validate();
  cols_ = static_cast<int>(std::ceil(360.0 / config_.azimuth_step - 1e-9));
  rows_ = static_cast<int>(std::ceil((config_.max_elevation - config_.min_elevation) / config_.elevation_step - 1e-9));
  range_.assign(static_cast<std::size_t>(rows_) * cols_, std::numeric_limits<float>::infinity());
  const double min_r2 = config_.min_range * config_.min_range;
  for (const Vec3& p : points_sensor) {
    if (p.squaredNorm() < min_r2) continue;
    const auto px = pixel(p);
    if (!px) continue;
    float& r = range_[static_cast<std::size_t>(px->row) * cols_ + px->col];
    const auto range = static_cast<float>(p.norm());
    r = std::min(r, range);
    max_range_ = std::max(max_range_, range);
  }
}

std::optional<Pixel> RangeImage::pixel(const Vec3& p) const {
  if (!p.allFinite()) return std::nullopt;
  const double xy = std::sqrt(p.x() * p.x() + p.y() * p.y());
  if (xy == 0.0 && p.z() == 0.0) return std::nullopt;
  constexpr double kDegPerRad = 180.0 / std::numbers::pi;
  const double el = std::atan2(p.z(), xy) * kDegPerRad;
  if (!(el >= config_.min_elevation && el < config_.max_elevation)) return std::nullopt;
  const double row = std::min(std::floor((el - config_.min_elevation) / config_.elevation_step), rows_ - 1.0);
  const double az = std::atan2(p.y(), p.x()) * kDegPerRad;
  int col = static_cast<int>(std::floor((az + 180.0) / config_.azimuth_step));
  col = ((col % cols_) + cols_) % cols_;  // az = 180 (atan2 of -0 y) wraps to column 0
  return Pixel{static_cast<int>(row), col};
}

float RangeImage::min_range(const Vec3& p, int radius) const {
  const auto px = pixel(p);
  float best = std::numeric_limits<float>::infinity();
  if (!px) return best;
  radius = std::max(0, radius);
  const int r0 = std::max(0, px->row - radius);
  const int r1 = std::min(rows_ - 1, px->row + radius);
  if (px->col >= radius && px->col + radius < cols_) {  // no wrap: contiguous columns
    for (int r = r0; r <= r1; ++r) {
      const float* row = range_.data() + static_cast<std::size_t>(r) * cols_;
      for (int c = px->col - radius; c <= px->col + radius; ++c) best = std::min(best, row[c]);
    }
    return best;
  }
  for (int r = r0; r <= r1; ++r) {
    for (int dc = -radius; dc <= radius; ++dc) {
      const int c = (((px->col + dc) % cols_) + cols_) % cols_;
      best = std::min(best, range_[static_cast<std::size_t>(r) * cols_ + c]);
    }
  }
  return best;
}

}  // namespace liotrack
