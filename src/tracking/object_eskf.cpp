#include "liotrack/tracking/object_eskf.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace liotrack {

namespace {

void require_sigma(const Vec3& s, const char* field) {
  require(s.allFinite() && (s.array() > 0.0).all(), field, "every component must be finite and > 0");
}

Mat3 diag_sq(const Vec3& s) { return s.array().square().matrix().asDiagonal(); }

// D(R) = diag(R, I): maps an SE(3) right perturbation [rho; theta] of T = (R, p) to the
// decoupled error [dp; dtheta] of Eqs. 5-6 (to first order: T Exp(eps) = (R Exp(theta), p + R rho)).
Mat6 decoupling(const Mat3& R) {
  Mat6 D = Mat6::Identity();
  D.topLeftCorner<3, 3>() = R;
  return D;
}

}  // namespace

void EskfConfig::validate() const {
  require_sigma(sigma_velocity, "sigma_velocity");
  require_sigma(sigma_angular, "sigma_angular");
  require_sigma(sigma_acceleration, "sigma_acceleration");
  require_sigma(sigma_angular_acceleration, "sigma_angular_acceleration");
  require_sigma(initial_sigma_velocity, "initial_sigma_velocity");
  require_sigma(initial_sigma_angular, "initial_sigma_angular");
  require_sigma(obs_sigma_position, "obs_sigma_position");
  require_sigma(obs_sigma_rotation, "obs_sigma_rotation");
}

Mat6 EskfConfig::observation_covariance(const SO3& R_world_lidar) const {
  Mat6 V = Mat6::Zero();
  const Mat3 R = R_world_lidar.matrix();
  V.topLeftCorner<3, 3>() = R * diag_sq(obs_sigma_position) * R.transpose();
  V.bottomRightCorner<3, 3>() = diag_sq(obs_sigma_rotation);
  return V;
}

ObjectEskf::ObjectEskf(const EskfConfig& config) : config_(config) { config_.validate(); }

ObjectEskf::ObjectEskf(const EskfConfig& config, const SE3& T_world_obs, const Mat6& V)
    : config_(config), T_world_obj_(T_world_obs) {
  config_.validate();
  P_.topLeftCorner<6, 6>() = V;
  if (config_.velocity == EskfVelocity::Estimated) {
    P_.block<3, 3>(6, 6) = diag_sq(config_.initial_sigma_velocity);
    P_.block<3, 3>(9, 9) = diag_sq(config_.initial_sigma_angular);
  }
}

// Eq. 7. The nominal motion is T' = T E with E = Exp(xi dt). Write the error before the step
// as an SE(3) right perturbation eps = D(R)^-1 [dp; dtheta]; then T Exp(eps) E = T E
// Exp(Ad(E^-1) eps), and a velocity error adds Exp(Jr(xi dt) dxi dt) on the right. Back in
// decoupled form: F_pose = D(R') Ad(E^-1) D(R)^-1, F_vel = D(R') Jr(xi dt) dt, F_vv = I.
Mat12 ObjectEskf::transition_jacobian(const SE3& T, const Vec6& xi, double dt) {
  Mat6 Jr;
  const SE3 E = SE3::exp(xi * dt, &Jr);
  const Mat3 R = T.rotation();
  const Mat3 R_next = R * E.rotation();
  Mat6 D_inv = Mat6::Identity();
  D_inv.topLeftCorner<3, 3>() = R.transpose();
  const Mat6 D_next = decoupling(R_next);
  Mat12 F = Mat12::Identity();
  F.topLeftCorner<6, 6>() = D_next * E.inverse().adjoint() * D_inv;
  F.topRightCorner<6, 6>() = D_next * Jr * dt;
  return F;
}

Mat3 ObjectEskf::reset_jacobian(const Vec3& dtheta) { return Mat3::Identity() - 0.5 * hat(dtheta); }

void ObjectEskf::predict(double dt) {
  if (!std::isfinite(dt) || dt < 0.0) {
    throw std::invalid_argument("ObjectEskf::predict: dt must be finite and >= 0, got " +
                                std::to_string(dt));
  }
  if (dt == 0.0) return;
  const Mat12 F = transition_jacobian(T_world_obj_, xi_, dt);
  T_world_obj_ = T_world_obj_ * SE3::exp(xi_ * dt);  // Eq. 1
  Mat12 Q = Mat12::Zero();
  const double dt2 = dt * dt;
  const Mat3 R = T_world_obj_.rotation();
  // Eqs. 3-4: the noise on the simplified velocity, integrated over the step (Sola's
  // convention for noise on a velocity input: variance sigma^2 dt^2). Body axes for the
  // position part, rotated into the world because dp is a world-frame error.
  Q.block<3, 3>(0, 0) = R * diag_sq(config_.sigma_velocity) * R.transpose() * dt2;
  Q.block<3, 3>(3, 3) = diag_sq(config_.sigma_angular) * dt2;
  if (config_.velocity == EskfVelocity::Estimated) {
    Q.block<3, 3>(6, 6) = diag_sq(config_.sigma_acceleration) * dt2;
    Q.block<3, 3>(9, 9) = diag_sq(config_.sigma_angular_acceleration) * dt2;
  } else {
    // The paper's filter has no velocity error state: keep its block (and cross terms) zero.
    P_.rightCols<6>().setZero();
    P_.bottomRows<6>().setZero();
  }
  P_ = F * P_ * F.transpose() + Q;
  P_ = 0.5 * (P_ + P_.transpose());
}

EskfUpdate ObjectEskf::update(const SE3& T_world_obs, const Mat6& V) {
  EskfUpdate out;
  const SO3& R = T_world_obj_.so3();
  out.z.head<3>() = T_world_obs.translation() - T_world_obj_.translation();  // Eq. 8
  out.z.tail<3>() = R.inverse().compose(T_world_obs.so3()).log();
  out.S = P_.topLeftCorner<6, 6>() + V;  // H = I_6 on the pose block
  const Eigen::LLT<Mat6> llt(out.S);
  if (llt.info() != Eigen::Success) {
    throw std::invalid_argument("ObjectEskf::update: innovation covariance is not positive definite");
  }
  // K = P H^T S^-1 (Eq. 9), a 12 x 6 matrix: rows of P's left six columns times S^-1.
  const Eigen::Matrix<double, 12, 6> K = llt.solve(P_.leftCols<6>().transpose()).transpose();
  out.dx = K * out.z;  // Eq. 10 (h(dx) = 0 before the update: the error was reset)
  out.nis = out.z.dot(llt.solve(out.z));
  // Eq. 11: inject.
  T_world_obj_.translation() += out.dx.head<3>();
  T_world_obj_.so3() = R.compose(SO3::exp(out.dx.segment<3>(3)));
  if (config_.velocity == EskfVelocity::Estimated) xi_ += out.dx.tail<6>();
  // Eq. 12, then the reset of Eq. 13.
  P_ -= K * P_.topRows<6>();
  Mat12 J = Mat12::Identity();
  J.block<3, 3>(3, 3) = reset_jacobian(out.dx.segment<3>(3));
  P_ = J * P_ * J.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
  return out;
}

void ObjectEskf::reset_to(const SE3& T_world_obs, const Mat6& V) {
  T_world_obj_ = T_world_obs;
  P_.topRows<6>().setZero();
  P_.leftCols<6>().setZero();
  P_.topLeftCorner<6, 6>() = V;
}

void ObjectEskf::set_velocity(const Vec6& xi, const Mat6* covariance) {
  if (!xi.allFinite()) throw std::invalid_argument("ObjectEskf::set_velocity: non-finite velocity");
  xi_ = xi;
  if (covariance && config_.velocity == EskfVelocity::Estimated) {
    P_.rightCols<6>().setZero();
    P_.bottomRows<6>().setZero();
    P_.bottomRightCorner<6, 6>() = *covariance;
  }
}

// A reparametrisation, not an estimate: R' = R Rz(pi), and with D = Rz(pi)^T = diag(-1, -1, 1)
// the body quantities become rho' = D rho, omega' = D omega, dtheta' = D dtheta. Then
// R' Exp(D xi t) = R Exp(xi t) Rz(pi) (conjugation by Rz(pi)), so positions predicted from the
// flipped state are the same.
void ObjectEskf::flip_heading() {
  const SO3 Rz_pi = SO3::rot_z(std::numbers::pi);
  T_world_obj_.so3() = T_world_obj_.so3().compose(Rz_pi);
  const Vec3 d(-1.0, -1.0, 1.0);
  xi_.head<3>() = xi_.head<3>().cwiseProduct(d);
  xi_.tail<3>() = xi_.tail<3>().cwiseProduct(d);
  Vec12 g = Vec12::Ones();
  g.segment<3>(3) = d;
  g.segment<3>(6) = d;
  g.segment<3>(9) = d;
  P_ = g.asDiagonal() * P_ * g.asDiagonal();
}

}  // namespace liotrack
