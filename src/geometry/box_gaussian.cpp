#include "liotrack/geometry/box_gaussian.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace liotrack {

namespace {

void check_box(const Box3& b, const char* where) {
  if (!b.center.allFinite() || !b.size.allFinite() || !std::isfinite(b.yaw)) {
    throw std::invalid_argument(std::string(where) + ": box has a non-finite value");
  }
  if (!(b.size.minCoeff() > 0.0)) {
    throw std::invalid_argument(std::string(where) + ": box size must be positive");
  }
}

// Cholesky factor of a covariance, checked: finite and positive definite.
Eigen::LLT<Mat3> checked_llt(const Gaussian3& g, const char* where) {
  if (!g.mean.allFinite() || !g.cov.allFinite()) {
    throw std::invalid_argument(std::string(where) + ": non-finite mean or covariance");
  }
  Eigen::LLT<Mat3> llt(g.cov);
  if (llt.info() != Eigen::Success || !(llt.matrixLLT().diagonal().minCoeff() > 0.0)) {
    throw std::invalid_argument(std::string(where) + ": covariance is not positive definite");
  }
  return llt;
}

}  // namespace

void BoxGaussianConfig::validate() const {
  require(std::isfinite(scale) && scale > 0.0, "scale", "must be a positive finite number");
  require(covariance == BoxCovariance::Printed || covariance == BoxCovariance::ThreeSigma ||
              covariance == BoxCovariance::Uniform,
          "covariance", "unknown value");
}

Vec3 box_variances(const Vec3& size, const BoxGaussianConfig& config) {
  switch (config.covariance) {
    case BoxCovariance::Printed:  // Eq. 15: diag(l/3, w/3, h/3)
      return config.scale * size / 3.0;
    case BoxCovariance::ThreeSigma:
      return config.scale * (size / 6.0).cwiseAbs2();
    case BoxCovariance::Uniform:
      return config.scale * size.cwiseAbs2() / 12.0;
  }
  throw std::invalid_argument("box_variances: unknown BoxCovariance");
}

Gaussian3 box_gaussian(const Box3& box, const BoxGaussianConfig& config) {
  check_box(box, "box_gaussian");
  const Mat3 R = SO3::rot_z(box.yaw).matrix();
  // Eq. 16: Sigma = R diag(v) R^T.
  return {box.center, R * box_variances(box.size, config).asDiagonal() * R.transpose()};
}

double normal_distribution_divergence(const Gaussian3& p1, const Gaussian3& p2) {
  const Eigen::LLT<Mat3> llt1 = checked_llt(p1, "normal_distribution_divergence");
  const Eigen::LLT<Mat3> llt2 = checked_llt(p2, "normal_distribution_divergence");
  const Mat3 S1_inv_S2 = llt1.solve(p2.cov);
  const Mat3 S2_inv_S1 = llt2.solve(p1.cov);
  const Vec3 d = p1.mean - p2.mean;
  // Eq. 17.
  const double trace_part = 0.5 * (S1_inv_S2.trace() + S2_inv_S1.trace() - 6.0);
  const double mahalanobis_part = 0.5 * (d.dot(llt1.solve(d)) + d.dot(llt2.solve(d)));
  return trace_part + mahalanobis_part;
}

double ndd(const Box3& a, const Box3& b, const BoxGaussianConfig& config) {
  check_box(a, "ndd");
  check_box(b, "ndd");
  const Vec3 va = box_variances(a.size, config);
  const Vec3 vb = box_variances(b.size, config);
  // Eq. 17 in the box frames. With delta the relative heading, Sigma_b seen in a's frame has
  // the diagonal (vb_l c^2 + vb_w s^2, vb_l s^2 + vb_w c^2, vb_h), and symmetrically; only the
  // diagonal enters tr(diag(1/va) M).
  const double delta = b.yaw - a.yaw;
  const double c = std::cos(delta);
  const double s = std::sin(delta);
  const double c2 = c * c;
  const double s2 = s * s;
  const double tr_ab = (vb.x() * c2 + vb.y() * s2) / va.x() + (vb.x() * s2 + vb.y() * c2) / va.y() +
                       vb.z() / va.z();
  const double tr_ba = (va.x() * c2 + va.y() * s2) / vb.x() + (va.x() * s2 + va.y() * c2) / vb.y() +
                       va.z() / vb.z();
  // The centre offset in each box's frame: R_z(yaw)^T d.
  const Vec3 d = b.center - a.center;
  const double ca = std::cos(a.yaw);
  const double sa = std::sin(a.yaw);
  const double xa = ca * d.x() + sa * d.y();
  const double ya = -sa * d.x() + ca * d.y();
  const double xb = c * xa + s * ya;  // rotate a's frame by -delta into b's frame
  const double yb = -s * xa + c * ya;
  const double dz2 = d.z() * d.z();
  const double m_a = xa * xa / va.x() + ya * ya / va.y() + dz2 / va.z();
  const double m_b = xb * xb / vb.x() + yb * yb / vb.y() + dz2 / vb.z();
  return 0.5 * (tr_ab + tr_ba - 6.0) + 0.5 * (m_a + m_b);
}

Vec6 ndd_residual(const Gaussian3& p1, const Gaussian3& p2) {
  const Eigen::LLT<Mat3> llt1 = checked_llt(p1, "ndd_residual");
  const Eigen::LLT<Mat3> llt2 = checked_llt(p2, "ndd_residual");
  const Mat3 I = Mat3::Identity();
  const Mat3 A = 0.5 * (llt1.solve(I) + llt2.solve(I));
  const Eigen::LLT<Mat3> llt_A(A);
  Vec6 r;
  // d^T A d = |L^T d|^2 with A = L L^T: the Mahalanobis term of Eq. 17.
  r.head<3>() = llt_A.matrixU() * (p1.mean - p2.mean);
  // The trace term: the eigenvalues of Sigma1^-1 Sigma2 are the generalized eigenvalues l_i
  // of (Sigma2, Sigma1), those of Sigma2^-1 Sigma1 are 1 / l_i, so
  // 1/2 tr(...) = 1/2 sum (l_i + 1/l_i - 2) = sum ((sqrt(l_i) - 1/sqrt(l_i)) / sqrt(2))^2.
  const Eigen::GeneralizedSelfAdjointEigenSolver<Mat3> ges(p2.cov, p1.cov, Eigen::EigenvaluesOnly);
  const Vec3 lambda = ges.eigenvalues();
  for (int i = 0; i < 3; ++i) {
    const double sl = std::sqrt(lambda[i]);
    r[3 + i] = (sl - 1.0 / sl) * std::sqrt(0.5);
  }
  return r;
}

}  // namespace liotrack
