#include "liotrack/geometry/se3.hpp"

namespace liotrack {

namespace {

// Q(rho, theta) of Barfoot (2017), Eq. 7.86: the off-diagonal block of the SE(3) left Jacobian.
Mat3 q_block(const Vec3& rho, const Vec3& theta) {
  const Mat3 P = hat(rho);
  const Mat3 T = hat(theta);
  const double t2 = theta.squaredNorm();
  double a;  // (t - sin t) / t^3
  double b;  // (t^2 + 2 cos t - 2) / (2 t^4)
  double c;  // (2 t - 3 sin t + t cos t) / (2 t^5)
  if (t2 < 1e-6) {
    // Taylor series; the next terms are O(t^4) relative to the first.
    a = 1.0 / 6.0 - t2 / 120.0;
    b = 1.0 / 24.0 - t2 / 720.0;
    c = 1.0 / 120.0 - t2 / 2520.0;
  } else {
    const double t = std::sqrt(t2);
    const double s = std::sin(t);
    const double co = std::cos(t);
    a = (t - s) / (t2 * t);
    b = (t2 + 2.0 * co - 2.0) / (2.0 * t2 * t2);
    c = (2.0 * t - 3.0 * s + t * co) / (2.0 * t2 * t2 * t);
  }
  const Mat3 TP = T * P;
  const Mat3 PT = P * T;
  const Mat3 TPT = TP * T;
  return 0.5 * P + a * (TP + PT + TPT) + b * (T * TP + PT * T - 3.0 * TPT) +
         c * (TPT * T + T * TPT);
}

}  // namespace

Mat6 SE3::left_jacobian(const Vec6& tau) {
  const Vec3 rho = tau.head<3>();
  const Vec3 theta = tau.tail<3>();
  Mat6 J = Mat6::Zero();
  const Mat3 Jl = SO3::left_jacobian(theta);
  J.topLeftCorner<3, 3>() = Jl;
  J.bottomRightCorner<3, 3>() = Jl;
  J.topRightCorner<3, 3>() = q_block(rho, theta);
  return J;
}

Mat6 SE3::left_jacobian_inverse(const Vec6& tau) {
  const Vec3 rho = tau.head<3>();
  const Vec3 theta = tau.tail<3>();
  Mat6 J = Mat6::Zero();
  const Mat3 Jli = SO3::left_jacobian_inverse(theta);
  J.topLeftCorner<3, 3>() = Jli;
  J.bottomRightCorner<3, 3>() = Jli;
  J.topRightCorner<3, 3>() = -Jli * q_block(rho, theta) * Jli;
  return J;
}

}  // namespace liotrack
