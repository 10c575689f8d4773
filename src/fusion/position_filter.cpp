#include "liotrack/fusion/position_filter.hpp"

#include <cmath>

#include <Eigen/LU>

namespace liotrack {

namespace {

bool usable_sigma(const Vec3& sigma) { return sigma.allFinite() && sigma.minCoeff() > 0.0; }

}  // namespace

void PositionFilterConfig::validate() const {
  require(std::isfinite(sigma_acc) && sigma_acc > 0.0, "position_sigma_acc", "must be finite and > 0");
  require(std::isfinite(sigma_velocity) && sigma_velocity >= 0.0, "velocity_sigma", "must be finite and >= 0");
  require(std::isfinite(gate_chi2) && gate_chi2 >= 0.0, "position_gate_chi2", "must be finite and >= 0");
  require(max_rejections >= 1, "position_max_rejections", "must be >= 1");
  require(std::isfinite(max_gap) && max_gap > 0.0, "max_gap", "must be finite and > 0");
  require(std::isfinite(initial_speed_sigma) && initial_speed_sigma > 0.0, "initial_speed_sigma",
          "must be finite and > 0");
}

PositionFilter::PositionFilter(const PositionFilterConfig& config) : config_(config) { config_.validate(); }

void PositionFilter::restart(double t, const Vec3& position, const Vec3& sigma, const std::optional<Vec3>& velocity) {
  t_ = t;
  p_ = position;
  const bool use_v = velocity && velocity->allFinite() && config_.sigma_velocity > 0.0;
  v_ = use_v ? *velocity : Vec3::Zero();
  const double sv = use_v ? config_.sigma_velocity : config_.initial_speed_sigma;
  const Vec3 sp = usable_sigma(sigma) ? sigma : Vec3::Zero();
  for (int k = 0; k < 3; ++k) P_[static_cast<std::size_t>(k)] << sp(k) * sp(k), 0.0, 0.0, sv * sv;
  rejections_in_row_ = 0;
}

PositionFixUse PositionFilter::update(double t, const Vec3& position, const Vec3& sigma,
                                      const std::optional<Vec3>& velocity) {
  if (!position.allFinite() || !std::isfinite(t)) {
    // Nothing to restart from: the state (if any) stays as it was.
    ++rejected_total_;
    return PositionFixUse::Rejected;
  }
  if (!t_ || !(t > *t_) || t - *t_ > config_.max_gap || !usable_sigma(sigma)) {
    restart(t, position, sigma, velocity);
    return PositionFixUse::Restart;
  }
  const double dt = t - *t_;
  const double q = config_.sigma_acc * config_.sigma_acc;
  Eigen::Matrix2d F;
  F << 1.0, dt, 0.0, 1.0;
  Eigen::Matrix2d Q;
  Q << q * dt * dt * dt / 3.0, q * dt * dt / 2.0, q * dt * dt / 2.0, q * dt;
  // Predict every axis; gate the fix on its position innovations.
  std::array<Eigen::Matrix2d, 3> M;
  Vec3 p_pred, v_pred;
  double d2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    const auto i = static_cast<std::size_t>(k);
    M[i] = F * P_[i] * F.transpose() + Q;
    p_pred(k) = p_(k) + dt * v_(k);
    v_pred(k) = v_(k);
    const double r = position(k) - p_pred(k);
    d2 += r * r / (M[i](0, 0) + sigma(k) * sigma(k));
  }
  const bool rejected = config_.gate_chi2 > 0.0 && !(d2 <= config_.gate_chi2);  // NaN d2 is rejected
  if (rejected) ++rejected_total_;
  if (rejected && ++rejections_in_row_ >= config_.max_rejections) {
    restart(t, position, sigma, velocity);
    return PositionFixUse::Restart;
  }
  if (!rejected) rejections_in_row_ = 0;
  const bool use_v = velocity && velocity->allFinite() && config_.sigma_velocity > 0.0;
  const double rv = config_.sigma_velocity * config_.sigma_velocity;
  for (int k = 0; k < 3; ++k) {
    const auto i = static_cast<std::size_t>(k);
    Eigen::Vector2d x(p_pred(k), v_pred(k));
    Eigen::Matrix2d P = M[i];
    // Sequential scalar updates (independent measurement noises): position, then velocity.
    // Joseph form keeps P symmetric and positive.
    auto scalar_update = [&](int row, double z, double r_var) {
      const Eigen::Vector2d h = Eigen::Vector2d::Unit(row);
      const double s = P(row, row) + r_var;
      const Eigen::Vector2d K = P.col(row) / s;
      x += K * (z - x(row));
      const Eigen::Matrix2d I_KH = Eigen::Matrix2d::Identity() - K * h.transpose();
      P = I_KH * P * I_KH.transpose() + r_var * K * K.transpose();
    };
    if (!rejected) scalar_update(0, position(k), sigma(k) * sigma(k));
    if (use_v) scalar_update(1, (*velocity)(k), rv);
    p_(k) = x(0);
    v_(k) = x(1);
    P_[i] = P;
  }
  t_ = t;
  return rejected ? PositionFixUse::Rejected : PositionFixUse::Fused;
}

}  // namespace liotrack
