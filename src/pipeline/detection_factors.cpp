#include "liotrack/pipeline/detection_factors.hpp"

#include <cmath>
#include <stdexcept>

#include "liotrack/tracking/association.hpp"

namespace liotrack {

namespace {

template <class M>
Eigen::Map<M> map_as(double* p) {
  return Eigen::Map<M>(p);
}

using RowMat66 = Eigen::Matrix<double, 6, 6, Eigen::RowMajor>;
using RowMat156 = Eigen::Matrix<double, 15, 6, Eigen::RowMajor>;
using Mat93 = Eigen::Matrix<double, 9, 3>;

constexpr double kInvSqrt2 = 0.70710678118654752440;

void check_box(const Box3& b, const char* who) {
  if (!b.center.allFinite() || !b.size.allFinite() || !std::isfinite(b.yaw) || !(b.size.minCoeff() > 0.0)) {
    throw std::invalid_argument(std::string(who) + ": the detection box must be finite with a positive size");
  }
}

// C_ij = sqrt(v2_j / v1_i) - sqrt(v1_i / v2_j): the weights of the trace part (Eq. 17) on the
// entries of Q = R1^T R2, since (D1^-1/2 Q D2^1/2 - D1^1/2 Q D2^-1/2)_ij = C_ij Q_ij.
Mat3 trace_weights(const Vec3& v1, const Vec3& v2) {
  Mat3 C;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) C(i, j) = std::sqrt(v2[j] / v1[i]) - std::sqrt(v1[i] / v2[j]);
  }
  return C;
}

// vec (row-major) of C o M / sqrt 2.
Eigen::Matrix<double, 9, 1> weighted_vec(const Mat3& C, const Mat3& M) {
  Eigen::Matrix<double, 9, 1> r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r[3 * i + j] = C(i, j) * M(i, j) * kInvSqrt2;
  }
  return r;
}

}  // namespace

Vec15 ndd_smooth_residual(const Vec3& t1, const SO3& R1, const Vec3& v1, const Vec3& t2, const SO3& R2,
                          const Vec3& v2) {
  if (!(v1.minCoeff() > 0.0) || !(v2.minCoeff() > 0.0) || !v1.allFinite() || !v2.allFinite()) {
    throw std::invalid_argument("ndd_smooth_residual: variances must be finite and > 0");
  }
  const Vec3 d = t1 - t2;
  Vec15 r;
  r.segment<3>(0) = v1.cwiseSqrt().cwiseInverse().asDiagonal() * (R1.inverse() * d) * kInvSqrt2;
  r.segment<3>(3) = v2.cwiseSqrt().cwiseInverse().asDiagonal() * (R2.inverse() * d) * kInvSqrt2;
  r.segment<9>(6) = weighted_vec(trace_weights(v1, v2), R1.matrix().transpose() * R2.matrix());
  return r;
}

FastDetectionFactor::FastDetectionFactor(const Box3& detection_lidar, const SE3& T_body_lidar, const Vec6& sigma_F,
                                         std::optional<SE3> fixed_T_world_body)
    : det_(detection_lidar), T_body_lidar_(T_body_lidar), fixed_(fixed_T_world_body) {
  check_box(det_, "FastDetectionFactor");
  if (!sigma_F.allFinite() || !(sigma_F.minCoeff() > 0.0)) {
    throw std::invalid_argument("FastDetectionFactor: sigma_F must be finite and > 0");
  }
  w_ = sigma_F.cwiseInverse();
}

// r_F with T_lidar_obj = (T_wb T_bl)^-1 T_wo. For the ego perturbation (p_b + dp, R_b Exp(dth)):
//   d p_lo / d dp = -R_wl^T,  d p_lo / d dth = R_bl^T hat(R_b^T (p_o - p_b)),
//   R_lo -> R_lo Exp(-R_o^T R_b dth);
// for the object (p_o + dp_o, R_o Exp(dth_o)): d p_lo / d dp_o = R_wl^T, R_lo -> R_lo Exp(dth_o).
// Heading: tracking's heading() Jacobian; tilt z = R_lo e_z, dz = -R_lo hat(e_z) phi.
bool FastDetectionFactor::evaluate(const double* const* blocks, double* residuals,
                                   double* const* jacobians) const {
  const SE3 T_wb = fixed_ ? *fixed_ : read_pose(blocks[0]);
  const int obj = fixed_ ? 0 : 1;
  const SE3 T_wo = read_pose(blocks[obj]);
  const Mat3 R_b = T_wb.rotation();
  const Mat3 R_bl = T_body_lidar_.rotation();
  const Mat3 R_o = T_wo.rotation();
  const Mat3 R_wl = R_b * R_bl;
  const Vec3 p_l = R_b * T_body_lidar_.translation() + T_wb.translation();
  const Mat3 R_lo = R_wl.transpose() * R_o;
  const Vec3 p_lo = R_wl.transpose() * (T_wo.translation() - p_l);
  Vec3 J_yaw;
  const double yaw = heading(SO3::from_matrix(R_lo), &J_yaw);
  const Vec3 z = R_lo.col(2);
  Vec6 r;
  r.head<3>() = p_lo - det_.center;
  r[3] = angle_diff_mod_pi(yaw, det_.yaw);
  r[4] = z.x();
  r[5] = z.y();
  map_as<Vec6>(residuals) = w_.asDiagonal() * r;
  if (!jacobians) return r.allFinite();
  // Rows 3..5 with respect to a right perturbation phi of R_lo.
  Mat3 J_rot_phi;
  J_rot_phi.row(0) = J_yaw.transpose();
  const Mat3 dz = -R_lo * hat(Vec3::UnitZ());
  J_rot_phi.row(1) = dz.row(0);
  J_rot_phi.row(2) = dz.row(1);
  const Mat6 W = w_.asDiagonal();
  if (!fixed_ && jacobians[0]) {
    Mat6 J = Mat6::Zero();
    J.topLeftCorner<3, 3>() = -R_wl.transpose();
    J.topRightCorner<3, 3>() = R_bl.transpose() * hat(R_b.transpose() * (T_wo.translation() - T_wb.translation()));
    J.bottomRightCorner<3, 3>() = J_rot_phi * (-R_o.transpose() * R_b);
    map_as<RowMat66>(jacobians[0]) = W * J;
  }
  if (jacobians[obj]) {
    Mat6 J = Mat6::Zero();
    J.topLeftCorner<3, 3>() = R_wl.transpose();
    J.bottomRightCorner<3, 3>() = J_rot_phi;
    map_as<RowMat66>(jacobians[obj]) = W * J;
  }
  return r.allFinite();
}

SlowDetectionFactor::SlowDetectionFactor(const Box3& detection_lidar, const Vec3& object_size,
                                         const SE3& T_body_lidar, const BoxGaussianConfig& gaussian, double weight,
                                         std::optional<SE3> fixed_T_world_body)
    : det_(detection_lidar), T_body_lidar_(T_body_lidar), fixed_(fixed_T_world_body) {
  check_box(det_, "SlowDetectionFactor");
  if (!object_size.allFinite() || !(object_size.minCoeff() > 0.0)) {
    throw std::invalid_argument("SlowDetectionFactor: the object size must be finite and > 0");
  }
  if (!std::isfinite(weight) || !(weight > 0.0)) throw std::invalid_argument("SlowDetectionFactor: weight must be > 0");
  v_obj_ = box_variances(object_size, gaussian);
  v_det_ = box_variances(det_.size, gaussian);
  sqrt_w_ = std::sqrt(weight);
}

// r_S (Eq. 17 as 15 smooth residuals). Object: t1 = p_o, R1 = R_o. Detection in the world:
// t2 = R_b q + p_b with q = R_bl c + p_bl, R2 = R_b Rc with Rc = R_bl Rz(yaw_det), so an ego
// perturbation moves t2 by dp - R_b hat(q) dth and R2 on the right by Rc^T dth.
// d(W d) for R -> R Exp(delta) is D^-1/2 hat(R^T d) delta; dQ = -hat(delta1) Q + Q hat(delta2).
bool SlowDetectionFactor::evaluate(const double* const* blocks, double* residuals,
                                   double* const* jacobians) const {
  const SE3 T_wb = fixed_ ? *fixed_ : read_pose(blocks[0]);
  const int obj = fixed_ ? 0 : 1;
  const SE3 T_wo = read_pose(blocks[obj]);
  const Mat3 R_b = T_wb.rotation();
  const Mat3 Rc = T_body_lidar_.rotation() * SO3::rot_z(det_.yaw).matrix();
  const Vec3 q = T_body_lidar_ * det_.center;
  const Vec3 t2 = R_b * q + T_wb.translation();
  const Mat3 R1 = T_wo.rotation();
  const Mat3 R2 = R_b * Rc;
  const Vec3 d = T_wo.translation() - t2;
  const Vec3 s1 = v_obj_.cwiseSqrt().cwiseInverse();  // D1^-1/2
  const Vec3 s2 = v_det_.cwiseSqrt().cwiseInverse();
  const Mat3 W1 = s1.asDiagonal() * R1.transpose();
  const Mat3 W2 = s2.asDiagonal() * R2.transpose();
  const Mat3 Q = R1.transpose() * R2;
  const Mat3 C = trace_weights(v_obj_, v_det_);
  Vec15 r;
  r.segment<3>(0) = W1 * d * kInvSqrt2;
  r.segment<3>(3) = W2 * d * kInvSqrt2;
  r.segment<9>(6) = weighted_vec(C, Q);
  map_as<Vec15>(residuals) = sqrt_w_ * r;
  if (!jacobians) return r.allFinite();
  // Trace rows with respect to right perturbations of R1 and R2.
  Mat93 Jt1;
  Mat93 Jt2;
  for (int k = 0; k < 3; ++k) {
    const Mat3 Ek = hat(Vec3::Unit(k));
    Jt1.col(k) = weighted_vec(C, -Ek * Q);
    Jt2.col(k) = weighted_vec(C, Q * Ek);
  }
  const Mat3 hq = R_b * hat(q);
  if (!fixed_ && jacobians[0]) {
    Eigen::Matrix<double, 15, 6> J = Eigen::Matrix<double, 15, 6>::Zero();
    J.block<3, 3>(0, 0) = -W1 * kInvSqrt2;
    J.block<3, 3>(0, 3) = W1 * hq * kInvSqrt2;
    J.block<3, 3>(3, 0) = -W2 * kInvSqrt2;
    J.block<3, 3>(3, 3) = (W2 * hq + s2.asDiagonal() * hat(R2.transpose() * d) * Rc.transpose()) * kInvSqrt2;
    J.block<9, 3>(6, 3) = Jt2 * Rc.transpose();
    map_as<RowMat156>(jacobians[0]) = sqrt_w_ * J;
  }
  if (jacobians[obj]) {
    Eigen::Matrix<double, 15, 6> J = Eigen::Matrix<double, 15, 6>::Zero();
    J.block<3, 3>(0, 0) = W1 * kInvSqrt2;
    J.block<3, 3>(0, 3) = s1.asDiagonal() * hat(R1.transpose() * d) * kInvSqrt2;
    J.block<3, 3>(3, 0) = W2 * kInvSqrt2;
    J.block<9, 3>(6, 3) = Jt1;
    map_as<RowMat156>(jacobians[obj]) = sqrt_w_ * J;
  }
  return r.allFinite();
}

}  // namespace liotrack
