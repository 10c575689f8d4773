#pragma once
// A 3D box as a normal distribution, and the normal-distribution divergence (NDD) between two
// of them (seed 000, Sec. III-D, Eqs. 15-17).
//
//   Sigma = R_z(yaw) diag(v_l, v_w, v_h) R_z(yaw)^T                         (Eqs. 15, 16)
//   NDD   = KL(p1 || p2) + KL(p2 || p1)                                     (Eq. 17)
//         = 1/2 tr(Sigma1^-1 Sigma2 + Sigma2^-1 Sigma1 - 2 I)
//           + 1/2 (t1 - t2)^T (Sigma1^-1 + Sigma2^-1) (t1 - t2)
//
// The Gaussian of a box is symmetric about its centre, so the NDD is exactly invariant to a
// 180-degree heading flip of either box (the detector error the seed designs it against).
// The variances (v_l, v_w, v_h) come from the box size in one of three ways, see
// BoxCovariance and docs/geometry.md (which compares them and their association gates).

#include "liotrack/core/config.hpp"
#include "liotrack/geometry/box.hpp"

namespace liotrack {

/// A normal distribution in 3D; cov must be symmetric positive definite.
struct Gaussian3 {
  Vec3 mean = Vec3::Zero();     ///< m
  Mat3 cov = Mat3::Identity();  ///< m^2 (see BoxCovariance::Printed for its caveat)
};

/// How a box extent e (l, w or h, in m) becomes a variance along that box axis.
enum class BoxCovariance {
  Printed,     ///< v = e / 3, Eq. 15 as printed (a length used as a variance: unit-dependent)
  ThreeSigma,  ///< v = (e / 6)^2: the half-extent is three standard deviations
  Uniform,     ///< v = e^2 / 12: the second moment of a uniform density in the box
};

inline constexpr EnumNames<BoxCovariance, 3> kBoxCovarianceNames{{
    {BoxCovariance::Printed, "printed"},
    {BoxCovariance::ThreeSigma, "three_sigma"},
    {BoxCovariance::Uniform, "uniform"},
}};

struct BoxGaussianConfig {
  BoxCovariance covariance = BoxCovariance::Printed;  ///< extent -> variance rule
  double scale = 1.0;                                 ///< multiplies every variance (> 0)

  template <class V>
  void fields(V& v) {
    v("covariance", covariance, "printed|three_sigma|uniform: box extent -> variance",
      kBoxCovarianceNames);
    v("scale", scale, "factor on the variances (> 0)");
  }
  /// Throws ConfigError naming the field.
  void validate() const;
};

/// Variances along the box axes (l, w, h) for a box of `size` (m, all > 0).
[[nodiscard]] Vec3 box_variances(const Vec3& size, const BoxGaussianConfig& config = {});

/// The box as N(center, R diag(box_variances) R^T). Throws std::invalid_argument for a box with
/// a non-finite field or a size that is not positive.
[[nodiscard]] Gaussian3 box_gaussian(const Box3& box, const BoxGaussianConfig& config = {});

/// Eq. 17: the symmetric Kullback-Leibler divergence KL(p1||p2) + KL(p2||p1), dimensionless,
/// >= 0, zero iff p1 == p2. Throws std::invalid_argument when a covariance is not positive
/// definite or a value is not finite.
[[nodiscard]] double normal_distribution_divergence(const Gaussian3& p1, const Gaussian3& p2);

/// Eq. 17 for two boxes, in closed form (boxes rotate only about z): equal to
/// normal_distribution_divergence(box_gaussian(a), box_gaussian(b)) but allocation-free and
/// without matrix inverses, for association in the tracker's hot path. Throws as box_gaussian.
[[nodiscard]] double ndd(const Box3& a, const Box3& b, const BoxGaussianConfig& config = {});

/// Eq. 17 as a residual r with r.squaredNorm() == normal_distribution_divergence(p1, p2):
///   r[0..2] = L^T (t1 - t2), with L L^T = (Sigma1^-1 + Sigma2^-1) / 2 (Cholesky),
///   r[3..5] = (sqrt(l_i) - 1 / sqrt(l_i)) / sqrt(2), with l_i (ascending) the generalized
///             eigenvalues of Sigma2 v = l Sigma1 v.
/// Derivation in docs/geometry.md. Throws as normal_distribution_divergence.
[[nodiscard]] Vec6 ndd_residual(const Gaussian3& p1, const Gaussian3& p2);

}  // namespace liotrack
