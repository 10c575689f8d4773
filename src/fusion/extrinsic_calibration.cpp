#include "liotrack/fusion/extrinsic_calibration.hpp"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace liotrack {

namespace {

void check_input(std::span<const Vec3> X, std::span<const Vec2> u, const Mat34& P) {
  if (X.size() != u.size()) {
    throw std::invalid_argument("calibrate_extrinsic: " + std::to_string(X.size()) + " points but " +
                                std::to_string(u.size()) + " pixels");
  }
  if (X.size() < 6) throw std::invalid_argument("calibrate_extrinsic: needs at least 6 correspondences");
  for (std::size_t i = 0; i < X.size(); ++i) {
    if (!X[i].allFinite() || !u[i].allFinite()) {
      throw std::invalid_argument("calibrate_extrinsic: correspondence " + std::to_string(i) + " is not finite");
    }
  }
  if (!P.allFinite() || std::abs(P.leftCols<3>().determinant()) < 1e-12) {
    throw std::invalid_argument("calibrate_extrinsic: P is not finite or its left 3x3 block is singular");
  }
}

// Reprojection residual of one correspondence (the Ceres cost): pi(P [R X + t; 1]) - u.
struct ReprojectionResidual {
  ReprojectionResidual(const Mat34& P, const Vec3& X, const Vec2& u) : P_(P), X_(X), u_(u) {}

  template <class T>
  bool operator()(const T* q_xyzw, const T* t, T* r) const {
    const Eigen::Quaternion<T> q(q_xyzw[3], q_xyzw[0], q_xyzw[1], q_xyzw[2]);
    const Eigen::Matrix<T, 3, 1> Xc = q * X_.cast<T>() + Eigen::Map<const Eigen::Matrix<T, 3, 1>>(t);
    const Eigen::Matrix<T, 3, 1> uvw = P_.leftCols<3>().cast<T>() * Xc + P_.col(3).cast<T>();
    r[0] = uvw.x() / uvw.z() - T(u_.x());
    r[1] = uvw.y() / uvw.z() - T(u_.y());
    return true;
  }

  Mat34 P_;
  Vec3 X_;
  Vec2 u_;
};

double rms(const std::vector<Vec2>& r) {
  double s = 0.0;
  for (const Vec2& v : r) s += v.squaredNorm();
  return r.empty() ? 0.0 : std::sqrt(s / static_cast<double>(r.size()));
}

}  // namespace

void ExtrinsicCalibrationConfig::validate() const {
  require(std::isfinite(huber_px), "huber_px", "must be finite");
  require(max_iterations >= 1, "max_iterations", "must be >= 1");
}

SE3 dlt_extrinsic(std::span<const Vec3> X, std::span<const Vec2> u, const Mat34& P) {
  check_input(X, u, P);
  const std::size_t n = X.size();
  const Mat3 M = P.leftCols<3>();
  const Eigen::PartialPivLU<Mat3> Minv(M);
  const Vec3 c_prime = Minv.solve(P.col(3));
  // Hartley normalisation of the 3D points: centroid at 0, mean distance sqrt(3).
  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : X) mean += p;
  mean /= static_cast<double>(n);
  double d = 0.0;
  for (const Vec3& p : X) d += (p - mean).norm();
  d /= static_cast<double>(n);
  if (!(d > 1e-9)) throw std::invalid_argument("calibrate_extrinsic: all points coincide");
  const double s = std::sqrt(3.0) / d;
  Mat4 N = Mat4::Identity();
  N.topLeftCorner<3, 3>() *= s;
  N.topRightCorner<3, 1>() = -s * mean;

  Eigen::MatrixXd A(2 * n, 12);
  A.setZero();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 ray = Minv.solve(Vec3(u[i].x(), u[i].y(), 1.0));
    const double xn = ray.x() / ray.z();
    const double yn = ray.y() / ray.z();
    Eigen::Vector4d Xh;
    Xh << s * (X[i] - mean), 1.0;
    const auto r0 = static_cast<Eigen::Index>(2 * i);
    // G1 . X~ - xn G3 . X~ = 0 and G2 . X~ - yn G3 . X~ = 0, G stored row-major.
    A.block<1, 4>(r0, 0) = Xh.transpose();
    A.block<1, 4>(r0, 8) = -xn * Xh.transpose();
    A.block<1, 4>(r0 + 1, 4) = Xh.transpose();
    A.block<1, 4>(r0 + 1, 8) = -yn * Xh.transpose();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::VectorXd sv = svd.singularValues();
  // A planar or otherwise degenerate set leaves a second (near-)null direction.
  if (!(sv(10) > 1e-6 * sv(0))) {
    throw std::invalid_argument("calibrate_extrinsic: degenerate point set (coplanar or collinear points)");
  }
  const Eigen::VectorXd g = svd.matrixV().col(11);
  Mat34 Gn;
  Gn << g.segment<4>(0).transpose(), g.segment<4>(4).transpose(), g.segment<4>(8).transpose();
  Mat34 G = Gn * N;
  // Sign: the points must lie in front of the camera (positive depth G3 . X~).
  int front = 0;
  for (const Vec3& p : X) front += (G.row(2).head<3>().dot(p) + G(2, 3) > 0.0) ? 1 : -1;
  if (front < 0) G = -G;
  const Mat3 B = G.leftCols<3>();
  const Eigen::JacobiSVD<Mat3> sb(B, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 D = Mat3::Identity();
  D(2, 2) = (sb.matrixU() * sb.matrixV().transpose()).determinant() > 0.0 ? 1.0 : -1.0;
  const Mat3 R = sb.matrixU() * D * sb.matrixV().transpose();
  const double scale = sb.singularValues().mean();
  const Vec3 t_prime = G.col(3) / scale;
  return SE3(SO3::from_matrix(R), t_prime - c_prime);
}

std::vector<Vec2> reprojection_residuals(std::span<const Vec3> X, std::span<const Vec2> u,
                                         const Mat34& P, const SE3& T_cam_lidar) {
  if (X.size() != u.size()) throw std::invalid_argument("reprojection_residuals: sizes differ");
  std::vector<Vec2> r(X.size());
  for (std::size_t i = 0; i < X.size(); ++i) {
    const Vec3 uvw = P.leftCols<3>() * (T_cam_lidar * X[i]) + P.col(3);
    r[i] = uvw.z() > 0.0 ? Vec2(uvw.x() / uvw.z() - u[i].x(), uvw.y() / uvw.z() - u[i].y())
                         : Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
  }
  return r;
}

ExtrinsicCalibrationResult calibrate_extrinsic(std::span<const Vec3> X, std::span<const Vec2> u,
                                               const Mat34& P, const ExtrinsicCalibrationConfig& config) {
  config.validate();
  ExtrinsicCalibrationResult out;
  out.T_cam_lidar_initial = dlt_extrinsic(X, u, P);
  out.T_cam_lidar = out.T_cam_lidar_initial;
  out.initial_rms_px = rms(reprojection_residuals(X, u, P, out.T_cam_lidar_initial));
  out.converged = true;
  if (config.refine) {
    const Quat q0 = out.T_cam_lidar_initial.so3().quaternion();
    double q[4] = {q0.x(), q0.y(), q0.z(), q0.w()};
    double t[3] = {out.T_cam_lidar_initial.translation().x(), out.T_cam_lidar_initial.translation().y(),
                   out.T_cam_lidar_initial.translation().z()};
    ceres::Problem problem;
    for (std::size_t i = 0; i < X.size(); ++i) {
      auto* cost = new ceres::AutoDiffCostFunction<ReprojectionResidual, 2, 4, 3>(
          new ReprojectionResidual(P, X[i], u[i]));
      ceres::LossFunction* loss = config.huber_px > 0.0 ? new ceres::HuberLoss(config.huber_px) : nullptr;
      problem.AddResidualBlock(cost, loss, q, t);
    }
    problem.SetManifold(q, new ceres::EigenQuaternionManifold);
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::DENSE_QR;
    options.max_num_iterations = config.max_iterations;
    options.function_tolerance = 1e-12;
    options.gradient_tolerance = 1e-12;
    options.parameter_tolerance = 1e-12;
    options.logging_type = ceres::SILENT;
    options.minimizer_progress_to_stdout = false;
    options.num_threads = 1;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    out.iterations = static_cast<int>(summary.iterations.size());
    out.converged = summary.termination_type == ceres::CONVERGENCE;
    out.T_cam_lidar = SE3(SO3(Quat(q[3], q[0], q[1], q[2])), Vec3(t[0], t[1], t[2]));
  }
  out.residuals = reprojection_residuals(X, u, P, out.T_cam_lidar);
  // Points behind the camera have no reprojection: the correspondences cannot come from this
  // camera (say, LiDAR points of the opposite side), and no pose explains them.
  std::vector<std::size_t> behind;
  for (std::size_t i = 0; i < out.residuals.size(); ++i) {
    if (!out.residuals[i].allFinite()) behind.push_back(i);
  }
  if (!behind.empty()) {
    std::string which;
    for (std::size_t k = 0; k < std::min<std::size_t>(behind.size(), 5); ++k) which += (k ? ", " : "") + std::to_string(behind[k]);
    if (behind.size() > 5) which += ", ...";
    throw std::invalid_argument("calibrate_extrinsic: " + std::to_string(behind.size()) + " of " + std::to_string(X.size()) +
                                " points lie behind the camera with the best pose found (correspondences " + which +
                                ", 0-based); check that the points and pixels correspond (x, y, z in the LiDAR "
                                "frame, u, v in the image)");
  }
  out.rms_px = rms(out.residuals);
  for (const Vec2& r : out.residuals) out.max_px = std::max(out.max_px, r.norm());
  return out;
}

SE3 checked_extrinsic(const Mat4& T, const std::string& what, double tolerance) {
  if (!T.allFinite()) throw std::invalid_argument(what + ": matrix has a non-finite entry");
  if (T.row(3).head<3>().cwiseAbs().maxCoeff() > 1e-9 || std::abs(T(3, 3) - 1.0) > 1e-9) {
    throw std::invalid_argument(what + ": last row is not [0 0 0 1]");
  }
  const Mat3 R = T.topLeftCorner<3, 3>();
  const double ortho = (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
  if (ortho > tolerance || R.determinant() <= 0.0) {
    std::ostringstream os;
    os << what << ": rotation block is not a rotation (max |R^T R - I| = " << ortho
       << ", det = " << R.determinant() << ")";
    throw std::invalid_argument(os.str());
  }
  return SE3::from_matrix(T);
}

}  // namespace liotrack
