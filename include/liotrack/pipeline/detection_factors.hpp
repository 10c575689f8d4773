#pragma once
// Detection factors of the joint ego-object graph (seed 000, Sec. III-D/E, Eq. 18), between the
// ego pose x<k>/pose (T_world_body; body = IMU in LIO, the LiDAR in LiDAR-only mode) and the
// object pose obj<id>/pose@<k> (T_world_obj, the box centre), for a detection in the LiDAR
// frame. T_world_lidar = T_world_body * T_body_lidar. Either factor can be built with the ego
// pose fixed (loose coupling, or an ego state that left the window): it then has the object
// block only and the ego pose is a constant.
//
// Fast objects, r_F (pose difference, yaw modulo pi), T_lidar_obj = T_world_lidar^-1 T_world_obj:
//   r_F = diag(1 / sigma_F) [ p(T_lidar_obj) - c_det                               (3, m)
//                             angle_diff_mod_pi(heading(R_lidar_obj), yaw_det)     (1, rad)
//                             (R_lidar_obj e_z).x, (R_lidar_obj e_z).y ]            (2, tilt)
//   (the tilt rows hold roll and pitch, which position and heading leave free; they are
//   flip-invariant like the heading term).
//
// Slow objects, r_S (normal-distribution divergence, Eq. 17), with the box Gaussians
// N(t1, S1) of the object (its box size) and N(t2, S2) of the detection in the world,
// S = R D R^T, D = diag(box_variances(size)), W = D^-1/2 R^T (W^T W = S^-1):
//   r_S = sqrt(w) [ W1 (t1 - t2) / sqrt 2                                          (3)
//                   W2 (t1 - t2) / sqrt 2                                          (3)
//                   vec(D1^-1/2 Q D2^1/2 - D1^1/2 Q D2^-1/2) / sqrt 2, Q = R1^T R2 ] (9)
// |r_S|^2 = w NDD exactly (derivation in docs/lio_track.md): the first six give
// 1/2 d^T (S1^-1 + S2^-1) d, the last nine 1/2 tr(S1^-1 S2 + S2^-1 S1 - 2 I). Unlike the
// sorted-eigenvalue residual of geometry's ndd_residual it is smooth everywhere (linear in Q);
// a 180-degree flip of either box changes signs of residuals, not the cost.

#include <optional>

#include "liotrack/geometry/box_gaussian.hpp"
#include "liotrack/odometry/factor.hpp"

namespace liotrack {

using Vec15 = Eigen::Matrix<double, 15, 1>;

/// The 15-component smooth NDD residual of two Gaussians with rotations R1, R2, axis variances
/// v1, v2 (> 0) and means t1, t2: |r|^2 == normal_distribution_divergence.
[[nodiscard]] Vec15 ndd_smooth_residual(const Vec3& t1, const SO3& R1, const Vec3& v1, const Vec3& t2,
                                        const SO3& R2, const Vec3& v2);

class FastDetectionFactor final : public Factor {
 public:
  /// sigma_F (6, > 0): position x y z (m, LiDAR frame), yaw, tilt x, tilt y (rad).
  FastDetectionFactor(const Box3& detection_lidar, const SE3& T_body_lidar, const Vec6& sigma_F,
                      std::optional<SE3> fixed_T_world_body = std::nullopt);
  [[nodiscard]] int residual_size() const override { return 6; }
  [[nodiscard]] std::vector<int> block_sizes() const override {
    return fixed_ ? std::vector<int>{6} : std::vector<int>{6, 6};
  }
  /// Blocks: (ego pose, object pose), or (object pose) with a fixed ego.
  bool evaluate(const double* const* blocks, double* residuals, double* const* jacobians) const override;

 private:
  Box3 det_;
  SE3 T_body_lidar_;
  Vec6 w_;
  std::optional<SE3> fixed_;
};

class SlowDetectionFactor final : public Factor {
 public:
  /// object_size: the track's box size (m); weight w > 0 multiplies the divergence.
  SlowDetectionFactor(const Box3& detection_lidar, const Vec3& object_size, const SE3& T_body_lidar,
                      const BoxGaussianConfig& gaussian, double weight,
                      std::optional<SE3> fixed_T_world_body = std::nullopt);
  [[nodiscard]] int residual_size() const override { return 15; }
  [[nodiscard]] std::vector<int> block_sizes() const override {
    return fixed_ ? std::vector<int>{6} : std::vector<int>{6, 6};
  }
  bool evaluate(const double* const* blocks, double* residuals, double* const* jacobians) const override;

 private:
  Box3 det_;
  Vec3 v_obj_;
  Vec3 v_det_;
  SE3 T_body_lidar_;
  double sqrt_w_;
  std::optional<SE3> fixed_;
};

}  // namespace liotrack
