#pragma once
// SE(3): rigid transforms. Tangent vector tau = [rho; theta] (translation part first, as the
// seed's error state [dp; dtheta]). Perturbations on the right, see so3.hpp.
//
// Naming: T_a_b maps points from frame b into frame a (p_a = T_a_b * p_b), so
// T_a_c = T_a_b * T_b_c and T_world_lidar places the sensor in the world.

#include "liotrack/geometry/so3.hpp"

namespace liotrack {

class SE3 {
 public:
  SE3() = default;
  SE3(const SO3& R, const Vec3& t) : R_(R), t_(t) {}
  static SE3 identity() { return {}; }
  static SE3 from_matrix(const Mat4& T) {
    return {SO3::from_matrix(T.topLeftCorner<3, 3>()), T.topRightCorner<3, 1>()};
  }
  static SE3 from_translation(const Vec3& t) { return {SO3(), t}; }
  /// A planar pose: position (x, y, z) and a rotation of yaw about z.
  static SE3 from_xyz_yaw(const Vec3& t, double yaw) { return {SO3::rot_z(yaw), t}; }

  /// Exp: se(3) -> SE(3). J_out_tau = Jr(tau).
  static SE3 exp(const Vec6& tau, Mat6* J_out_tau = nullptr) {
    const Vec3 rho = tau.head<3>();
    const Vec3 theta = tau.tail<3>();
    if (J_out_tau) *J_out_tau = right_jacobian(tau);
    return {SO3::exp(theta), SO3::left_jacobian(theta) * rho};
  }

  /// Log: SE(3) -> se(3). J_out_this = Jr^-1(Log(this)).
  [[nodiscard]] Vec6 log(Mat6* J_out_this = nullptr) const {
    Vec6 tau;
    const Vec3 theta = R_.log();
    tau.head<3>() = SO3::left_jacobian_inverse(theta) * t_;
    tau.tail<3>() = theta;
    if (J_out_this) *J_out_this = right_jacobian_inverse(tau);
    return tau;
  }

  /// J_out_this = -Ad(this).
  [[nodiscard]] SE3 inverse(Mat6* J_out_this = nullptr) const {
    if (J_out_this) *J_out_this = -adjoint();
    const SO3 Ri = R_.inverse();
    return {Ri, -(Ri * t_)};
  }

  /// this * other. J_out_this = Ad(other^-1), J_out_other = I.
  [[nodiscard]] SE3 compose(const SE3& other, Mat6* J_out_this = nullptr,
                            Mat6* J_out_other = nullptr) const {
    if (J_out_this) *J_out_this = other.inverse().adjoint();
    if (J_out_other) J_out_other->setIdentity();
    return {R_ * other.R_, R_ * other.t_ + t_};
  }

  /// this^-1 * other (the relative transform), with Jacobians.
  [[nodiscard]] SE3 between(const SE3& other, Mat6* J_out_this = nullptr,
                            Mat6* J_out_other = nullptr) const {
    Mat6 J_inv;
    Mat6 J_c;
    const SE3 inv = inverse(J_out_this ? &J_inv : nullptr);
    const SE3 out = inv.compose(other, J_out_this ? &J_c : nullptr, J_out_other);
    if (J_out_this) *J_out_this = J_c * J_inv;
    return out;
  }

  /// R p + t. J_out_this = [R, -R hat(p)], J_out_p = R.
  [[nodiscard]] Vec3 act(const Vec3& p, Mat36* J_out_this = nullptr, Mat3* J_out_p = nullptr) const {
    const Mat3 R = R_.matrix();
    if (J_out_this) {
      J_out_this->leftCols<3>() = R;
      J_out_this->rightCols<3>() = -R * hat(p);
    }
    if (J_out_p) *J_out_p = R;
    return R * p + t_;
  }

  [[nodiscard]] SE3 plus(const Vec6& tau) const { return compose(exp(tau)); }
  [[nodiscard]] Vec6 minus(const SE3& other) const { return other.between(*this).log(); }

  /// Ad(T) = [R, hat(t) R; 0, R], so that T Exp(tau) = Exp(Ad tau) T.
  [[nodiscard]] Mat6 adjoint() const {
    Mat6 A = Mat6::Zero();
    const Mat3 R = R_.matrix();
    A.topLeftCorner<3, 3>() = R;
    A.topRightCorner<3, 3>() = hat(t_) * R;
    A.bottomRightCorner<3, 3>() = R;
    return A;
  }

  SE3 operator*(const SE3& other) const { return compose(other); }
  Vec3 operator*(const Vec3& p) const { return R_ * p + t_; }

  [[nodiscard]] const SO3& so3() const { return R_; }
  [[nodiscard]] SO3& so3() { return R_; }
  [[nodiscard]] Mat3 rotation() const { return R_.matrix(); }
  [[nodiscard]] const Vec3& translation() const { return t_; }
  [[nodiscard]] Vec3& translation() { return t_; }
  [[nodiscard]] Mat4 matrix() const {
    Mat4 T = Mat4::Identity();
    T.topLeftCorner<3, 3>() = R_.matrix();
    T.topRightCorner<3, 1>() = t_;
    return T;
  }

  /// Geodesic interpolation on SE(3): this * Exp(s * Log(this^-1 * other)).
  [[nodiscard]] SE3 interpolate(const SE3& other, double s) const {
    return compose(exp(s * other.minus(*this)));
  }
  /// Rotation by slerp and translation linearly (the usual interpolation of trajectories,
  /// independent of where the body origin is).
  [[nodiscard]] SE3 interpolate_decoupled(const SE3& other, double s) const {
    return {R_.interpolate(other.R_, s), (1.0 - s) * t_ + s * other.t_};
  }

  // Jacobians of the exponential map, Barfoot, "State Estimation for Robotics", Sec. 7.1.5,
  // reordered for tau = [rho; theta]: Jl = [Jl(theta), Q(rho, theta); 0, Jl(theta)].
  static Mat6 left_jacobian(const Vec6& tau);
  static Mat6 right_jacobian(const Vec6& tau) { return left_jacobian(-tau); }
  static Mat6 left_jacobian_inverse(const Vec6& tau);
  static Mat6 right_jacobian_inverse(const Vec6& tau) { return left_jacobian_inverse(-tau); }

 private:
  SO3 R_;
  Vec3 t_ = Vec3::Zero();
};

}  // namespace liotrack
