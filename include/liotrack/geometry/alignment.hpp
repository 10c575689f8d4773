#pragma once
// Least-squares alignment of corresponding point sets (Umeyama, "Least-squares estimation of
// transformation parameters between two point patterns", IEEE TPAMI 13(4), 1991):
//
//   min over R, t (and s) of  1/n sum_i | target_i - (s R source_i + t) |^2
//
// align_se3 fixes s = 1 (rigid, for APE with SE(3) alignment); align_sim3 estimates s too
// (monocular-style scale drift). Used by the trajectory metrics in liotrack::eval.

#include <span>

#include "liotrack/geometry/se3.hpp"

namespace liotrack {

struct AlignmentResult {
  /// Rotation R and translation t of the alignment; with scale s, a source point maps to
  /// s * (R p) + t. For align_se3 (s = 1) this is the rigid transform target <- source.
  SE3 T_target_source;
  double scale = 1.0;  ///< s, dimensionless; exactly 1 from align_se3
  double rmse = 0.0;   ///< m, sqrt(1/n sum |target_i - (s R source_i + t)|^2)

  /// s * (R p) + t.
  [[nodiscard]] Vec3 apply(const Vec3& p_source) const {
    return scale * (T_target_source.so3() * p_source) + T_target_source.translation();
  }
};

/// Rigid alignment (R, t), s = 1. Throws std::invalid_argument when the sets differ in size,
/// have fewer than 3 points, hold a non-finite coordinate, or are degenerate (all points
/// collinear or coincident in either set: the rotation about that line is not determined).
[[nodiscard]] AlignmentResult align_se3(std::span<const Vec3> source, std::span<const Vec3> target);

/// Similarity alignment (s, R, t), s > 0. Throws as align_se3.
[[nodiscard]] AlignmentResult align_sim3(std::span<const Vec3> source, std::span<const Vec3> target);

}  // namespace liotrack
