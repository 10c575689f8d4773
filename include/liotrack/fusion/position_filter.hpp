#pragma once
// Filtering of the telemetry position (seed 001, Sec. V: "filtering of the telemetry"): a
// causal constant-velocity Kalman filter per NED axis on the GNSS fixes, fusing the fix's
// velocity (Doppler) when the telemetry has one. Every obstacle measurement inherits the
// platform's position error of its frame, so white fix noise becomes obstacle jitter.
//
//   state per axis x = [p v],  F = [1 dt; 0 1],  Q = q [dt^3/3 dt^2/2; dt^2/2 dt]  (white
//   acceleration of density q = sigma_acc^2), measurement z = p (H = [1 0], R = sigma_p^2) or
//   z = [p v] (H = I, R = diag(sigma_p^2, sigma_v^2)).
//
// Robustness: a fix whose position innovation fails the chi-square gate (all three axes,
// sum r_k^2 / S_k) is rejected (its velocity still fused); after max_rejections in a row, or a
// gap > max_gap, the filter restarts from the fix (a real jump, e.g. an RTK fix regained).

#include <array>
#include <cstddef>
#include <optional>

#include <Eigen/Core>

#include "liotrack/core/config.hpp"
#include "liotrack/geometry/types.hpp"

namespace liotrack {

struct PositionFilterConfig {
  double sigma_acc = 1.0;        ///< m/s^2/sqrt(Hz), white-acceleration density (> 0)
  double sigma_velocity = 0.1;   ///< m/s, 1-sigma of a fix velocity; 0 = velocities not used
  double gate_chi2 = 16.27;      ///< position-innovation gate (3 dof, 0.1 %); 0 = no gate
  int max_rejections = 10;       ///< rejected fixes in a row before a restart
  double max_gap = 0.5;          ///< s, a longer interval between fixes restarts the filter
  double initial_speed_sigma = 5.0;  ///< m/s, velocity 1-sigma at a (re)start without velocity

  void validate() const;
};

/// What one update did with the fix.
enum class PositionFixUse { Restart, Fused, Rejected };

class PositionFilter {
 public:
  explicit PositionFilter(const PositionFilterConfig& config = {});

  /// Fuses a fix at time t (s): position (m), its 1-sigma per axis (m, > 0) and optionally the
  /// velocity (m/s, same axes). Times must increase; a fix not after the last one, or with a
  /// non-finite or non-positive sigma, restarts the filter from it. A non-finite position or
  /// time is rejected and leaves the state as it was.
  PositionFixUse update(double t, const Vec3& position, const Vec3& sigma,
                        const std::optional<Vec3>& velocity = std::nullopt);
  void reset() { t_.reset(); }

  [[nodiscard]] bool started() const { return t_.has_value(); }
  [[nodiscard]] const Vec3& position() const { return p_; }
  [[nodiscard]] const Vec3& velocity() const { return v_; }
  /// Covariance of (p, v) of one axis (0, 1, 2) after the last update.
  [[nodiscard]] Eigen::Matrix2d covariance(int axis) const { return P_[static_cast<std::size_t>(axis)]; }
  /// Fixes rejected since the start (by the gate, including those that restarted the filter
  /// after max_rejections in a row, and non-finite ones).
  [[nodiscard]] std::size_t rejected() const { return rejected_total_; }

 private:
  PositionFilterConfig config_;
  std::optional<double> t_;
  Vec3 p_ = Vec3::Zero();
  Vec3 v_ = Vec3::Zero();
  std::array<Eigen::Matrix2d, 3> P_{};
  int rejections_in_row_ = 0;
  std::size_t rejected_total_ = 0;
  void restart(double t, const Vec3& position, const Vec3& sigma, const std::optional<Vec3>& velocity);
};

}  // namespace liotrack
