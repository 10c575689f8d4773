#include "liotrack/sim/path.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace liotrack {

Path2D::Path2D(const std::vector<Vec2>& points) {
  for (const auto& p : points) {
    if (!p.allFinite()) throw std::invalid_argument("Path2D: non-finite point");
    if (!points_.empty() && (p - points_.back()).norm() < 1e-9) continue;
    s_.push_back(points_.empty() ? 0.0 : s_.back() + (p - points_.back()).norm());
    points_.push_back(p);
  }
  if (points_.size() < 2) throw std::invalid_argument("Path2D: fewer than 2 distinct points");
}

std::size_t Path2D::segment(double s) const {
  const auto it = std::upper_bound(s_.begin(), s_.end(), s);
  const auto i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(1, it - s_.begin()));
  return std::min(i, points_.size() - 1) - 1;
}

Vec2 Path2D::position(double s) const {
  s = std::clamp(s, 0.0, length());
  const std::size_t i = segment(s);
  const double len = s_[i + 1] - s_[i];
  const double a = len > 0.0 ? (s - s_[i]) / len : 0.0;
  return (1.0 - a) * points_[i] + a * points_[i + 1];
}

double Path2D::heading(double s) const {
  const std::size_t i = segment(std::clamp(s, 0.0, length()));
  const Vec2 d = points_[i + 1] - points_[i];
  return std::atan2(d.y(), d.x());
}

double Path2D::curvature(double s, double window) const {
  const double a = std::max(0.0, s - window);
  const double b = std::min(length(), s + window);
  if (b - a < 1e-6) return 0.0;
  double dh = heading(b) - heading(a);
  dh = std::atan2(std::sin(dh), std::cos(dh));
  return dh / (b - a);
}

Path2D Path2D::reversed() const {
  std::vector<Vec2> r(points_.rbegin(), points_.rend());
  return Path2D(r);
}

SpeedProfile::SpeedProfile(const Path2D& path, const SpeedLimits& limits, std::span<const Stop> stops,
                           double t0, double v0) {
  // Forward-backward pass on a 0.5 m grid (the classical time-optimal profile under
  // acceleration and curvature limits).
  const double L = path.length();
  const double ds = 0.5;
  const auto n = static_cast<std::size_t>(std::ceil(L / ds)) + 1;
  std::vector<double> s(n);
  std::vector<double> vmax(n);
  std::vector<double> dwell(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    s[k] = std::min(L, static_cast<double>(k) * ds);
    const double kappa = std::abs(path.curvature(s[k]));
    vmax[k] = kappa > 1e-6 ? std::min(limits.cruise, std::sqrt(limits.lateral / kappa)) : limits.cruise;
  }
  for (const auto& st : stops) {
    const auto k = static_cast<std::size_t>(std::clamp(std::round(st.s / ds), 0.0, static_cast<double>(n - 1)));
    vmax[k] = 0.0;
    dwell[k] += st.duration;
  }
  std::vector<double> v(n);
  v[0] = std::min(v0, vmax[0]);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double h = s[k + 1] - s[k];
    v[k + 1] = std::min(vmax[k + 1], std::sqrt(v[k] * v[k] + 2.0 * limits.accel * h));
  }
  for (std::size_t k = n - 1; k > 0; --k) {
    const double h = s[k] - s[k - 1];
    v[k - 1] = std::min(v[k - 1], std::sqrt(v[k] * v[k] + 2.0 * limits.brake * h));
  }
  double t = t0;
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) {
      const double h = s[k] - s[k - 1];
      if (h <= 0.0) continue;
      const double vs = v[k - 1] + v[k];
      t += vs > 1e-9 ? 2.0 * h / vs : 0.0;
      t_.push_back(t);
      s_.push_back(s[k]);
      v_.push_back(v[k]);
    } else {
      t_.push_back(t);
      s_.push_back(s[k]);
      v_.push_back(v[k]);
    }
    if (dwell[k] > 0.0) {
      t += dwell[k];
      t_.push_back(t);
      s_.push_back(s[k]);
      v_.push_back(v[k]);
    }
  }
}

SpeedProfile SpeedProfile::constant(double t0, double s0, double speed, double t1) {
  SpeedProfile p;
  p.t_ = {t0, std::max(t1, t0 + 1e-3)};
  p.s_ = {s0, s0 + speed * (p.t_[1] - t0)};
  p.v_ = {speed, speed};
  return p;
}

std::size_t SpeedProfile::interval(double t) const {
  const auto it = std::upper_bound(t_.begin(), t_.end(), t);
  const auto i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(1, it - t_.begin()));
  return std::min(i, t_.size() - 1) - 1;
}

double SpeedProfile::distance(double t) const {
  if (t_.empty()) return 0.0;
  if (t <= t_.front()) return s_.front();
  if (t >= t_.back()) return s_.back();
  const std::size_t i = interval(t);
  const double h = t_[i + 1] - t_[i];
  const double tau = t - t_[i];
  if (h <= 0.0) return s_[i];
  // Constant acceleration between the nodes: a = (v1 - v0) / h.
  const double a = (v_[i + 1] - v_[i]) / h;
  return s_[i] + v_[i] * tau + 0.5 * a * tau * tau;
}

double SpeedProfile::speed(double t) const {
  if (t_.empty()) return 0.0;
  if (t <= t_.front()) return v_.front();
  if (t >= t_.back()) return v_.back();
  const std::size_t i = interval(t);
  const double h = t_[i + 1] - t_[i];
  if (h <= 0.0) return v_[i];
  return v_[i] + (v_[i + 1] - v_[i]) * (t - t_[i]) / h;
}

}  // namespace liotrack
