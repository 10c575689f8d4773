#include "liotrack/fusion/attitude_filter.hpp"

#include <cmath>

namespace liotrack {

void AttitudeFilterConfig::validate() const {
  require(std::isfinite(tau) && tau >= 0.0, "tau", "must be finite and >= 0");
  require(std::isfinite(max_dt) && max_dt > 0.0, "max_dt", "must be finite and > 0");
}

AttitudeFilter::AttitudeFilter(const AttitudeFilterConfig& config) : config_(config) {
  config_.validate();
}

void AttitudeFilter::reset() {
  t_.reset();
  have_gyro_ = false;
}

void AttitudeFilter::add_gyro(double t, const Vec3& omega_vessel) {
  if (config_.mode != AttitudeFilterMode::Complementary || !t_ || !omega_vessel.allFinite()) return;
  if (!(t > t_gyro_)) return;
  // Zero-order hold of the rate over (t_gyro_, t]: R_pred <- R_pred Exp(omega dt).
  const double dt = t - t_gyro_;
  if (dt > config_.max_dt) return;
  R_pred_ = R_pred_ * SO3::exp(omega_vessel * dt);
  t_gyro_ = t;
  have_gyro_ = true;
}

SO3 AttitudeFilter::update(double t, const SO3& R_meas) {
  if (config_.mode == AttitudeFilterMode::None) return R_meas;
  const bool restart = !t_ || !(t > *t_) || t - *t_ > config_.max_dt;
  if (restart) {
    t_ = t;
    R_ = R_meas;
    R_pred_ = R_meas;
    t_gyro_ = t;
    have_gyro_ = false;
    return R_;
  }
  const double dt = t - *t_;
  if (config_.mode == AttitudeFilterMode::LowPass) {
    const double a = dt / (config_.tau + dt);  // 1 when tau = 0: no filtering
    R_ = R_ * SO3::exp(a * R_meas.minus(R_));
  } else {
    // Without gyro samples since the last fix, the prediction is the previous estimate.
    const SO3 R_pred = have_gyro_ ? R_pred_ : R_;
    const double b = config_.tau / (config_.tau + dt);
    R_ = R_pred * SO3::exp((1.0 - b) * R_meas.minus(R_pred));
  }
  t_ = t;
  R_pred_ = R_;
  t_gyro_ = t;
  have_gyro_ = false;
  return R_;
}

}  // namespace liotrack
