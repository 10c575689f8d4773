#include "liotrack/odometry/lidar_factors.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>

namespace liotrack {

namespace {

template <int R, int C>
using RowMap = Eigen::Map<Eigen::Matrix<double, R, C, Eigen::RowMajor>>;

// The decoupled pose perturbation [dp; dtheta] of factor.hpp as an SE(3) right perturbation
// tau = [R^T dp; dtheta] (first order).
Mat6 decoupled_to_right(const Mat3& R) {
  Mat6 D = Mat6::Identity();
  D.topLeftCorner<3, 3>() = R.transpose();
  return D;
}

}  // namespace

Eigen::MatrixXd sqrt_information_psd(const Eigen::MatrixXd& information, double eps) {
  const Eigen::MatrixXd S = 0.5 * (information + information.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S);
  const Eigen::VectorXd ev = es.eigenvalues();
  const double max_ev = ev.size() > 0 ? ev.maxCoeff() : 0.0;
  Eigen::VectorXd s = Eigen::VectorXd::Zero(ev.size());
  for (Eigen::Index i = 0; i < ev.size(); ++i) {
    if (ev[i] > eps * max_ev && ev[i] > 0.0) s[i] = std::sqrt(ev[i]);
  }
  return s.asDiagonal() * es.eigenvectors().transpose();
}

PointToPlaneFactor::PointToPlaneFactor(std::vector<PlaneCorrespondence> correspondences,
                                       const SE3& T_body_lidar, double sigma)
    : corr_(std::move(correspondences)), T_body_lidar_(T_body_lidar) {
  if (!(std::isfinite(sigma) && sigma > 0.0)) {
    throw std::invalid_argument("PointToPlaneFactor: sigma must be > 0");
  }
  if (corr_.empty()) throw std::invalid_argument("PointToPlaneFactor: no correspondences");
  inv_sigma_ = 1.0 / sigma;
}

bool PointToPlaneFactor::evaluate(const double* const* blocks, double* residuals,
                                  double* const* jacobians) const {
  const SE3 T = read_pose(blocks[0]);
  const Mat3 R = T.rotation();
  const Vec3& t = T.translation();
  double* J = jacobians ? jacobians[0] : nullptr;
  for (std::size_t k = 0; k < corr_.size(); ++k) {
    const PlaneCorrespondence& c = corr_[k];
    const double s = std::sqrt(c.weight) * inv_sigma_;
    const Vec3 q_body = T_body_lidar_ * c.point_lidar;
    const Vec3 q_world = R * q_body + t;
    residuals[k] = s * (c.normal.dot(q_world) + c.d);
    if (J) {
      // d/d(dp) = n^T, d/d(dtheta) = -n^T R hat(q_body).
      const Vec3 Rn = R.transpose() * c.normal;
      const Vec3 jt = q_body.cross(Rn);  // (-hat(q)^T R^T n) = q x (R^T n)
      double* row = J + 6 * k;
      for (int a = 0; a < 3; ++a) {
        row[a] = s * c.normal[a];
        row[3 + a] = s * jt[a];
      }
    }
  }
  return true;
}

LidarPoseFactor::LidarPoseFactor(const SE3& T_world_lidar_meas, const Mat6& information,
                                 const SE3& T_body_lidar)
    : T_meas_inv_(T_world_lidar_meas.inverse()), T_body_lidar_(T_body_lidar) {
  if (!information.allFinite()) throw std::invalid_argument("LidarPoseFactor: non-finite information");
  sqrt_info_ = sqrt_information_psd(information);
  Ad_lidar_body_ = T_body_lidar.inverse().adjoint();
}

// e = Log(T_meas^-1 X T_bl); X Exp(tau) T_bl = X T_bl Exp(Ad(T_bl^-1) tau), so
// de/dtau = Jr^-1(e) Ad(T_bl^-1), and tau = D [dp; dtheta].
bool LidarPoseFactor::evaluate(const double* const* blocks, double* residuals,
                               double* const* jacobians) const {
  const SE3 X = read_pose(blocks[0]);
  const Vec6 e = (T_meas_inv_ * X * T_body_lidar_).log();
  Eigen::Map<Vec6>{residuals} = sqrt_info_ * e;
  if (jacobians && jacobians[0]) {
    RowMap<6, 6>{jacobians[0]} = sqrt_info_ * SE3::right_jacobian_inverse(e) * Ad_lidar_body_ *
                                 decoupled_to_right(X.rotation());
  }
  return true;
}

}  // namespace liotrack
