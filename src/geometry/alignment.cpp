#include "liotrack/geometry/alignment.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/SVD>

namespace liotrack {

namespace {

// Rank test on the cross-covariance: its second singular value relative to the first. Exactly
// collinear sets give ~1e-16; anything below this is treated as rank < 2.
constexpr double kRankTolerance = 1e-10;

AlignmentResult umeyama(std::span<const Vec3> source, std::span<const Vec3> target, bool with_scale,
                        const char* where) {
  const auto fail = [where](const std::string& what) {
    throw std::invalid_argument(std::string(where) + ": " + what);
  };
  if (source.size() != target.size()) {
    fail("source has " + std::to_string(source.size()) + " points, target " +
         std::to_string(target.size()));
  }
  if (source.size() < 3) fail("needs at least 3 point pairs, got " + std::to_string(source.size()));
  const std::size_t n = source.size();
  Vec3 mu_x = Vec3::Zero();
  Vec3 mu_y = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    if (!source[i].allFinite() || !target[i].allFinite()) {
      fail("non-finite coordinate in point pair " + std::to_string(i));
    }
    mu_x += source[i];
    mu_y += target[i];
  }
  const double inv_n = 1.0 / static_cast<double>(n);
  mu_x *= inv_n;
  mu_y *= inv_n;
  // Umeyama Eqs. 36-38: variance of the source and the cross-covariance.
  double var_x = 0.0;
  Mat3 sigma_xy = Mat3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 dx = source[i] - mu_x;
    var_x += dx.squaredNorm();
    sigma_xy += (target[i] - mu_y) * dx.transpose();
  }
  var_x *= inv_n;
  sigma_xy *= inv_n;
  const Eigen::JacobiSVD<Mat3> svd(sigma_xy, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vec3 d = svd.singularValues();
  if (!(d[0] > 0.0) || d[1] <= kRankTolerance * d[0]) {
    fail("degenerate point sets (collinear or coincident): rotation not determined");
  }
  // Eq. 43: S = diag(1, 1, det(U) det(V)) keeps R a proper rotation (also for planar sets).
  Vec3 S = Vec3::Ones();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) S[2] = -1.0;
  const Mat3 R = svd.matrixU() * S.asDiagonal() * svd.matrixV().transpose();
  const double s = with_scale ? d.dot(S) / var_x : 1.0;  // Eq. 42
  AlignmentResult out;
  out.scale = s;
  out.T_target_source = SE3(SO3::from_matrix(R), mu_y - s * (R * mu_x));  // Eq. 41
  double sq = 0.0;
  for (std::size_t i = 0; i < n; ++i) sq += (target[i] - out.apply(source[i])).squaredNorm();
  out.rmse = std::sqrt(sq * inv_n);
  return out;
}

}  // namespace

AlignmentResult align_se3(std::span<const Vec3> source, std::span<const Vec3> target) {
  return umeyama(source, target, false, "align_se3");
}

AlignmentResult align_sim3(std::span<const Vec3> source, std::span<const Vec3> target) {
  return umeyama(source, target, true, "align_sim3");
}

}  // namespace liotrack
