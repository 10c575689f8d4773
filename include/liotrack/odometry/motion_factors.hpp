#pragma once
// Motion factors without an IMU, and the GNSS position factor.
//
// ConstantVelocityFactor over [pose_i, twist_i, pose_j, twist_j] (LiDAR-only mode), with the
// body twist xi = [v; w] (m/s, rad/s, body frame) and dt = t_j - t_i:
//   r_T  = Log( (T_i Exp(xi_i dt))^-1 T_j )       (6, SE(3) right tangent)
//   r_xi = xi_j - xi_i                            (6)
// whitened by the white-noise-on-acceleration prior (Barfoot, "State Estimation for
// Robotics", Sec. 11.3): Q = [dt^3/3 Qc, dt^2/2 Qc; dt^2/2 Qc, dt Qc],
// Qc = diag(sigma_acc^2 I3, sigma_angacc^2 I3).
//
// GnssPositionFactor over [pose] or [pose, correction] (body = IMU frame, antenna at lever arm
// l_body; the optional correction C = T_world_map carries map-frame poses into the GNSS
// world, see docs/odometry.md):
//   r = L^T ( C (p + R l_body) - p_meas ),  L L^T = Sigma_world^-1
// where p_meas is the fix in the world frame and Sigma_world its covariance rotated there.
//
// PoseBetweenFactor over [pose_i, pose_j] with a measured T_ij and standard deviations
// sigma = [position (3, frame i); rotation (3)]:
//   r = diag(1/sigma) [ R_i^T (p_j - p_i) - p_ij ;  Log( R_ij^T R_i^T R_j ) ]
// (with T_ij = identity: a random walk of a slowly varying transform). With an anchor X the
// residual is that of (T_i X, T_j X): for the GNSS correction C = T_world_map, X = the state's
// map-frame pose, so the walk is measured where the vehicle is, not at the map origin (a
// rotation of C by d rad moves a vehicle 1.5 km from the origin by 1.5 km x d). Jacobians:
// those of (T_i X, T_j X) times M(T) = [I, -R hat(p_X); 0, R_X^T], the blocks' decoupled
// perturbation (p + dp, R Exp(dtheta)) carried to T X.

#include "liotrack/odometry/factor.hpp"

namespace liotrack {

using Mat12 = Eigen::Matrix<double, 12, 12>;

class ConstantVelocityFactor final : public Factor {
 public:
  /// sigma_acc: m/s^2/sqrt(Hz); sigma_angacc: rad/s^2/sqrt(Hz) (white-noise densities).
  ConstantVelocityFactor(double dt, double sigma_acc, double sigma_angacc);

  [[nodiscard]] int residual_size() const override { return 12; }
  [[nodiscard]] std::vector<int> block_sizes() const override { return {6, 6, 6, 6}; }
  bool evaluate(const double* const* blocks, double* residuals,
                double* const* jacobians) const override;

 private:
  double dt_;
  Mat12 sqrt_info_;
};

class GnssPositionFactor final : public Factor {
 public:
  GnssPositionFactor(const Vec3& p_world_meas, const Mat3& covariance_world,
                     const Vec3& lever_arm_body = Vec3::Zero(), bool with_correction = false);

  [[nodiscard]] int residual_size() const override { return 3; }
  [[nodiscard]] std::vector<int> block_sizes() const override {
    return with_correction_ ? std::vector<int>{6, 6} : std::vector<int>{6};
  }
  bool evaluate(const double* const* blocks, double* residuals,
                double* const* jacobians) const override;

 private:
  Vec3 p_meas_;
  Vec3 lever_;
  Mat3 sqrt_info_;
  bool with_correction_;
};

class PoseBetweenFactor final : public Factor {
 public:
  PoseBetweenFactor(const SE3& T_ij, const Vec6& sigmas, const SE3& anchor = SE3());

  [[nodiscard]] int residual_size() const override { return 6; }
  [[nodiscard]] std::vector<int> block_sizes() const override { return {6, 6}; }
  bool evaluate(const double* const* blocks, double* residuals,
                double* const* jacobians) const override;

 private:
  SE3 T_ij_;
  Vec6 inv_sigma_;
  SE3 anchor_;
};

}  // namespace liotrack
