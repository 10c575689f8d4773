#include "liotrack/odometry/motion_factors.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>
#include <string>

namespace liotrack {

namespace {

template <int R, int C>
using RowMap = Eigen::Map<Eigen::Matrix<double, R, C, Eigen::RowMajor>>;

Mat6 decoupled_to_right(const Mat3& R) {
  Mat6 D = Mat6::Identity();
  D.topLeftCorner<3, 3>() = R.transpose();
  return D;
}

template <int N>
Eigen::Matrix<double, N, N> sqrt_info_of(const Eigen::Matrix<double, N, N>& cov, const char* who) {
  const Eigen::Matrix<double, N, N> info = cov.inverse();
  const Eigen::LLT<Eigen::Matrix<double, N, N>> llt(0.5 * (info + info.transpose()));
  if (llt.info() != Eigen::Success) {
    throw std::invalid_argument(std::string(who) + ": covariance is not positive definite");
  }
  return llt.matrixL().transpose();
}

}  // namespace

ConstantVelocityFactor::ConstantVelocityFactor(double dt, double sigma_acc, double sigma_angacc)
    : dt_(dt) {
  if (!(std::isfinite(dt) && dt > 0.0) || !(sigma_acc > 0.0) || !(sigma_angacc > 0.0)) {
    throw std::invalid_argument("ConstantVelocityFactor: dt and sigmas must be > 0");
  }
  Mat6 Qc = Mat6::Zero();
  Qc.diagonal() << Vec3::Constant(sigma_acc * sigma_acc), Vec3::Constant(sigma_angacc * sigma_angacc);
  Mat12 Q;
  Q << dt * dt * dt / 3.0 * Qc, dt * dt / 2.0 * Qc, dt * dt / 2.0 * Qc, dt * Qc;
  sqrt_info_ = sqrt_info_of<12>(Q, "ConstantVelocityFactor");
}

// A = T_i Exp(xi_i dt), E = A^-1 T_j, e = Log(E):
//   de/dtau_i = -Jr^-1(e) Ad(T_j^-1 T_i),  de/dxi_i = -Jr^-1(e) Ad(E^-1) Jr(xi_i dt) dt,
//   de/dtau_j = Jr^-1(e)   (right perturbations tau, then tau = D [dp; dtheta]).
bool ConstantVelocityFactor::evaluate(const double* const* blocks, double* residuals,
                                      double* const* jacobians) const {
  const SE3 Ti = read_pose(blocks[0]);
  const Eigen::Map<const Vec6> xi_i(blocks[1]);
  const SE3 Tj = read_pose(blocks[2]);
  const Eigen::Map<const Vec6> xi_j(blocks[3]);
  Mat6 Jr_step;
  const SE3 step = SE3::exp(xi_i * dt_, &Jr_step);
  const SE3 E = (Ti * step).inverse() * Tj;
  const Vec6 e = E.log();
  Eigen::Matrix<double, 12, 1> r;
  r << e, xi_j - xi_i;
  Eigen::Map<Eigen::Matrix<double, 12, 1>>{residuals} = sqrt_info_ * r;
  if (!jacobians) return true;
  const Mat6 JrInv = SE3::right_jacobian_inverse(e);
  if (jacobians[0]) {
    Eigen::Matrix<double, 12, 6> J = Eigen::Matrix<double, 12, 6>::Zero();
    J.topRows<6>() = -JrInv * (Tj.inverse() * Ti).adjoint() * decoupled_to_right(Ti.rotation());
    RowMap<12, 6>{jacobians[0]} = sqrt_info_ * J;
  }
  if (jacobians[1]) {
    Eigen::Matrix<double, 12, 6> J;
    J.topRows<6>() = -JrInv * E.inverse().adjoint() * Jr_step * dt_;
    J.bottomRows<6>() = -Mat6::Identity();
    RowMap<12, 6>{jacobians[1]} = sqrt_info_ * J;
  }
  if (jacobians[2]) {
    Eigen::Matrix<double, 12, 6> J = Eigen::Matrix<double, 12, 6>::Zero();
    J.topRows<6>() = JrInv * decoupled_to_right(Tj.rotation());
    RowMap<12, 6>{jacobians[2]} = sqrt_info_ * J;
  }
  if (jacobians[3]) {
    Eigen::Matrix<double, 12, 6> J = Eigen::Matrix<double, 12, 6>::Zero();
    J.bottomRows<6>() = Mat6::Identity();
    RowMap<12, 6>{jacobians[3]} = sqrt_info_ * J;
  }
  return true;
}

GnssPositionFactor::GnssPositionFactor(const Vec3& p_world_meas, const Mat3& covariance_world,
                                       const Vec3& lever_arm_body, bool with_correction)
    : p_meas_(p_world_meas), lever_(lever_arm_body), with_correction_(with_correction) {
  if (!p_world_meas.allFinite() || !covariance_world.allFinite() || !lever_arm_body.allFinite()) {
    throw std::invalid_argument("GnssPositionFactor: non-finite input");
  }
  sqrt_info_ = sqrt_info_of<3>(covariance_world, "GnssPositionFactor");
}

// a = p + R l (antenna in the map frame), r = L^T (R_c a + t_c - p_meas):
//   d/d(dp) = R_c, d/d(dtheta) = -R_c R hat(l), d/d(dt_c) = I, d/d(dtheta_c) = -R_c hat(a).
bool GnssPositionFactor::evaluate(const double* const* blocks, double* residuals,
                                  double* const* jacobians) const {
  const SE3 T = read_pose(blocks[0]);
  const Mat3 R = T.rotation();
  const Vec3 a = T.translation() + R * lever_;
  const SE3 C = with_correction_ ? read_pose(blocks[1]) : SE3();
  const Mat3 Rc = C.rotation();
  Eigen::Map<Vec3>{residuals} = sqrt_info_ * (Rc * a + C.translation() - p_meas_);
  if (!jacobians) return true;
  if (jacobians[0]) {
    Eigen::Matrix<double, 3, 6> J;
    J.leftCols<3>() = Rc;
    J.rightCols<3>() = -Rc * R * hat(lever_);
    RowMap<3, 6>{jacobians[0]} = sqrt_info_ * J;
  }
  if (with_correction_ && jacobians[1]) {
    Eigen::Matrix<double, 3, 6> J;
    J.leftCols<3>() = Mat3::Identity();
    J.rightCols<3>() = -Rc * hat(a);
    RowMap<3, 6>{jacobians[1]} = sqrt_info_ * J;
  }
  return true;
}

PoseBetweenFactor::PoseBetweenFactor(const SE3& T_ij, const Vec6& sigmas, const SE3& anchor)
    : T_ij_(T_ij), anchor_(anchor) {
  if (!(sigmas.minCoeff() > 0.0) || !sigmas.allFinite()) {
    throw std::invalid_argument("PoseBetweenFactor: sigmas must be > 0");
  }
  inv_sigma_ = sigmas.cwiseInverse();
}

// e_p = R_i^T (p_j - p_i) - p_ij: d/d(dp_i) = -R_i^T, d/d(dp_j) = R_i^T,
//   d/d(dtheta_i) = hat(R_i^T (p_j - p_i));
// e_R = Log(R_ij^T R_i^T R_j): d/d(dtheta_i) = -Jr^-1(e_R) R_j^T R_i, d/d(dtheta_j) = Jr^-1(e_R).
bool PoseBetweenFactor::evaluate(const double* const* blocks, double* residuals,
                                 double* const* jacobians) const {
  const SE3 Ti0 = read_pose(blocks[0]);
  const SE3 Tj0 = read_pose(blocks[1]);
  const SE3 Ti = Ti0 * anchor_;
  const SE3 Tj = Tj0 * anchor_;
  const Mat3 RiT = Ti.rotation().transpose();
  const Vec3 dp = RiT * (Tj.translation() - Ti.translation());
  const Vec3 eR = (T_ij_.so3().inverse() * Ti.so3().inverse() * Tj.so3()).log();
  Vec6 r;
  r << dp - T_ij_.translation(), eR;
  Eigen::Map<Vec6>{residuals} = inv_sigma_.cwiseProduct(r);
  if (!jacobians) return true;
  const Mat3 JrInv = SO3::right_jacobian_inverse(eR);
  // The blocks' decoupled perturbation (p + dp, R Exp(dtheta)) seen on T X:
  //   dp' = dp - R hat(p_X) dtheta,  dtheta' = R_X^T dtheta.
  const auto anchored = [&](const SE3& T) {
    Mat6 M = Mat6::Identity();
    M.block<3, 3>(0, 3) = -T.rotation() * hat(anchor_.translation());
    M.block<3, 3>(3, 3) = anchor_.rotation().transpose();
    return M;
  };
  if (jacobians[0]) {
    Mat6 J = Mat6::Zero();
    J.block<3, 3>(0, 0) = -RiT;
    J.block<3, 3>(0, 3) = hat(dp);
    J.block<3, 3>(3, 3) = -JrInv * Tj.rotation().transpose() * Ti.rotation();
    RowMap<6, 6>{jacobians[0]} = inv_sigma_.asDiagonal() * J * anchored(Ti0);
  }
  if (jacobians[1]) {
    Mat6 J = Mat6::Zero();
    J.block<3, 3>(0, 0) = RiT;
    J.block<3, 3>(3, 3) = JrInv;
    RowMap<6, 6>{jacobians[1]} = inv_sigma_.asDiagonal() * J * anchored(Tj0);
  }
  return true;
}

}  // namespace liotrack
