#pragma once
// The IMU preintegration factor and the bias random-walk factor (Forster et al. 2017, Sec. VI).
//
// ImuFactor over [pose_i, vel_i, bias_i, pose_j, vel_j] (bias block [b_a; b_g]), with the
// deltas corrected to first order for bias_i (Eq. 44) and g the world gravity vector:
//   r_R = Log( dR(b)^T R_i^T R_j )
//   r_v = R_i^T (v_j - v_i - g dt) - dv(b)
//   r_p = R_i^T (p_j - p_i - v_i dt - 1/2 g dt^2) - dp(b)                    (Eq. 45)
// whitened by the preintegration covariance: r = L^T [r_R; r_v; r_p], L L^T = Sigma^-1.
//
// BiasRandomWalkFactor over [bias_i, bias_j]:
//   r = diag(1 / (sigma_walk sqrt(dt))) (b_j - b_i)
// with the accelerometer and gyro random walks of ImuNoiseConfig.

#include <memory>

#include "liotrack/odometry/factor.hpp"
#include "liotrack/odometry/imu_preintegration.hpp"

namespace liotrack {

class ImuFactor final : public Factor {
 public:
  /// Keeps a copy of the preintegration (its deltas, covariance and bias Jacobians).
  ImuFactor(const ImuPreintegration& preintegration, const Vec3& gravity_world);

  [[nodiscard]] int residual_size() const override { return 9; }
  [[nodiscard]] std::vector<int> block_sizes() const override { return {6, 3, 6, 6, 3}; }
  bool evaluate(const double* const* blocks, double* residuals,
                double* const* jacobians) const override;

  [[nodiscard]] const ImuPreintegration& preintegration() const { return preint_; }
  /// Unwhitened residual [r_R; r_v; r_p] for plain states (diagnostics, tests).
  [[nodiscard]] Eigen::Matrix<double, 9, 1> error(const NavState& i, const NavState& j) const;

 private:
  ImuPreintegration preint_;
  Vec3 gravity_;
  Mat9 sqrt_info_;  // L^T
};

class BiasRandomWalkFactor final : public Factor {
 public:
  BiasRandomWalkFactor(double dt, const ImuNoiseConfig& noise);

  [[nodiscard]] int residual_size() const override { return 6; }
  [[nodiscard]] std::vector<int> block_sizes() const override { return {6, 6}; }
  bool evaluate(const double* const* blocks, double* residuals,
                double* const* jacobians) const override;

 private:
  Vec6 inv_sigma_;
};

}  // namespace liotrack
