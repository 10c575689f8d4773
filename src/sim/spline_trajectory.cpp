#include "liotrack/sim/spline_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace liotrack {

SplineTrajectory::SplineTrajectory(double t_first, double dt, std::vector<Sample> control_points)
    : t_first_(t_first), dt_(dt), control_(std::move(control_points)) {
  if (control_.size() < 4) throw std::invalid_argument("SplineTrajectory: fewer than 4 control points");
  if (!(dt_ > 0.0) || !std::isfinite(dt_) || !std::isfinite(t_first_)) {
    throw std::invalid_argument("SplineTrajectory: dt must be positive and finite");
  }
  for (const auto& c : control_) {
    if (!c.allFinite()) throw std::invalid_argument("SplineTrajectory: non-finite control point");
  }
}

void SplineTrajectory::add_wave(Channel channel, const Sinusoid& wave) {
  if (!(wave.period > 0.0)) throw std::invalid_argument("SplineTrajectory: wave period must be positive");
  waves_[static_cast<std::size_t>(channel)].push_back(wave);
}

double SplineTrajectory::t_end() const {
  return t_first_ + static_cast<double>(control_.size() - 2) * dt_;
}

void SplineTrajectory::evaluate(double t, Sample& value, Sample& d1, Sample& d2) const {
  value.setZero();
  d1.setZero();
  d2.setZero();
  const double tc = std::clamp(t, t_begin(), t_end());
  const bool held = tc != t;
  // Segment i uses control points i..i+3 and covers [t_first + (i+1) dt, t_first + (i+2) dt).
  const auto n_seg = static_cast<double>(control_.size() - 3);
  const double x = (tc - t_first_) / dt_ - 1.0;
  const double seg = std::clamp(std::floor(x), 0.0, n_seg - 1.0);
  const double u = x - seg;
  const auto i = static_cast<std::size_t>(seg);
  // Uniform cubic B-spline basis and its derivatives in u.
  const double u2 = u * u;
  const double u3 = u2 * u;
  const double b[4] = {(1 - u) * (1 - u) * (1 - u) / 6.0, (3 * u3 - 6 * u2 + 4) / 6.0,
                       (-3 * u3 + 3 * u2 + 3 * u + 1) / 6.0, u3 / 6.0};
  const double db[4] = {-(1 - u) * (1 - u) / 2.0, (3 * u2 - 4 * u) / 2.0,
                        (-3 * u2 + 2 * u + 1) / 2.0, u2 / 2.0};
  const double ddb[4] = {1 - u, 3 * u - 2, -3 * u + 1, u};
  for (std::size_t k = 0; k < 4; ++k) {
    value += b[k] * control_[i + k];
    if (!held) {
      d1 += (db[k] / dt_) * control_[i + k];
      d2 += (ddb[k] / (dt_ * dt_)) * control_[i + k];
    }
  }
  // Waves run on the unclamped time (a vessel keeps rolling) but are held with the rest.
  for (std::size_t c = 0; c < 6; ++c) {
    for (const auto& w : waves_[c]) {
      const double om = 2.0 * std::numbers::pi / w.period;
      const double arg = om * tc + w.phase;
      value[static_cast<Eigen::Index>(c)] += w.amplitude * std::sin(arg);
      if (!held) {
        d1[static_cast<Eigen::Index>(c)] += w.amplitude * om * std::cos(arg);
        d2[static_cast<Eigen::Index>(c)] -= w.amplitude * om * om * std::sin(arg);
      }
    }
  }
}

Vec3 SplineTrajectory::omega_from_euler_rates(const Vec3& rpy, const Vec3& rpy_rate) {
  // R = Rz(y) Ry(p) Rx(r): omega_body = e_x r' + Rx^T e_y p' + Rx^T Ry^T e_z y'.
  const double sr = std::sin(rpy.x());
  const double cr = std::cos(rpy.x());
  const double sp = std::sin(rpy.y());
  const double cp = std::cos(rpy.y());
  return {rpy_rate.x() - sp * rpy_rate.z(),  //
          cr * rpy_rate.y() + sr * cp * rpy_rate.z(),
          -sr * rpy_rate.y() + cr * cp * rpy_rate.z()};
}

KinematicState SplineTrajectory::state(double t) const {
  Sample v;
  Sample d1;
  Sample d2;
  evaluate(t, v, d1, d2);
  KinematicState s;
  s.rpy = v.tail<3>();
  s.rpy_rate = d1.tail<3>();
  s.T_world_body = SE3(SO3::from_rpy(s.rpy.x(), s.rpy.y(), s.rpy.z()), v.head<3>());
  s.velocity = d1.head<3>();
  s.acceleration = d2.head<3>();
  s.omega_body = omega_from_euler_rates(s.rpy, s.rpy_rate);
  return s;
}

SE3 SplineTrajectory::pose(double t) const {
  Sample v;
  Sample d1;
  Sample d2;
  evaluate(t, v, d1, d2);
  return {SO3::from_rpy(v[3], v[4], v[5]), v.head<3>()};
}

}  // namespace liotrack
