// SplineTrajectory: analytic derivatives against numeric ones, exact reproduction of linear
// motion, and the Euler-rate -> body-rate map against differentiated rotations.

#include <gtest/gtest.h>

#include <cmath>

#include "liotrack/sim/spline_trajectory.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

SplineTrajectory wiggly() {
  std::vector<SplineTrajectory::Sample> c;
  for (int j = 0; j < 40; ++j) {
    const double t = 0.25 * j;
    SplineTrajectory::Sample s;
    s << 3.0 * t + std::sin(t), 2.0 * std::cos(0.7 * t), 0.1 * std::sin(2.0 * t), 0.05 * std::sin(1.3 * t),
        0.04 * std::cos(0.9 * t), 0.3 * t + 0.5 * std::sin(0.4 * t);
    c.push_back(s);
  }
  SplineTrajectory traj(-0.25, 0.25, c);
  traj.add_wave(SplineTrajectory::Roll, {0.05, 4.0, 0.3});
  traj.add_wave(SplineTrajectory::Z, {0.15, 6.0, 1.0});
  return traj;
}

TEST(SplineTrajectory, DomainFromControlPoints) {
  const SplineTrajectory t = wiggly();
  EXPECT_DOUBLE_EQ(t.t_begin(), 0.0);
  EXPECT_DOUBLE_EQ(t.t_end(), -0.25 + 38 * 0.25);
  EXPECT_THROW(SplineTrajectory(0.0, 0.1, std::vector<SplineTrajectory::Sample>(3)), std::invalid_argument);
  EXPECT_THROW(SplineTrajectory(0.0, 0.0, std::vector<SplineTrajectory::Sample>(5)), std::invalid_argument);
}

TEST(SplineTrajectory, ReproducesLinearMotionExactly) {
  // A cubic B-spline reproduces polynomials of degree 1: control points on a line give the line.
  std::vector<SplineTrajectory::Sample> c;
  SplineTrajectory::Sample a;
  SplineTrajectory::Sample b;
  a << 1, 2, 3, 0.1, 0.2, 0.3;
  b << 4, -1, 0.5, 0.01, -0.02, 0.2;
  for (int j = 0; j < 10; ++j) c.push_back(a + b * (0.1 * (j - 1)));
  const SplineTrajectory t(-0.1, 0.1, c);
  for (double s = 0.0; s <= t.t_end(); s += 0.037) {
    const KinematicState k = t.state(s);
    EXPECT_NEAR((k.T_world_body.translation() - (a.head<3>() + b.head<3>() * s)).norm(), 0.0, 1e-12);
    EXPECT_NEAR((k.velocity - b.head<3>()).norm(), 0.0, 1e-12);
    EXPECT_NEAR(k.acceleration.norm(), 0.0, 1e-10);
    EXPECT_NEAR((k.rpy - (a.tail<3>() + b.tail<3>() * s)).norm(), 0.0, 1e-12);
  }
}

TEST(SplineTrajectory, DerivativesMatchNumeric) {
  const SplineTrajectory t = wiggly();
  const double h = 1e-5;
  for (double s = 0.3; s < 8.5; s += 0.61) {
    const KinematicState k = t.state(s);
    const Vec3 p1 = t.pose(s + h).translation();
    const Vec3 p0 = t.pose(s - h).translation();
    EXPECT_NEAR((k.velocity - (p1 - p0) / (2 * h)).norm(), 0.0, 1e-6) << s;
    const Vec3 v1 = t.state(s + h).velocity;
    const Vec3 v0 = t.state(s - h).velocity;
    EXPECT_NEAR((k.acceleration - (v1 - v0) / (2 * h)).norm(), 0.0, 1e-5) << s;
    // Body rate: R(t)^T dR/dt = hat(omega).
    const Vec3 omega = t.pose(s - h).so3().inverse().compose(t.pose(s + h).so3()).log() / (2 * h);
    EXPECT_NEAR((k.omega_body - omega).norm(), 0.0, 1e-6) << s;
  }
}

TEST(SplineTrajectory, HoldsOutsideTheDomain) {
  const SplineTrajectory t = wiggly();
  const KinematicState k = t.state(-5.0);
  EXPECT_NEAR((k.T_world_body.translation() - t.pose(0.0).translation()).norm(), 0.0, 1e-12);
  EXPECT_EQ(k.velocity.norm(), 0.0);
  EXPECT_EQ(k.omega_body.norm(), 0.0);
}

}  // namespace
}  // namespace liotrack
