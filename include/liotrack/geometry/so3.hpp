#pragma once
// SO(3): rotations in 3D, with tangent space so(3) = R^3.
//
// Perturbation convention, written once for all of liotrack:
//   right plus    X (+) tau = X * Exp(tau)
//   right minus   Y (-) X   = Log(X^-1 * Y)
//   Jacobians     J_f_X = d( f(X (+) tau) (-) f(X) ) / d tau  at tau = 0
// i.e. perturbations live in the local (body) frame, as in manif and in Sola, Deray and
// Atchuthan, "A micro Lie theory for state estimation in robotics" (2018). The seed's ESKF
// (Eq. 6: R_true = R_nominal * Exp(dtheta)) uses the same convention.
// Functions that return Jacobians take them as optional out-parameters (nullptr = not needed).

#include <algorithm>
#include <cmath>

#include "liotrack/geometry/types.hpp"

namespace liotrack {

class SO3 {
 public:
  SO3() = default;
  /// From a (not necessarily unit) quaternion; it is normalised.
  explicit SO3(const Quat& q) : q_(q.normalized()) {}
  /// From a rotation matrix (orthonormalised through the quaternion).
  static SO3 from_matrix(const Mat3& R) { return SO3(Quat(R)); }
  static SO3 identity() { return {}; }
  static SO3 rot_x(double a) { return SO3(Quat(Eigen::AngleAxisd(a, Vec3::UnitX()))); }
  static SO3 rot_y(double a) { return SO3(Quat(Eigen::AngleAxisd(a, Vec3::UnitY()))); }
  static SO3 rot_z(double a) { return SO3(Quat(Eigen::AngleAxisd(a, Vec3::UnitZ()))); }
  /// R = Rz(yaw) * Ry(pitch) * Rx(roll) (the KITTI devkit and aerospace convention).
  static SO3 from_rpy(double roll, double pitch, double yaw) {
    return rot_z(yaw) * rot_y(pitch) * rot_x(roll);
  }

  /// Exp: so(3) -> SO(3). J_out_phi = Jr(phi).
  static SO3 exp(const Vec3& phi, Mat3* J_out_phi = nullptr) {
    const double theta2 = phi.squaredNorm();
    const double theta = std::sqrt(theta2);
    double s;  // sin(theta/2) / theta
    double c;  // cos(theta/2)
    if (theta < 1e-6) {
      s = 0.5 - theta2 / 48.0;
      c = 1.0 - theta2 / 8.0;
    } else {
      s = std::sin(0.5 * theta) / theta;
      c = std::cos(0.5 * theta);
    }
    if (J_out_phi) *J_out_phi = right_jacobian(phi);
    return SO3(Quat(c, s * phi.x(), s * phi.y(), s * phi.z()));
  }

  /// Log: SO(3) -> so(3), angle in [0, pi]. J_out_this = Jr^-1(Log(this)).
  [[nodiscard]] Vec3 log(Mat3* J_out_this = nullptr) const {
    // Take the quaternion with w >= 0 so that the angle is in [0, pi].
    const double sign = q_.w() < 0.0 ? -1.0 : 1.0;
    const double w = sign * q_.w();
    const Vec3 v = sign * q_.vec();
    const double n = v.norm();
    Vec3 phi;
    if (n < 1e-8) {
      // theta = 2 atan(n / w) ~ 2 n / w (1 - n^2 / (3 w^2))
      phi = (2.0 / w) * (1.0 - n * n / (3.0 * w * w)) * v;
    } else {
      phi = (2.0 * std::atan2(n, w) / n) * v;
    }
    if (J_out_this) *J_out_this = right_jacobian_inverse(phi);
    return phi;
  }

  [[nodiscard]] SO3 inverse(Mat3* J_out_this = nullptr) const {
    if (J_out_this) *J_out_this = -matrix();
    return SO3(q_.conjugate(), Normalized{});
  }

  /// this * other. J_out_this = R_other^T, J_out_other = I.
  [[nodiscard]] SO3 compose(const SO3& other, Mat3* J_out_this = nullptr,
                            Mat3* J_out_other = nullptr) const {
    if (J_out_this) *J_out_this = other.matrix().transpose();
    if (J_out_other) J_out_other->setIdentity();
    return SO3((q_ * other.q_).normalized(), Normalized{});
  }

  /// R * v. J_out_this = -R hat(v), J_out_v = R.
  [[nodiscard]] Vec3 act(const Vec3& v, Mat3* J_out_this = nullptr,
                         Mat3* J_out_v = nullptr) const {
    const Mat3 R = matrix();
    if (J_out_this) *J_out_this = -R * hat(v);
    if (J_out_v) *J_out_v = R;
    return R * v;
  }

  /// this (+) tau = this * Exp(tau).
  [[nodiscard]] SO3 plus(const Vec3& tau) const { return compose(exp(tau)); }
  /// this (-) other = Log(other^-1 * this).
  [[nodiscard]] Vec3 minus(const SO3& other) const { return other.inverse().compose(*this).log(); }

  /// Adjoint: Ad(R) = R, so that R Exp(tau) = Exp(Ad tau) R.
  [[nodiscard]] Mat3 adjoint() const { return matrix(); }

  SO3 operator*(const SO3& other) const { return compose(other); }
  Vec3 operator*(const Vec3& v) const { return q_ * v; }

  [[nodiscard]] Mat3 matrix() const { return q_.toRotationMatrix(); }
  [[nodiscard]] const Quat& quaternion() const { return q_; }
  /// (roll, pitch, yaw) with R = Rz(yaw) Ry(pitch) Rx(roll); pitch in [-pi/2, pi/2].
  [[nodiscard]] Vec3 rpy() const {
    const Mat3 R = matrix();
    const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
    const double roll = std::atan2(R(2, 1), R(2, 2));
    const double yaw = std::atan2(R(1, 0), R(0, 0));
    return {roll, pitch, yaw};
  }
  /// Heading of the rotated x axis in the x-y plane.
  [[nodiscard]] double yaw() const {
    const Vec3 x = q_ * Vec3::UnitX();
    return std::atan2(x.y(), x.x());
  }

  // Jacobians of the exponential map (Sola et al. 2018, Eqs. 143-146).
  static Mat3 right_jacobian(const Vec3& phi) {
    const double t2 = phi.squaredNorm();
    const Mat3 P = hat(phi);
    if (t2 < 1e-10) return Mat3::Identity() - 0.5 * P + (1.0 / 6.0) * P * P;
    const double t = std::sqrt(t2);
    return Mat3::Identity() - ((1.0 - std::cos(t)) / t2) * P + ((t - std::sin(t)) / (t2 * t)) * P * P;
  }
  static Mat3 left_jacobian(const Vec3& phi) { return right_jacobian(-phi); }
  static Mat3 right_jacobian_inverse(const Vec3& phi) {
    const double t2 = phi.squaredNorm();
    const Mat3 P = hat(phi);
    if (t2 < 1e-10) return Mat3::Identity() + 0.5 * P + (1.0 / 12.0) * P * P;
    const double t = std::sqrt(t2);
    const double c = 1.0 / t2 - (1.0 + std::cos(t)) / (2.0 * t * std::sin(t));
    return Mat3::Identity() + 0.5 * P + c * P * P;
  }
  static Mat3 left_jacobian_inverse(const Vec3& phi) { return right_jacobian_inverse(-phi); }

  /// Geodesic interpolation: this * Exp(s * Log(this^-1 * other)).
  [[nodiscard]] SO3 interpolate(const SO3& other, double s) const {
    return compose(exp(s * other.minus(*this)));
  }

 private:
  struct Normalized {};
  SO3(const Quat& q, Normalized) : q_(q) {}
  Quat q_ = Quat::Identity();
};

}  // namespace liotrack
