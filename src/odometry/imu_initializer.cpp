#include "liotrack/odometry/imu_initializer.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <cmath>
#include <sstream>

namespace liotrack {

ImuStillness imu_stillness(const ImuBuffer& imu, double t0, double t1) {
  ImuStillness s;
  Vec3 ma = Vec3::Zero();
  Vec3 mg = Vec3::Zero();
  for (const ImuSample& x : imu.samples()) {
    if (x.t < t0 || x.t > t1) continue;
    ma += x.acc;
    mg += x.gyro;
    ++s.samples;
  }
  if (s.samples == 0) return s;
  ma /= static_cast<double>(s.samples);
  mg /= static_cast<double>(s.samples);
  double va = 0.0;
  double vg = 0.0;
  for (const ImuSample& x : imu.samples()) {
    if (x.t < t0 || x.t > t1) continue;
    va += (x.acc - ma).squaredNorm();
    vg += (x.gyro - mg).squaredNorm();
  }
  s.acc_std = std::sqrt(va / (3.0 * static_cast<double>(s.samples)));
  s.gyro_std = std::sqrt(vg / (3.0 * static_cast<double>(s.samples)));
  s.gyro_mean = mg.norm();
  return s;
}

ImuInitResult static_imu_init(const ImuBuffer& imu, double t0, double t1, const SO3& R_world_body,
                              double gravity) {
  ImuInitResult r;
  Vec3 ma = Vec3::Zero();
  Vec3 mg = Vec3::Zero();
  std::size_t n = 0;
  for (const ImuSample& x : imu.samples()) {
    if (x.t < t0 || x.t > t1) continue;
    ma += x.acc;
    mg += x.gyro;
    ++n;
  }
  if (n == 0) {
    r.reason = "no IMU samples in the static interval";
    return r;
  }
  ma /= static_cast<double>(n);
  mg /= static_cast<double>(n);
  if (!(ma.norm() > 0.5 * gravity)) {
    r.reason = "mean specific force too small for a static start";
    return r;
  }
  // At rest f = R^T (0 - g): g_world = -R f, scaled to the known magnitude.
  r.gravity_norm_error = std::abs(ma.norm() - gravity);
  r.gravity_world = -(R_world_body * ma).normalized() * gravity;
  r.bias.gyro = mg;
  r.static_start = true;
  r.success = true;
  return r;
}

ImuInitResult dynamic_imu_init(std::span<const StampedPose> poses, const ImuBuffer& imu,
                               const ImuNoiseConfig& noise, double gravity_tolerance, double max_residual) {
  ImuInitResult r;
  const int K = static_cast<int>(poses.size()) - 1;
  if (K < 3 || imu.empty()) {
    r.reason = "too few poses or no IMU data";
    return r;
  }
  // 1. Gyro bias (two Gauss-Newton passes with re-integration).
  std::vector<ImuPreintegration> pre;
  ImuBiasEstimate bias;
  for (int pass = 0; pass < 2; ++pass) {
    pre.clear();
    Mat3 A = Mat3::Zero();
    Vec3 b = Vec3::Zero();
    for (int k = 0; k < K; ++k) {
      ImuPreintegration p(noise, bias);
      imu.integrate(p, poses[k].t, poses[k + 1].t);
      const SO3 Rrel = poses[k].T_world_body.so3().inverse() * poses[k + 1].T_world_body.so3();
      const Vec3 e = (p.delta_R().inverse() * Rrel).log();
      A += p.J_dR_bg().transpose() * p.J_dR_bg();
      b += p.J_dR_bg().transpose() * e;
      pre.push_back(std::move(p));
    }
    bias.gyro += A.ldlt().solve(b);
  }
  for (int k = 0; k < K; ++k) pre[k].reintegrate(bias);

  // 2. Velocities and gravity: rows scaled by 1/dt (position) so both are in m/s.
  const int n = 3 * (K + 1) + 3;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(6 * K, n);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(6 * K);
  for (int k = 0; k < K; ++k) {
    const double dt = poses[k + 1].t - poses[k].t;
    const Mat3 Rk = poses[k].T_world_body.rotation();
    const Vec3& pk = poses[k].T_world_body.translation();
    const Vec3& pk1 = poses[k + 1].T_world_body.translation();
    const int row = 6 * k;
    A.block<3, 3>(row, 3 * k) = Mat3::Identity();
    A.block<3, 3>(row, n - 3) = 0.5 * dt * Mat3::Identity();
    y.segment<3>(row) = (pk1 - pk - Rk * pre[k].delta_p()) / dt;
    A.block<3, 3>(row + 3, 3 * (k + 1)) = Mat3::Identity();
    A.block<3, 3>(row + 3, 3 * k) = -Mat3::Identity();
    A.block<3, 3>(row + 3, n - 3) = -dt * Mat3::Identity();
    y.segment<3>(row + 3) = Rk * pre[k].delta_v();
  }
  const Eigen::VectorXd x = A.colPivHouseholderQr().solve(y);
  const Vec3 g = x.tail<3>();
  r.gravity_norm_error = std::abs(g.norm() - noise.gravity);
  if (!g.allFinite() || r.gravity_norm_error > gravity_tolerance) {
    std::ostringstream os;
    os << "dynamic initialisation: estimated |g| = " << g.norm() << " m/s^2, expected "
       << noise.gravity << " +- " << gravity_tolerance;
    r.reason = os.str();
    return r;
  }
  // 3. Fix |g| and solve the velocities again.
  r.gravity_world = g.normalized() * noise.gravity;
  const Eigen::MatrixXd Av = A.leftCols(n - 3);
  const Eigen::VectorXd yv = y - A.rightCols<3>() * r.gravity_world;
  const Eigen::VectorXd v = Av.colPivHouseholderQr().solve(yv);
  r.residual_rms = std::sqrt((Av * v - yv).squaredNorm() / static_cast<double>(yv.size()));
  if (!(r.residual_rms <= max_residual)) {
    std::ostringstream os;
    os << "dynamic initialisation: the LiDAR poses and the IMU disagree by " << r.residual_rms
       << " m/s RMS (max " << max_residual << ")";
    r.reason = os.str();
    return r;
  }
  for (int k = 0; k <= K; ++k) r.velocities.push_back(v.segment<3>(3 * k));
  r.bias = bias;
  r.success = true;
  return r;
}

}  // namespace liotrack
