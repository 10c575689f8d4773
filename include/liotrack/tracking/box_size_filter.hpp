#pragma once
// The box size (l, w, h) of a track, filtered separately from its pose (seed 000 keeps the
// pose and velocity in the ESKF; the size is a constant per object). One scalar Kalman filter
// per extent: a constant with a small random walk per update, observed with noise.

#include "liotrack/geometry/types.hpp"

namespace liotrack {

class BoxSizeFilter {
 public:
  BoxSizeFilter() = default;
  /// Starts at the first observed size with variance obs_sigma^2 (m^2).
  BoxSizeFilter(const Vec3& size, double obs_sigma);

  /// size_var += process_sigma^2, then the Kalman update with variance obs_sigma^2 per extent.
  void update(const Vec3& observed, double obs_sigma, double process_sigma);

  [[nodiscard]] const Vec3& size() const { return size_; }      ///< m, (l, w, h)
  [[nodiscard]] const Vec3& variance() const { return var_; }   ///< m^2

 private:
  Vec3 size_ = Vec3::Ones();
  Vec3 var_ = Vec3::Ones();
};

}  // namespace liotrack
