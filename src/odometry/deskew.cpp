#include "liotrack/odometry/deskew.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace liotrack {

void DeskewConfig::validate() const {
  require(std::isfinite(scan_period) && scan_period > 0.0 && scan_period < 10.0, "scan_period",
          "must be in (0, 10) s");
  require(std::isfinite(reference_azimuth), "reference_azimuth", "must be finite");
  require(table_size >= 2 && table_size <= 100000, "table_size", "must be in [2, 100000]");
}

std::vector<float> azimuth_times(std::span<const Vec3> points, const DeskewConfig& config) {
  std::vector<float> times(points.size());
  const double sign = config.clockwise ? 1.0 : -1.0;
  const double scale = -sign * config.scan_period / (2.0 * std::numbers::pi);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double a = std::atan2(points[i].y(), points[i].x());
    times[i] = static_cast<float>(scale * wrap_angle(a - config.reference_azimuth));
  }
  return times;
}

namespace {

// The grid t_k = t_min + k (t_max - t_min) / n, k = 0..n, and the index of the first t_k > 0.
struct Grid {
  double t0;
  double step;
  int n;
};

Grid make_grid(double t_min, double t_max, int table_size) {
  if (!(t_max > t_min)) t_max = t_min + 1e-6;
  return {t_min, (t_max - t_min) / table_size, table_size};
}

}  // namespace

SweepMotion SweepMotion::constant_twist(const Vec6& twist, double t_min, double t_max, int table_size) {
  SweepMotion m;
  const Grid g = make_grid(t_min, t_max, table_size);
  m.t0_ = g.t0;
  m.step_ = g.step;
  for (int k = 0; k <= g.n; ++k) m.poses_.push_back(SE3::exp((g.t0 + k * g.step) * twist));
  for (const SE3& T : m.poses_) {
    m.R_.push_back(T.rotation());
    m.t_.push_back(T.translation());
  }
  return m;
}

// Strapdown integration in the body frame at the stamp (b0): R(t) = R_b0_b(t), p and v in b0,
// gravity g_b0 = R_world_b0^T g_world, started at v(0) = R_world_b0^T v_world. Steps use the
// reading at their middle and the rotation at their middle (as the preintegration), and run
// backwards for t < 0 (negative dt; the same formulas hold).
SweepMotion SweepMotion::from_imu(const ImuBuffer& imu, double stamp, const NavState& state,
                                  const Vec3& gravity_world, const SE3& T_body_lidar, double t_min,
                                  double t_max, int table_size) {
  SweepMotion m;
  if (imu.empty()) return m;
  const Grid g = make_grid(t_min, t_max, table_size);
  m.t0_ = g.t0;
  m.step_ = g.step;
  std::vector<SE3> body(g.n + 1);
  const Mat3 RwT = state.T_world_body.rotation().transpose();
  const Vec3 g_b0 = RwT * gravity_world;
  const Vec3 v0 = RwT * state.v_world;
  const auto run = [&](int first, int last, int dir) {
    SO3 R;
    Vec3 p = Vec3::Zero();
    Vec3 v = v0;
    double t = 0.0;
    for (int k = first; k != last + dir; k += dir) {
      const double tk = g.t0 + k * g.step;
      const double dt = tk - t;
      if (dt != 0.0) {
        const ImuSample s = imu.at(stamp + 0.5 * (t + tk));
        const Vec3 w = s.gyro - state.bias.gyro;
        const Vec3 a = s.acc - state.bias.acc;
        const SO3 Rm = R * SO3::exp(0.5 * dt * w);
        const Vec3 acc = Rm * a + g_b0;
        p += v * dt + 0.5 * acc * dt * dt;
        v += acc * dt;
        R = R * SO3::exp(dt * w);
        t = tk;
      }
      body[k] = SE3(R, p);
    }
  };
  // First grid index with t_k >= 0 (or n + 1 when the whole sweep is before the stamp).
  int k0 = static_cast<int>(std::ceil(-g.t0 / g.step - 1e-9));
  k0 = std::clamp(k0, 0, g.n + 1);
  if (k0 <= g.n) run(k0, g.n, +1);
  if (k0 >= 1) run(k0 - 1, 0, -1);
  const SE3 T_lidar_body = T_body_lidar.inverse();
  for (const SE3& Tb : body) m.poses_.push_back(T_lidar_body * Tb * T_body_lidar);
  for (const SE3& T : m.poses_) {
    m.R_.push_back(T.rotation());
    m.t_.push_back(T.translation());
  }
  return m;
}

SE3 SweepMotion::at(double t) const {
  if (poses_.empty()) return {};
  const double f = std::clamp((t - t0_) / step_, 0.0, static_cast<double>(poses_.size() - 1));
  const auto i = std::min(static_cast<std::size_t>(f), poses_.size() - 2);
  return poses_[i].interpolate_decoupled(poses_[i + 1], f - static_cast<double>(i));
}

void SweepMotion::apply(std::span<Vec3> points, std::span<const float> times) const {
  if (poses_.empty()) return;
  const double last = static_cast<double>(poses_.size() - 1);
  const double inv_step = 1.0 / step_;
  for (std::size_t j = 0; j < points.size(); ++j) {
    const double f = std::clamp((static_cast<double>(times[j]) - t0_) * inv_step, 0.0, last);
    const auto i = std::min(static_cast<std::size_t>(f), poses_.size() - 2);
    const double s = f - static_cast<double>(i);
    // First-order blend of neighbouring grid poses (their rotations differ by ~1 mrad).
    const Mat3 R = (1.0 - s) * R_[i] + s * R_[i + 1];
    const Vec3 t = (1.0 - s) * t_[i] + s * t_[i + 1];
    points[j] = R * points[j] + t;
  }
}

}  // namespace liotrack
