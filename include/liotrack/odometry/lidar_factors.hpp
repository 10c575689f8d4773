#pragma once
// LiDAR factors on a body pose block T_world_body, with the LiDAR mounted at T_body_lidar.
//
// PointToPlaneFactor (the tight form: the newest sweep's residuals in the window), one row per
// correspondence k (point p_k in the LiDAR frame, plane n_k^T x + d_k = 0 in the world):
//   r_k = sqrt(w_k) / sigma * ( n_k^T (T_world_body T_body_lidar p_k) + d_k )
// with the robust weight w_k of the registration's last iteration held fixed.
//
// LidarPoseFactor (the loose form: the registration result as a measurement):
//   r = L^T Log( T_meas^-1 T_world_body T_body_lidar ),  L L^T = Omega
// where T_meas = T_world_lidar from scan-to-map registration and Omega its information in
// the SE(3) right tangent at T_meas (RegistrationResult::information).

#include <vector>

#include "liotrack/odometry/factor.hpp"

namespace liotrack {

/// A point-to-plane correspondence: LiDAR-frame point, world-frame plane n^T x + d = 0.
struct PlaneCorrespondence {
  Vec3 point_lidar = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();  ///< unit
  double d = 0.0;               ///< m
  double weight = 1.0;          ///< robust weight in [0, 1]
};

class PointToPlaneFactor final : public Factor {
 public:
  /// sigma: m, standard deviation of a point-to-plane distance.
  PointToPlaneFactor(std::vector<PlaneCorrespondence> correspondences, const SE3& T_body_lidar,
                     double sigma);

  [[nodiscard]] int residual_size() const override { return static_cast<int>(corr_.size()); }
  [[nodiscard]] std::vector<int> block_sizes() const override { return {6}; }
  bool evaluate(const double* const* blocks, double* residuals,
                double* const* jacobians) const override;

 private:
  std::vector<PlaneCorrespondence> corr_;
  SE3 T_body_lidar_;
  double inv_sigma_;
};

class LidarPoseFactor final : public Factor {
 public:
  /// information: 6x6 symmetric positive semi-definite, tangent [rho; theta] at T_meas.
  LidarPoseFactor(const SE3& T_world_lidar_meas, const Mat6& information, const SE3& T_body_lidar);

  [[nodiscard]] int residual_size() const override { return 6; }
  [[nodiscard]] std::vector<int> block_sizes() const override { return {6}; }
  bool evaluate(const double* const* blocks, double* residuals,
                double* const* jacobians) const override;

 private:
  SE3 T_meas_inv_;
  SE3 T_body_lidar_;
  Mat6 sqrt_info_;  // L^T
  Mat6 Ad_lidar_body_;
};

/// L^T with L L^T = information for a symmetric positive semi-definite matrix (eigenvalues
/// below eps * max are dropped), so that |L^T e|^2 = e^T information e.
Eigen::MatrixXd sqrt_information_psd(const Eigen::MatrixXd& information, double eps = 1e-10);

}  // namespace liotrack
