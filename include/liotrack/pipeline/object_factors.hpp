#pragma once
// Object factors of the joint ego-object graph (seed 000, Sec. III-E, Eq. 18): the motion
// factor r_M (CLAV, Eq. 1) and the constant-velocity factor r_V, on object blocks
//   obj<id>/pose@<k>   T_world_obj at sweep k   (Pose block: p + dp, R Exp(dtheta), factor.hpp)
//   obj<id>/vel@<k>    xi = [R^T v; omega]      (Vector block of 6, Eq. 2: body-frame m/s, rad/s)
//
//   r_M(T_i, T_j, xi_i) = diag(1 / (sigma_M sqrt(dt))) Log((T_i Exp(xi_i dt))^-1 T_j)
//   r_V(xi_i, xi_j)     = diag(1 / (sigma_V sqrt(dt))) (xi_j - xi_i)
//   r_P(xi)             = diag(1 / sigma) (xi - xi_0)          (weak prior of a new object)
//   r_E(T, xi)          = L^-1 [p - p0; Log(R0^T R); xi - xi0],  P = L L^T
//                         (the ESKF's posterior (T0, xi0, P) at the window's oldest state:
//                         the information of the detections that left the window)
//
// sigma_M and sigma_V are densities (per sqrt(s)): the spacing dt of object states varies with
// keyframes and missed detections. Jacobians with respect to the block tangents (factor.hpp),
// derived in docs/lio_track.md and checked against numeric ones in the tests.

#include <vector>

#include "liotrack/odometry/factor.hpp"

namespace liotrack {

/// r_M over (pose_i, pose_j, vel_i); 6 residuals [rho; theta].
class ObjectMotionFactor final : public Factor {
 public:
  /// dt > 0 s; sigma (6, > 0): [m; rad] per sqrt(s). std::invalid_argument otherwise.
  ObjectMotionFactor(double dt, const Vec6& sigma);
  [[nodiscard]] int residual_size() const override { return 6; }
  [[nodiscard]] std::vector<int> block_sizes() const override { return {6, 6, 6}; }
  bool evaluate(const double* const* blocks, double* residuals, double* const* jacobians) const override;

 private:
  double dt_;
  Vec6 w_;  // 1 / (sigma sqrt(dt))
};

/// r_V over (vel_i, vel_j); 6 residuals.
class ObjectVelocityFactor final : public Factor {
 public:
  /// dt > 0 s; sigma (6, > 0): [m/s; rad/s] per sqrt(s).
  ObjectVelocityFactor(double dt, const Vec6& sigma);
  [[nodiscard]] int residual_size() const override { return 6; }
  [[nodiscard]] std::vector<int> block_sizes() const override { return {6, 6}; }
  bool evaluate(const double* const* blocks, double* residuals, double* const* jacobians) const override;

 private:
  Vec6 w_;
};

/// r_P over (vel): a Gaussian prior on an object velocity; 6 residuals.
class ObjectVelocityPrior final : public Factor {
 public:
  ObjectVelocityPrior(const Vec6& xi0, const Vec6& sigma);
  [[nodiscard]] int residual_size() const override { return 6; }
  [[nodiscard]] std::vector<int> block_sizes() const override { return {6}; }
  bool evaluate(const double* const* blocks, double* residuals, double* const* jacobians) const override;

 private:
  Vec6 xi0_;
  Vec6 w_;
};

/// r_E over (pose, vel): a Gaussian prior on a whole object state, 12 residuals. Its error is
/// the ESKF's error state [dp (world); dtheta (body); dxi], which is the blocks' own tangent,
/// so P is the ESKF covariance as it stands:
///   d r / d dp = L^-1[:, 0:3],  d r / d dtheta = L^-1[:, 3:6] Jr^-1(Log(R0^T R)),
///   d r / d dxi = L^-1[:, 6:12].
class ObjectStatePrior final : public Factor {
 public:
  /// P: 12x12, finite, symmetric positive definite; std::invalid_argument otherwise.
  ObjectStatePrior(const SE3& T0, const Vec6& xi0, const Eigen::Matrix<double, 12, 12>& P);
  [[nodiscard]] int residual_size() const override { return 12; }
  [[nodiscard]] std::vector<int> block_sizes() const override { return {6, 6}; }
  bool evaluate(const double* const* blocks, double* residuals, double* const* jacobians) const override;

 private:
  SE3 T0_;
  Vec6 xi0_;
  Eigen::Matrix<double, 12, 12> W_;  // L^-1
};

}  // namespace liotrack
