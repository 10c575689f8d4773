#include "liotrack/odometry/factor.hpp"

namespace liotrack {

void block_plus(BlockKind kind, int tangent_size, const double* x, const double* d, double* out) {
  if (kind == BlockKind::Vector) {
    for (int i = 0; i < tangent_size; ++i) out[i] = x[i] + d[i];
    return;
  }
  const SE3 T = read_pose(x);
  const Vec3 p = T.translation() + Vec3(d[0], d[1], d[2]);
  const SO3 R = T.so3() * SO3::exp(Vec3(d[3], d[4], d[5]));
  write_pose(SE3(R, p), out);
}

void block_minus(BlockKind kind, int tangent_size, const double* y, const double* x, double* d) {
  if (kind == BlockKind::Vector) {
    for (int i = 0; i < tangent_size; ++i) d[i] = y[i] - x[i];
    return;
  }
  const SE3 Ty = read_pose(y);
  const SE3 Tx = read_pose(x);
  const Vec3 dp = Ty.translation() - Tx.translation();
  const Vec3 dth = Ty.so3().minus(Tx.so3());
  for (int i = 0; i < 3; ++i) {
    d[i] = dp[i];
    d[3 + i] = dth[i];
  }
}

void block_minus_jacobian(BlockKind kind, int tangent_size, const double* y, const double* x,
                          double* J) {
  using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::Map<RowMat> M(J, tangent_size, tangent_size);
  M.setIdentity();
  if (kind == BlockKind::Vector) return;
  // (R_y Exp(d))(-)R_x = Log(R_x^T R_y Exp(d)) ~ Log(R_x^T R_y) + Jr^-1 d.
  const Vec3 e = read_pose(y).so3().minus(read_pose(x).so3());
  M.block<3, 3>(3, 3) = SO3::right_jacobian_inverse(e);
}

}  // namespace liotrack
