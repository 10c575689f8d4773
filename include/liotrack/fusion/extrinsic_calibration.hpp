#pragma once
// LiDAR-to-camera extrinsic from 2D-3D point correspondences (seed 001, Sec. III-D: board
// vertices found in the LiDAR data and in the image, after Park et al.).
//
// Model: pixel u_i ~ P [T_cam_lidar X_i; 1] with the camera's known P = [M | p4].
// 1. Initialisation (DLT): with rays n_i = M^-1 [u_i; 1] and c' = M^-1 p4, each pair gives two
//    linear equations in G = s [R | t + c'] (12 unknowns, Hartley-normalised 3D points); the
//    rotation is the nearest one to the left 3x3 block (SVD), the scale its mean singular value.
//    Needs >= 6 points, not all on one plane.
// 2. Refinement (Ceres, Levenberg-Marquardt, quaternion manifold): minimise
//      sum_i rho(|| pi(P [R X_i + t; 1]) - u_i ||^2)
//    with rho the optional Huber loss (huber_px), reporting every residual in pixels.

#include <span>
#include <string>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/geometry/se3.hpp"

namespace liotrack {

using Mat34 = Eigen::Matrix<double, 3, 4>;

struct ExtrinsicCalibrationConfig {
  bool refine = true;       ///< run the Ceres refinement after the DLT
  double huber_px = 0.0;    ///< px, Huber loss scale (<= 0: plain least squares)
  int max_iterations = 100; ///< Levenberg-Marquardt iterations

  template <class V>
  void fields(V& v) {
    v("refine", refine, "refine the DLT initialisation with Ceres");
    v("huber_px", huber_px, "px, Huber loss scale (<= 0: least squares)");
    v("max_iterations", max_iterations, "Levenberg-Marquardt iterations");
  }
  void validate() const;
};

struct ExtrinsicCalibrationResult {
  SE3 T_cam_lidar;                 ///< the estimate (refined when config.refine)
  SE3 T_cam_lidar_initial;         ///< the DLT initialisation
  std::vector<Vec2> residuals;     ///< px, projected minus measured pixel, per correspondence
  double rms_px = 0.0;             ///< of the final residuals
  double max_px = 0.0;             ///< largest residual norm
  double initial_rms_px = 0.0;     ///< of the DLT estimate
  int iterations = 0;              ///< Ceres iterations (0 without refinement)
  bool converged = false;          ///< Ceres reported convergence (true without refinement)
};

/// Throws std::invalid_argument for different lengths, fewer than 6 correspondences, a
/// non-finite value, a singular M, or a degenerate (e.g. planar) point set.
[[nodiscard]] ExtrinsicCalibrationResult calibrate_extrinsic(
    std::span<const Vec3> points_lidar, std::span<const Vec2> pixels, const Mat34& P,
    const ExtrinsicCalibrationConfig& config = {});

/// The DLT step alone (same errors).
[[nodiscard]] SE3 dlt_extrinsic(std::span<const Vec3> points_lidar, std::span<const Vec2> pixels,
                                const Mat34& P);

/// Residuals (px) of an extrinsic: projection of each point minus its pixel (NaN behind the
/// camera).
[[nodiscard]] std::vector<Vec2> reprojection_residuals(std::span<const Vec3> points_lidar,
                                                       std::span<const Vec2> pixels, const Mat34& P,
                                                       const SE3& T_cam_lidar);

/// A 4x4 extrinsic read from a file or a config, checked: finite, last row [0 0 0 1], and a
/// rotation block with |R^T R - I| <= tolerance (max abs entry) and det(R) > 0. SE3::from_matrix
/// would silently orthonormalise a bad matrix; this throws std::invalid_argument naming `what`.
[[nodiscard]] SE3 checked_extrinsic(const Mat4& T, const std::string& what = "extrinsic",
                                    double tolerance = 1e-4);

}  // namespace liotrack
