#include "liotrack/odometry/imu_preintegration.hpp"

#include <cmath>
#include <stdexcept>

namespace liotrack {

void ImuNoiseConfig::validate() const {
  const auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  require(positive(gyro_noise), "gyro_noise", "must be > 0");
  require(positive(gyro_noise_scale.x()) && positive(gyro_noise_scale.y()) && positive(gyro_noise_scale.z()),
          "gyro_noise_scale", "must be > 0 on every axis");
  require(positive(accel_noise), "accel_noise", "must be > 0");
  require(positive(gyro_bias_walk), "gyro_bias_walk", "must be > 0");
  require(positive(accel_bias_walk), "accel_bias_walk", "must be > 0");
  require(std::isfinite(gravity) && gravity > 5.0 && gravity < 15.0, "gravity",
          "must be in (5, 15) m/s^2");
}

ImuPreintegration::ImuPreintegration(const ImuNoiseConfig& noise, const ImuBiasEstimate& bias)
    : noise_(noise), bias_(bias) {
  noise_.validate();
}

void ImuPreintegration::reset() {
  dt_ = 0.0;
  dR_ = SO3();
  dv_.setZero();
  dp_.setZero();
  cov_.setZero();
  J_R_bg_.setZero();
  J_v_ba_.setZero();
  J_v_bg_.setZero();
  J_p_ba_.setZero();
  J_p_bg_.setZero();
}

void ImuPreintegration::integrate(const Vec3& acc, const Vec3& gyro, double dt) {
  if (!(std::isfinite(dt) && dt >= 0.0) || !acc.allFinite() || !gyro.allFinite()) {
    throw std::invalid_argument("ImuPreintegration::integrate: non-finite measurement or dt < 0");
  }
  if (dt == 0.0) return;
  meas_.push_back({acc, gyro, dt});
  step(meas_.back());
}

// One step of Forster et al. 2017: the deltas (Eq. 33-35, iterative form), the bias
// Jacobians (App. B) and the covariance (Eq. 62-63). Departure: the specific force is rotated
// by the rotation at the middle of the step, R_m = dR_ik Exp(w dt / 2), instead of dR_ik, which
// makes the scheme second order in dt (Forster's is first order: at 10 Hz with 0.5 rad/s and
// 10 m/s^2 that is 2.5 mm/s of velocity error a step). The Jacobians and the noise propagation
// below are those of this midpoint scheme; they reduce to Forster's for w dt -> 0.
void ImuPreintegration::step(const Measurement& m) {
  const double dt = m.dt;
  const double dt2 = dt * dt;
  const Vec3 a = m.acc - bias_.acc;
  const Vec3 w = m.gyro - bias_.gyro;
  Mat3 Jr;
  Mat3 Jr_half;
  const SO3 dRk = SO3::exp(w * dt, &Jr);
  const SO3 dR_half = SO3::exp(0.5 * w * dt, &Jr_half);
  const Mat3 Rm = (dR_ * dR_half).matrix();
  const Mat3 Rma_hat = Rm * hat(a);
  const Mat3 dRkT = dRk.matrix().transpose();
  const Mat3 dRhT = dR_half.matrix().transpose();
  // Rotation error at the middle of the step: dphi_m = dRh^T dphi_k - Jr(w dt/2) dt/2 eta_g.
  Mat9 A = Mat9::Identity();
  A.block<3, 3>(0, 0) = dRkT;
  A.block<3, 3>(3, 0) = -Rma_hat * dRhT * dt;
  A.block<3, 3>(6, 0) = -0.5 * Rma_hat * dRhT * dt2;
  A.block<3, 3>(6, 3) = Mat3::Identity() * dt;
  Eigen::Matrix<double, 9, 3> Bg = Eigen::Matrix<double, 9, 3>::Zero();
  Bg.block<3, 3>(0, 0) = Jr * dt;
  Bg.block<3, 3>(3, 0) = -0.5 * Rma_hat * Jr_half * dt2;
  Bg.block<3, 3>(6, 0) = -0.25 * Rma_hat * Jr_half * dt2 * dt;
  Eigen::Matrix<double, 9, 3> Ba = Eigen::Matrix<double, 9, 3>::Zero();
  Ba.block<3, 3>(3, 0) = Rm * dt;
  Ba.block<3, 3>(6, 0) = 0.5 * Rm * dt2;
  // Discrete noise: Cov(eta_d) = Cov(eta) / dt (Forster Sec. IV-A). The noise enters with a
  // minus sign (measurement = truth + noise); the sign does not matter for the covariance.
  const Vec3 qg = (noise_.gyro_noise * noise_.gyro_noise_scale).array().square() / dt;
  const double qa = noise_.accel_noise * noise_.accel_noise / dt;
  cov_ = A * cov_ * A.transpose() + Bg * qg.asDiagonal() * Bg.transpose() + qa * Ba * Ba.transpose();

  const Mat3 J_Rm_bg = dRhT * J_R_bg_ - 0.5 * Jr_half * dt;
  J_p_ba_ += J_v_ba_ * dt - 0.5 * Rm * dt2;
  J_p_bg_ += J_v_bg_ * dt - 0.5 * Rma_hat * J_Rm_bg * dt2;
  J_v_ba_ += -Rm * dt;
  J_v_bg_ += -Rma_hat * J_Rm_bg * dt;
  J_R_bg_ = dRkT * J_R_bg_ - Jr * dt;

  dp_ += dv_ * dt + 0.5 * (Rm * a) * dt2;
  dv_ += (Rm * a) * dt;
  dR_ = dR_ * dRk;
  dt_ += dt;
}

void ImuPreintegration::reintegrate(const ImuBiasEstimate& bias) {
  bias_ = bias;
  reset();
  for (const Measurement& m : meas_) step(m);
}

void ImuPreintegration::append(const ImuPreintegration& next) {
  for (const Measurement& m : next.meas_) {
    meas_.push_back(m);
    step(m);
  }
}

void ImuPreintegration::inflate_covariance(double factor) {
  if (!(std::isfinite(factor) && factor > 0.0)) {
    throw std::invalid_argument("ImuPreintegration::inflate_covariance: factor must be > 0");
  }
  cov_ *= factor;
}

PreintegratedDelta ImuPreintegration::corrected(const ImuBiasEstimate& bias) const {
  const Vec3 dba = bias.acc - bias_.acc;
  const Vec3 dbg = bias.gyro - bias_.gyro;
  PreintegratedDelta d;
  d.dR = dR_ * SO3::exp(J_R_bg_ * dbg);
  d.dv = dv_ + J_v_ba_ * dba + J_v_bg_ * dbg;
  d.dp = dp_ + J_p_ba_ * dba + J_p_bg_ * dbg;
  return d;
}

NavState ImuPreintegration::predict(const NavState& i, const Vec3& gravity_world) const {
  const PreintegratedDelta d = corrected(i.bias);
  const SO3& Ri = i.T_world_body.so3();
  const Vec3& pi = i.T_world_body.translation();
  NavState j;
  j.t = i.t + dt_;
  j.bias = i.bias;
  j.v_world = i.v_world + gravity_world * dt_ + Ri * d.dv;
  j.T_world_body = SE3(Ri * d.dR, pi + i.v_world * dt_ + 0.5 * gravity_world * dt_ * dt_ + Ri * d.dp);
  return j;
}

}  // namespace liotrack
