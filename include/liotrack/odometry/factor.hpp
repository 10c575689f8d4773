#pragma once
// Factors of the sliding-window smoother, without Ceres in the interface.
//
// A factor is a whitened residual r(x_1, ..., x_n) over parameter blocks; the smoother
// minimises sum 1/2 rho(|r|^2). Blocks are of two kinds:
//
//   Vector  n values, tangent n, x (+) d = x + d (velocities, biases, twists, ...)
//   Pose    7 values [px py pz qx qy qz qw] (T_world_body, Eigen's quaternion order),
//           tangent 6 = [dp; dtheta]: p (+) dp = p + dp (world frame),
//           R (+) dtheta = R Exp(dtheta) (body frame, the right convention of so3.hpp).
//
// This decoupled pose perturbation is Forster et al.'s (2017) for R and p; to first order it
// is the SE(3) right perturbation tau = [R^T dp; dtheta]. Factors return Jacobians with
// respect to the tangent of each block (row-major, residual_size() x tangent size), so that
// the smoother, the marginalisation and the tests share one convention. Objects added to the
// window later (the joint ego-object graph of seed 000, Eq. 18) use the same two kinds.

#include <cstdint>
#include <span>
#include <vector>

#include "liotrack/geometry/se3.hpp"

namespace liotrack {

enum class BlockKind : std::uint8_t { Vector, Pose };

/// Number of stored values of a block (Pose: 7).
inline int block_ambient_size(BlockKind kind, int tangent_size) {
  return kind == BlockKind::Pose ? 7 : tangent_size;
}

class Factor {
 public:
  virtual ~Factor() = default;
  [[nodiscard]] virtual int residual_size() const = 0;
  /// Tangent size of each block the factor connects, in order (Pose: 6).
  [[nodiscard]] virtual std::vector<int> block_sizes() const = 0;
  /// Writes r (residual_size() values) and, for each jacobians[i] != nullptr, dr/d tangent_i
  /// (row-major). Returns false when the factor cannot be evaluated at these values.
  virtual bool evaluate(const double* const* blocks, double* residuals,
                        double* const* jacobians) const = 0;
};

// Pose blocks <-> SE3.
inline void write_pose(const SE3& T, double* x) {
  const Quat& q = T.so3().quaternion();
  x[0] = T.translation().x();
  x[1] = T.translation().y();
  x[2] = T.translation().z();
  x[3] = q.x();
  x[4] = q.y();
  x[5] = q.z();
  x[6] = q.w();
}
inline SE3 read_pose(const double* x) {
  return {SO3(Quat(x[6], x[3], x[4], x[5])), Vec3(x[0], x[1], x[2])};
}

/// x (+) d for a block of the given kind (out may alias x).
void block_plus(BlockKind kind, int tangent_size, const double* x, const double* d, double* out);
/// y (-) x: the tangent d with x (+) d = y.
void block_minus(BlockKind kind, int tangent_size, const double* y, const double* x, double* d);

/// d(y (-) x)/d(tangent of y) at y: identity for vectors, diag(I, Jr^-1(Log(R_x^T R_y))) for
/// poses (size x size, row-major).
void block_minus_jacobian(BlockKind kind, int tangent_size, const double* y, const double* x,
                          double* J);

}  // namespace liotrack
