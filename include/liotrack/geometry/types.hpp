#pragma once
// Short names for the Eigen types used across liotrack, common constants and the angle helpers.

#include <limits>
#include <numbers>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace liotrack {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kDeg = kPi / 180.0;  ///< radians per degree
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat2 = Eigen::Matrix2d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat36 = Eigen::Matrix<double, 3, 6>;
using Quat = Eigen::Quaterniond;

/// Skew-symmetric matrix of v: hat(a) * b == a.cross(b).
inline Mat3 hat(const Vec3& v) {
  Mat3 m;
  m << 0.0, -v.z(), v.y(),  //
      v.z(), 0.0, -v.x(),   //
      -v.y(), v.x(), 0.0;
  return m;
}

/// Inverse of hat() (reads the skew-symmetric part).
inline Vec3 vee(const Mat3& m) {
  return {0.5 * (m(2, 1) - m(1, 2)), 0.5 * (m(0, 2) - m(2, 0)), 0.5 * (m(1, 0) - m(0, 1))};
}

/// Angle wrapped to (-pi, pi].
double wrap_angle(double a);

/// Difference a - b wrapped to (-pi, pi].
inline double angle_diff(double a, double b) { return wrap_angle(a - b); }

/// Difference a - b modulo pi, wrapped to (-pi/2, pi/2]: the heading difference of two boxes
/// when a 180-degree flip is not an error (seed 000, Sec. III-D).
double angle_diff_mod_pi(double a, double b);

}  // namespace liotrack
