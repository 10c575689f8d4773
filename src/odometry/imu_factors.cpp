#include "liotrack/odometry/imu_factors.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

namespace liotrack {

namespace {

template <int R, int C>
using RowMap = Eigen::Map<Eigen::Matrix<double, R, C, Eigen::RowMajor>>;

// L^T with L L^T = Sigma^-1, so that |L^T r|^2 = r^T Sigma^-1 r. A tiny diagonal keeps a
// near-zero covariance (a very short interval) invertible.
Mat9 sqrt_information(const Mat9& cov) {
  Mat9 c = 0.5 * (cov + cov.transpose());
  c.diagonal().array() += 1e-12;
  const Mat9 info = c.inverse();
  const Eigen::LLT<Mat9> llt(0.5 * (info + info.transpose()));
  if (llt.info() != Eigen::Success) {
    throw std::invalid_argument("ImuFactor: preintegration covariance is not positive definite");
  }
  return llt.matrixL().transpose();
}

}  // namespace

ImuFactor::ImuFactor(const ImuPreintegration& preintegration, const Vec3& gravity_world)
    : preint_(preintegration), gravity_(gravity_world) {
  if (!(preint_.delta_t() > 0.0)) throw std::invalid_argument("ImuFactor: empty preintegration");
  sqrt_info_ = sqrt_information(preint_.covariance());
}

Eigen::Matrix<double, 9, 1> ImuFactor::error(const NavState& i, const NavState& j) const {
  double xi[7];
  double xj[7];
  write_pose(i.T_world_body, xi);
  write_pose(j.T_world_body, xj);
  const Vec6 bi = i.bias.vector();
  const double* blocks[5] = {xi, i.v_world.data(), bi.data(), xj, j.v_world.data()};
  Eigen::Matrix<double, 9, 1> r;
  evaluate(blocks, r.data(), nullptr);
  return sqrt_info_.inverse() * r;
}

// Residual Eq. 45 and its Jacobians (Forster App. C), for the decoupled perturbations of
// factor.hpp: p + dp, R Exp(dtheta), v + dv, b + db.
bool ImuFactor::evaluate(const double* const* blocks, double* residuals,
                         double* const* jacobians) const {
  const SE3 Ti = read_pose(blocks[0]);
  const Eigen::Map<const Vec3> vi(blocks[1]);
  const Eigen::Map<const Vec6> bi(blocks[2]);
  const SE3 Tj = read_pose(blocks[3]);
  const Eigen::Map<const Vec3> vj(blocks[4]);
  const double dt = preint_.delta_t();

  const ImuBiasEstimate b = ImuBiasEstimate::from_vector(bi);
  const Vec3 dbg = b.gyro - preint_.bias().gyro;
  const PreintegratedDelta d = preint_.corrected(b);

  const Mat3 RiT = Ti.rotation().transpose();
  const Vec3 dv_world = vj - vi - gravity_ * dt;
  const Vec3 dp_world = Tj.translation() - Ti.translation() - vi * dt - 0.5 * gravity_ * dt * dt;
  const SO3 E = d.dR.inverse() * Ti.so3().inverse() * Tj.so3();
  const Vec3 rR = E.log();
  const Vec3 rv = RiT * dv_world - d.dv;
  const Vec3 rp = RiT * dp_world - d.dp;

  Eigen::Matrix<double, 9, 1> r;
  r << rR, rv, rp;
  Eigen::Map<Eigen::Matrix<double, 9, 1>>{residuals} = sqrt_info_ * r;
  if (!jacobians) return true;

  const Mat3 JrInv = SO3::right_jacobian_inverse(rR);
  if (jacobians[0]) {  // pose_i [dp; dtheta]
    Eigen::Matrix<double, 9, 6> J = Eigen::Matrix<double, 9, 6>::Zero();
    J.block<3, 3>(0, 3) = -JrInv * (Tj.rotation().transpose() * Ti.rotation());
    J.block<3, 3>(3, 3) = hat(RiT * dv_world);
    J.block<3, 3>(6, 0) = -RiT;
    J.block<3, 3>(6, 3) = hat(RiT * dp_world);
    RowMap<9, 6>{jacobians[0]} = sqrt_info_ * J;
  }
  if (jacobians[1]) {  // vel_i
    Eigen::Matrix<double, 9, 3> J = Eigen::Matrix<double, 9, 3>::Zero();
    J.block<3, 3>(3, 0) = -RiT;
    J.block<3, 3>(6, 0) = -RiT * dt;
    RowMap<9, 3>{jacobians[1]} = sqrt_info_ * J;
  }
  if (jacobians[2]) {  // bias_i [b_a; b_g]
    Eigen::Matrix<double, 9, 6> J = Eigen::Matrix<double, 9, 6>::Zero();
    // d/d(bg) of Log(Exp(J_R_bg dbg)^T dR^T R_i^T R_j) (Forster Eq. 45 derivative).
    const Vec3 phi = preint_.J_dR_bg() * dbg;
    J.block<3, 3>(0, 3) =
        -JrInv * E.matrix().transpose() * SO3::right_jacobian(phi) * preint_.J_dR_bg();
    J.block<3, 3>(3, 0) = -preint_.J_dv_ba();
    J.block<3, 3>(3, 3) = -preint_.J_dv_bg();
    J.block<3, 3>(6, 0) = -preint_.J_dp_ba();
    J.block<3, 3>(6, 3) = -preint_.J_dp_bg();
    RowMap<9, 6>{jacobians[2]} = sqrt_info_ * J;
  }
  if (jacobians[3]) {  // pose_j
    Eigen::Matrix<double, 9, 6> J = Eigen::Matrix<double, 9, 6>::Zero();
    J.block<3, 3>(0, 3) = JrInv;
    J.block<3, 3>(6, 0) = RiT;
    RowMap<9, 6>{jacobians[3]} = sqrt_info_ * J;
  }
  if (jacobians[4]) {  // vel_j
    Eigen::Matrix<double, 9, 3> J = Eigen::Matrix<double, 9, 3>::Zero();
    J.block<3, 3>(3, 0) = RiT;
    RowMap<9, 3>{jacobians[4]} = sqrt_info_ * J;
  }
  return true;
}

BiasRandomWalkFactor::BiasRandomWalkFactor(double dt, const ImuNoiseConfig& noise) {
  if (!(std::isfinite(dt) && dt > 0.0)) {
    throw std::invalid_argument("BiasRandomWalkFactor: dt must be > 0");
  }
  const double s = std::sqrt(dt);
  inv_sigma_ << Vec3::Constant(1.0 / (noise.accel_bias_walk * s)),
      Vec3::Constant(1.0 / (noise.gyro_bias_walk * s));
}

bool BiasRandomWalkFactor::evaluate(const double* const* blocks, double* residuals,
                                    double* const* jacobians) const {
  const Eigen::Map<const Vec6> bi(blocks[0]);
  const Eigen::Map<const Vec6> bj(blocks[1]);
  Eigen::Map<Vec6>{residuals} = inv_sigma_.cwiseProduct(bj - bi);
  if (!jacobians) return true;
  if (jacobians[0]) RowMap<6, 6>{jacobians[0]} = -inv_sigma_.asDiagonal().toDenseMatrix();
  if (jacobians[1]) RowMap<6, 6>{jacobians[1]} = inv_sigma_.asDiagonal().toDenseMatrix();
  return true;
}

}  // namespace liotrack
