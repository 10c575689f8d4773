#include "liotrack/tracking/ab3dmot_filter.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

namespace liotrack {

namespace {


// AB3DMOT's within_range(): yaw into [-pi, pi).
double within_range(double a) {
  if (a >= kPi) a -= 2.0 * kPi;
  if (a < -kPi) a += 2.0 * kPi;
  return a;
}

void require_positive(double x, const char* field) {
  require(std::isfinite(x) && x > 0.0, field, "must be finite and > 0");
}

}  // namespace

void Ab3dmotFilterConfig::validate() const {
  require_positive(initial_variance, "initial_variance");
  require_positive(initial_velocity_variance, "initial_velocity_variance");
  require_positive(process_variance, "process_variance");
  require_positive(process_velocity_variance, "process_velocity_variance");
  require_positive(measurement_variance, "measurement_variance");
}

Ab3dmotFilter::Ab3dmotFilter(const Ab3dmotFilterConfig& config, const Box3& first_box)
    : config_(config) {
  config_.validate();
  x_ << first_box.center, within_range(first_box.yaw), first_box.size, Vec3::Zero();
  P_.setIdentity();
  P_ *= config_.initial_variance;
  P_.bottomRightCorner<3, 3>() = Mat3::Identity() * config_.initial_velocity_variance;
}

void Ab3dmotFilter::predict(double frames) {
  if (!std::isfinite(frames) || frames < 0.0) {
    throw std::invalid_argument("Ab3dmotFilter::predict: frames must be finite and >= 0, got " +
                                std::to_string(frames));
  }
  Mat10 F = Mat10::Identity();
  F.block<3, 3>(0, 7) = Mat3::Identity() * frames;
  Vec10 q = Vec10::Constant(config_.process_variance * frames);
  q.tail<3>().setConstant(config_.process_velocity_variance * frames);
  x_ = F * x_;
  P_ = F * P_ * F.transpose();
  P_.diagonal() += q;
  x_[3] = within_range(x_[3]);
}

void Ab3dmotFilter::update(const Box3& box) {
  // AB3DMOT's orientation correction: make the predicted and observed yaw differ by less than
  // 90 degrees by turning the state, then unwrap the > 270 degree case.
  double obs_yaw = within_range(box.yaw);
  double& yaw = x_[3];
  yaw = within_range(yaw);
  const double d = std::abs(obs_yaw - yaw);
  if (d > 0.5 * kPi && d < 1.5 * kPi) yaw = within_range(yaw + kPi);
  if (std::abs(obs_yaw - yaw) >= 1.5 * kPi) yaw += obs_yaw > 0.0 ? 2.0 * kPi : -2.0 * kPi;

  Eigen::Matrix<double, 7, 1> z;
  z << box.center, obs_yaw, box.size;
  const Eigen::Matrix<double, 7, 1> y = z - x_.head<7>();
  Eigen::Matrix<double, 7, 7> S = P_.topLeftCorner<7, 7>();
  S.diagonal().array() += config_.measurement_variance;
  const Eigen::LLT<Eigen::Matrix<double, 7, 7>> llt(S);
  const Eigen::Matrix<double, 10, 7> K = llt.solve(P_.leftCols<7>().transpose()).transpose();
  x_ += K * y;
  P_ -= K * P_.topRows<7>();
  P_ = 0.5 * (P_ + P_.transpose());
  x_[3] = within_range(x_[3]);
}

Box3 Ab3dmotFilter::box() const {
  Box3 b;
  b.center = x_.head<3>();
  b.yaw = x_[3];
  b.size = x_.segment<3>(4).cwiseMax(1e-3);  // never a degenerate box for the overlaps
  return b;
}

}  // namespace liotrack
