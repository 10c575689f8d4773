#include "liotrack/fusion/obstacle_kalman_filter.hpp"

#include <cmath>
#include <stdexcept>

namespace liotrack {

namespace {

bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

void ObstacleKfConfig::validate() const {
  require(positive_finite(sigma_acc), "sigma_acc", "must be finite and > 0");
  require(std::isfinite(sigma_size_rate) && sigma_size_rate >= 0.0, "sigma_size_rate",
          "must be finite and >= 0");
  require(std::isfinite(sigma_yaw_rate) && sigma_yaw_rate >= 0.0, "sigma_yaw_rate",
          "must be finite and >= 0");
  require(positive_finite(meas_sigma_pos), "meas_sigma_pos", "must be finite and > 0");
  require(positive_finite(meas_sigma_size), "meas_sigma_size", "must be finite and > 0");
  require(positive_finite(meas_sigma_yaw), "meas_sigma_yaw", "must be finite and > 0");
  require(positive_finite(init_sigma_vel), "init_sigma_vel", "must be finite and > 0");
}

ObstacleKalmanFilter::ObstacleKalmanFilter(const ObstacleKfConfig& config) : config_(config) {
  config_.validate();
}

// Eq. 6 as the text describes it: x += vx dt, y += vy dt, everything else constant.
Mat7 ObstacleKalmanFilter::transition(double dt) {
  Mat7 A = Mat7::Identity();
  A(kX, kVx) = dt;
  A(kY, kVy) = dt;
  return A;
}

// Eq. 7 as the text describes it: the measurement is [x y w l psi].
Mat57 ObstacleKalmanFilter::measurement_matrix() {
  Mat57 C = Mat57::Zero();
  C(0, kX) = 1.0;
  C(1, kY) = 1.0;
  C(2, kW) = 1.0;
  C(3, kL) = 1.0;
  C(4, kPsi) = 1.0;
  return C;
}

Mat7 ObstacleKalmanFilter::process_noise(double dt) const {
  Mat7 Q = Mat7::Zero();
  // Discretised white acceleration per axis: q [dt^3/3, dt^2/2; dt^2/2, dt].
  const double q = config_.sigma_acc * config_.sigma_acc;
  const double dt2 = dt * dt;
  for (const auto& [p, v] : {std::pair{kX, kVx}, std::pair{kY, kVy}}) {
    Q(p, p) = q * dt2 * dt / 3.0;
    Q(p, v) = Q(v, p) = q * dt2 / 2.0;
    Q(v, v) = q * dt;
  }
  const double qs = config_.sigma_size_rate * config_.sigma_size_rate * dt;
  Q(kW, kW) = qs;
  Q(kL, kL) = qs;
  Q(kPsi, kPsi) = config_.sigma_yaw_rate * config_.sigma_yaw_rate * dt;
  return Q;
}

Mat5 ObstacleKalmanFilter::measurement_noise() const {
  Vec5 d;
  const double p = config_.meas_sigma_pos * config_.meas_sigma_pos;
  const double s = config_.meas_sigma_size * config_.meas_sigma_size;
  d << p, p, s, s, config_.meas_sigma_yaw * config_.meas_sigma_yaw;
  return d.asDiagonal();
}

void ObstacleKalmanFilter::initialize(const Vec5& y) {
  if (!y.allFinite()) throw std::invalid_argument("ObstacleKalmanFilter::initialize: non-finite measurement");
  x_.setZero();
  x_(kX) = y(0);
  x_(kY) = y(1);
  x_(kW) = y(2);
  x_(kL) = y(3);
  x_(kPsi) = wrap_angle(y(4));
  P_.setZero();
  const Mat5 R = measurement_noise();
  const Mat57 C = measurement_matrix();
  P_ = C.transpose() * R * C;
  const double sv = config_.init_sigma_vel * config_.init_sigma_vel;
  P_(kVx, kVx) = sv;
  P_(kVy, kVy) = sv;
}

void ObstacleKalmanFilter::predict(double dt) {
  if (!std::isfinite(dt) || dt < 0.0) {
    throw std::invalid_argument("ObstacleKalmanFilter::predict: dt must be finite and >= 0");
  }
  const Mat7 A = transition(dt);
  x_ = A * x_;
  x_(kPsi) = wrap_angle(x_(kPsi));
  P_ = A * P_ * A.transpose() + process_noise(dt);
}

KfInnovation ObstacleKalmanFilter::innovation(const Vec5& y) const { return innovation(y, measurement_noise()); }

KfInnovation ObstacleKalmanFilter::innovation(const Vec5& y, const Mat5& R) const {
  const Mat57 C = measurement_matrix();
  KfInnovation inn;
  inn.residual = y - C * x_;
  inn.residual(4) = angle_diff(y(4), x_(kPsi));
  inn.S = C * P_ * C.transpose() + R;
  inn.mahalanobis2 = inn.residual.dot(inn.S.ldlt().solve(inn.residual));
  return inn;
}

KfInnovation ObstacleKalmanFilter::update(const Vec5& y) { return update(y, measurement_noise()); }

KfInnovation ObstacleKalmanFilter::update(const Vec5& y, const Mat5& R) {
  if (!y.allFinite()) throw std::invalid_argument("ObstacleKalmanFilter::update: non-finite measurement");
  if (!R.allFinite()) throw std::invalid_argument("ObstacleKalmanFilter::update: non-finite measurement noise");
  const KfInnovation inn = innovation(y, R);
  const Mat57 C = measurement_matrix();
  // K = P C^T S^-1, computed as (S^-1 C P)^T since S and P are symmetric.
  const Eigen::Matrix<double, 7, 5> K = inn.S.ldlt().solve(C * P_).transpose();
  x_ += K * inn.residual;
  x_(kPsi) = wrap_angle(x_(kPsi));
  const Mat7 IKC = Mat7::Identity() - K * C;
  P_ = IKC * P_ * IKC.transpose() + K * R * K.transpose();
  return inn;
}

void ObstacleKalmanFilter::set_state(const Vec7& x, const Mat7& P) {
  x_ = x;
  x_(kPsi) = wrap_angle(x_(kPsi));
  P_ = 0.5 * (P + P.transpose());
}

}  // namespace liotrack
