#include "liotrack/pipeline/object_factors.hpp"

#include <Eigen/Cholesky>

#include <cmath>
#include <stdexcept>

namespace liotrack {

namespace {

template <class M>
Eigen::Map<M> as_map(double* p) {
  return Eigen::Map<M>(p);
}

using RowMat6 = Eigen::Matrix<double, 6, 6, Eigen::RowMajor>;

void check_sigma(const Vec6& sigma, const char* who) {
  if (!sigma.allFinite() || !(sigma.minCoeff() > 0.0)) {
    throw std::invalid_argument(std::string(who) + ": every sigma must be finite and > 0");
  }
}
void check_dt(double dt, const char* who) {
  if (!std::isfinite(dt) || !(dt > 0.0)) throw std::invalid_argument(std::string(who) + ": dt must be > 0");
}

// The decoupled pose perturbation (p + dp, R Exp(dtheta)) is, to first order, the SE(3) right
// perturbation [R^T dp; dtheta]: this maps the block tangent to the SE(3) tangent.
Mat6 decoupled_to_right(const SE3& T) {
  Mat6 D = Mat6::Identity();
  D.topLeftCorner<3, 3>() = T.rotation().transpose();
  return D;
}

}  // namespace

ObjectMotionFactor::ObjectMotionFactor(double dt, const Vec6& sigma) : dt_(dt) {
  check_dt(dt, "ObjectMotionFactor");
  check_sigma(sigma, "ObjectMotionFactor");
  w_ = (sigma * std::sqrt(dt)).cwiseInverse();
}

// Eq. 1 as a residual: E = (T_i Exp(xi_i dt))^-1 T_j, r = Log(E), with
//   d r / d tau_j  =  Jr^-1(r)
//   d r / d tau_i  = -Jr^-1(r) Ad(T_j^-1 T_i)
//   d r / d xi_i   = -Jr^-1(r) Ad(E^-1) Jr(xi_i dt) dt
// for right perturbations tau of T_i and T_j (then mapped to the decoupled tangent).
bool ObjectMotionFactor::evaluate(const double* const* blocks, double* residuals,
                                  double* const* jacobians) const {
  const SE3 T_i = read_pose(blocks[0]);
  const SE3 T_j = read_pose(blocks[1]);
  const Vec6 xi = Eigen::Map<const Vec6>(blocks[2]);
  const SE3 A = T_i * SE3::exp(xi * dt_);
  const SE3 E = A.inverse() * T_j;
  const Vec6 r = E.log();
  as_map<Vec6>(residuals) = w_.asDiagonal() * r;
  if (!jacobians) return r.allFinite();
  const Mat6 Jr_inv = SE3::right_jacobian_inverse(r);
  const Mat6 W = w_.asDiagonal();
  if (jacobians[0]) {
    as_map<RowMat6>(jacobians[0]) = -W * Jr_inv * (T_j.inverse() * T_i).adjoint() * decoupled_to_right(T_i);
  }
  if (jacobians[1]) as_map<RowMat6>(jacobians[1]) = W * Jr_inv * decoupled_to_right(T_j);
  if (jacobians[2]) {
    as_map<RowMat6>(jacobians[2]) =
        -W * Jr_inv * E.inverse().adjoint() * SE3::right_jacobian(xi * dt_) * dt_;
  }
  return r.allFinite();
}

ObjectVelocityFactor::ObjectVelocityFactor(double dt, const Vec6& sigma) {
  check_dt(dt, "ObjectVelocityFactor");
  check_sigma(sigma, "ObjectVelocityFactor");
  w_ = (sigma * std::sqrt(dt)).cwiseInverse();
}

bool ObjectVelocityFactor::evaluate(const double* const* blocks, double* residuals,
                                    double* const* jacobians) const {
  const Vec6 xi_i = Eigen::Map<const Vec6>(blocks[0]);
  const Vec6 xi_j = Eigen::Map<const Vec6>(blocks[1]);
  as_map<Vec6>(residuals) = w_.asDiagonal() * (xi_j - xi_i);
  if (jacobians && jacobians[0]) as_map<RowMat6>(jacobians[0]) = -Mat6(w_.asDiagonal());
  if (jacobians && jacobians[1]) as_map<RowMat6>(jacobians[1]) = Mat6(w_.asDiagonal());
  return true;
}

ObjectVelocityPrior::ObjectVelocityPrior(const Vec6& xi0, const Vec6& sigma) : xi0_(xi0) {
  check_sigma(sigma, "ObjectVelocityPrior");
  if (!xi0.allFinite()) throw std::invalid_argument("ObjectVelocityPrior: xi0 is not finite");
  w_ = sigma.cwiseInverse();
}

bool ObjectVelocityPrior::evaluate(const double* const* blocks, double* residuals,
                                   double* const* jacobians) const {
  const Vec6 xi = Eigen::Map<const Vec6>(blocks[0]);
  as_map<Vec6>(residuals) = w_.asDiagonal() * (xi - xi0_);
  if (jacobians && jacobians[0]) as_map<RowMat6>(jacobians[0]) = Mat6(w_.asDiagonal());
  return true;
}

ObjectStatePrior::ObjectStatePrior(const SE3& T0, const Vec6& xi0, const Eigen::Matrix<double, 12, 12>& P)
    : T0_(T0), xi0_(xi0) {
  if (!xi0.allFinite() || !T0.translation().allFinite() || !P.allFinite()) {
    throw std::invalid_argument("ObjectStatePrior: a non-finite state or covariance");
  }
  if (!P.isApprox(P.transpose(), 1e-9)) throw std::invalid_argument("ObjectStatePrior: P is not symmetric");
  const Eigen::LLT<Eigen::Matrix<double, 12, 12>> llt(P);
  if (llt.info() != Eigen::Success) throw std::invalid_argument("ObjectStatePrior: P is not positive definite");
  W_ = llt.matrixL().solve(Eigen::Matrix<double, 12, 12>::Identity());
  if (!W_.allFinite()) throw std::invalid_argument("ObjectStatePrior: P is singular");
}

bool ObjectStatePrior::evaluate(const double* const* blocks, double* residuals, double* const* jacobians) const {
  const SE3 T = read_pose(blocks[0]);
  const Vec6 xi = Eigen::Map<const Vec6>(blocks[1]);
  const Vec3 dtheta = (T0_.so3().inverse() * T.so3()).log();
  Eigen::Matrix<double, 12, 1> e;
  e << T.translation() - T0_.translation(), dtheta, xi - xi0_;
  as_map<Eigen::Matrix<double, 12, 1>>(residuals) = W_ * e;
  if (!jacobians) return e.allFinite();
  using RowMat12x6 = Eigen::Matrix<double, 12, 6, Eigen::RowMajor>;
  if (jacobians[0]) {
    RowMat12x6 J;
    J.leftCols<3>() = W_.middleCols<3>(0);
    J.rightCols<3>() = W_.middleCols<3>(3) * SO3::right_jacobian_inverse(dtheta);
    as_map<RowMat12x6>(jacobians[0]) = J;
  }
  if (jacobians[1]) as_map<RowMat12x6>(jacobians[1]) = W_.rightCols<6>();
  return e.allFinite();
}

}  // namespace liotrack
