#include "liotrack/tracking/association.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>

namespace liotrack {

double heading(const SO3& R, Vec3* J_out_R) {
  const Mat3 M = R.matrix();
  const Vec3 x = M.col(0);  // body x axis in the frame
  const double yaw = std::atan2(x.y(), x.x());
  if (J_out_R) {
    // R Exp(theta) e1 = x + R (theta x e1) = x - R hat(e1) theta;
    // d atan2(y, x) = (x dy - y dx) / (x^2 + y^2).
    const double n2 = x.x() * x.x() + x.y() * x.y();
    const Eigen::RowVector3d dyaw_dx(-x.y() / n2, x.x() / n2, 0.0);
    *J_out_R = (dyaw_dx * (-M * hat(Vec3::UnitX()))).transpose();
  }
  return yaw;
}

// r_F for fast objects (Sec. III-D, "pose difference based standard"): centre offset and the
// heading difference modulo pi, so that a flipped detection is not an error.
Vec4 pose_difference(const SE3& T_world_obj, const SE3& T_world_obs, Mat46* J_r_obj,
                     Mat46* J_r_obs) {
  Vec3 J_yaw_obj;
  Vec3 J_yaw_obs;
  const double yaw_obj = heading(T_world_obj.so3(), J_r_obj ? &J_yaw_obj : nullptr);
  const double yaw_obs = heading(T_world_obs.so3(), J_r_obs ? &J_yaw_obs : nullptr);
  Vec4 r;
  r.head<3>() = T_world_obs.translation() - T_world_obj.translation();
  r[3] = angle_diff_mod_pi(yaw_obs, yaw_obj);
  // A right perturbation [rho; theta] moves the translation by R rho and the heading by
  // J_yaw . theta (the modulo is locally the identity).
  if (J_r_obj) {
    J_r_obj->setZero();
    J_r_obj->topLeftCorner<3, 3>() = -T_world_obj.rotation();
    J_r_obj->block<1, 3>(3, 3) = -J_yaw_obj.transpose();
  }
  if (J_r_obs) {
    J_r_obs->setZero();
    J_r_obs->topLeftCorner<3, 3>() = T_world_obs.rotation();
    J_r_obs->block<1, 3>(3, 3) = J_yaw_obs.transpose();
  }
  return r;
}

Mat4 pose_difference_covariance(const Mat6& S6, const SO3& R_world_obj) {
  Vec3 J_yaw;
  (void)heading(R_world_obj, &J_yaw);
  Mat46 H = Mat46::Zero();
  H.topLeftCorner<3, 3>().setIdentity();
  H.block<1, 3>(3, 3) = J_yaw.transpose();
  return H * S6 * H.transpose();
}

double mahalanobis_squared(const Vec4& r, const Mat4& S) {
  const Eigen::LLT<Mat4> llt(S);
  if (llt.info() != Eigen::Success) {
    throw std::invalid_argument("mahalanobis_squared: covariance is not positive definite");
  }
  return r.dot(llt.solve(r));
}

Vec6 ndd_factor_residual(const Box3& box_obj, const Box3& box_obs, const BoxGaussianConfig& config) {
  return ndd_residual(box_gaussian(box_obj, config), box_gaussian(box_obs, config));
}

}  // namespace liotrack
