#pragma once
// Association costs between a track and a detection (seed 000, Sec. III-D), written as the
// residuals of the joint optimiser's detection factors so that association and optimisation
// use the same error (the seed's argument against re-linearisation):
//
//   fast objects, r_F (pose difference):  r = [p_obs - p_obj; angle_diff_mod_pi(yaw_obs, yaw_obj)]
//     (m, m, m, rad), cost = r^T S^-1 r with S the ESKF's innovation covariance mapped to r
//     (pose_difference_covariance); a 180-degree flip of the detection costs nothing.
//   slow objects, r_S (NDD, Eq. 17): ndd_residual(); cost = |r_S|^2 = ndd(box_obj, box_obs).
//   AB3DMOT baseline: 3D GIoU (geometry/overlap.hpp).
//
// The fast/slow choice (FastSlowState) follows the ESKF speed with hysteresis.

#include "liotrack/geometry/box.hpp"
#include "liotrack/geometry/box_gaussian.hpp"

namespace liotrack {

using Vec4 = Eigen::Matrix<double, 4, 1>;
using Mat4 = Eigen::Matrix<double, 4, 4>;
using Mat46 = Eigen::Matrix<double, 4, 6>;

/// Heading (azimuth of the body x axis) of a rotation; J_out_R = d yaw / d theta for a right
/// perturbation R Exp(theta) (a 1x3 row, returned as a Vec3).
[[nodiscard]] double heading(const SO3& R, Vec3* J_out_R = nullptr);

/// r_F: the pose difference of an observation from an object pose, with Jacobians w.r.t. right
/// SE(3) perturbations [rho; theta] of either pose (se3.hpp). For the ego pose of the factor,
/// T_world_obs = T_world_lidar * T_lidar_obj gives J_r_lidar = J_r_obs * Ad(T_lidar_obj^-1).
[[nodiscard]] Vec4 pose_difference(const SE3& T_world_obj, const SE3& T_world_obs,
                                   Mat46* J_r_obj = nullptr, Mat46* J_r_obs = nullptr);

/// Covariance of r_F from the 6x6 innovation covariance S6 = P_pose + V of the decoupled error
/// [dp; dtheta] (ObjectEskf): S4 = H S6 H^T, H = [I 0; 0 d yaw/d theta].
[[nodiscard]] Mat4 pose_difference_covariance(const Mat6& S6, const SO3& R_world_obj);

/// r^T S^-1 r. Throws std::invalid_argument unless S is positive definite.
[[nodiscard]] double mahalanobis_squared(const Vec4& r, const Mat4& S);

/// r_S: the NDD of the track box and the detection box as a residual (|r_S|^2 == ndd()).
[[nodiscard]] Vec6 ndd_factor_residual(const Box3& box_obj, const Box3& box_obs,
                                       const BoxGaussianConfig& config = {});

/// The fast/slow flag of a track with hysteresis: becomes fast above `enter` (m/s), slow again
/// below `exit` (m/s), exit <= enter.
struct FastSlowState {
  bool fast = false;
  bool update(double speed, double enter, double exit) {
    fast = fast ? speed >= exit : speed > enter;
    return fast;
  }
};

}  // namespace liotrack
