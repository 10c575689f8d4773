#pragma once
// A smooth, continuous-time body trajectory: six uniform cubic B-spline channels
// (x, y, z, roll, pitch, yaw; R = Rz(yaw) Ry(pitch) Rx(roll)) plus optional sums of sinusoids
// per channel (wave motion of a vessel). Position is C2, so the IMU's specific force is
// continuous; every derivative is analytic (no finite differences), which lets a test
// integrate the simulated IMU back into this trajectory.
//
// Control point j sits at time t_first + j * dt. With N control points the spline is
// defined on [t_first + dt, t_first + (N - 2) dt]; outside it the end states are held
// (position and attitude frozen, derivatives zero) - callers keep inside the domain.

#include <array>
#include <vector>

#include "liotrack/geometry/se3.hpp"

namespace liotrack {

/// a * sin(2 pi t / period + phase).
struct Sinusoid {
  double amplitude = 0.0;  ///< channel units (m or rad)
  double period = 1.0;     ///< s
  double phase = 0.0;      ///< rad
};

/// Pose and derivatives of the body at one time.
struct KinematicState {
  SE3 T_world_body;
  Vec3 velocity = Vec3::Zero();      ///< m/s, world frame
  Vec3 acceleration = Vec3::Zero();  ///< m/s^2, world frame
  Vec3 omega_body = Vec3::Zero();    ///< rad/s, angular rate in the body frame
  Vec3 rpy = Vec3::Zero();           ///< rad
  Vec3 rpy_rate = Vec3::Zero();      ///< rad/s
};

class SplineTrajectory {
 public:
  /// Channel order of control points and waves.
  enum Channel { X = 0, Y, Z, Roll, Pitch, Yaw };
  using Sample = Eigen::Matrix<double, 6, 1>;  ///< (x, y, z, roll, pitch, yaw), yaw unwrapped

  SplineTrajectory() = default;
  /// Throws std::invalid_argument for fewer than 4 control points, dt <= 0 or non-finite values.
  SplineTrajectory(double t_first, double dt, std::vector<Sample> control_points);

  /// Adds a wave term to one channel (e.g. roll of a vessel).
  void add_wave(Channel channel, const Sinusoid& wave);

  [[nodiscard]] bool empty() const { return control_.empty(); }
  [[nodiscard]] double t_begin() const { return t_first_ + dt_; }
  [[nodiscard]] double t_end() const;
  [[nodiscard]] double knot_spacing() const { return dt_; }

  [[nodiscard]] KinematicState state(double t) const;
  [[nodiscard]] SE3 pose(double t) const;

  /// Body angular rate from Euler angles and their rates (R = Rz Ry Rx): omega_body = E * rpy_rate.
  static Vec3 omega_from_euler_rates(const Vec3& rpy, const Vec3& rpy_rate);

 private:
  /// Channel values, first and second derivatives at t.
  void evaluate(double t, Sample& value, Sample& d1, Sample& d2) const;

  double t_first_ = 0.0;
  double dt_ = 1.0;
  std::vector<Sample> control_;
  std::array<std::vector<Sinusoid>, 6> waves_;
};

}  // namespace liotrack
