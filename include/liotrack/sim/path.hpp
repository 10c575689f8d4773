#pragma once
// Planar paths and speed profiles: what every simulated road user (and the ego) follows.
//
// Path2D is a polyline parameterised by arc length s (m). SpeedProfile is s(t) for a path: a
// forward-backward pass over the path's curvature with acceleration limits and stops
// (constant acceleration between grid nodes, so s(t) is C1 and speed is continuous).

#include <span>
#include <vector>

#include "liotrack/geometry/types.hpp"

namespace liotrack {

class Path2D {
 public:
  Path2D() = default;
  /// Throws std::invalid_argument for fewer than 2 points or non-finite points; consecutive
  /// duplicate points are dropped.
  explicit Path2D(const std::vector<Vec2>& points);

  [[nodiscard]] double length() const { return s_.empty() ? 0.0 : s_.back(); }
  [[nodiscard]] bool empty() const { return points_.size() < 2; }
  /// Position at arc length s, clamped to [0, length()].
  [[nodiscard]] Vec2 position(double s) const;
  /// Heading (rad) of the segment at s.
  [[nodiscard]] double heading(double s) const;
  /// Signed curvature (1/m) estimated over +-window metres around s.
  [[nodiscard]] double curvature(double s, double window = 2.0) const;
  /// The path shifted sideways by offset(s) (m, positive to the left), resampled every `step` m.
  template <class F>
  [[nodiscard]] Path2D offset(F&& offset_at, double step = 0.5) const {
    std::vector<Vec2> out;
    for (double s = 0.0;; s += step) {
      const double ss = s > length() ? length() : s;
      const double h = heading(ss);
      out.push_back(position(ss) + offset_at(ss) * Vec2(-std::sin(h), std::cos(h)));
      if (ss >= length()) break;
    }
    return Path2D(out);
  }
  /// The same path driven the other way.
  [[nodiscard]] Path2D reversed() const;
  [[nodiscard]] const std::vector<Vec2>& points() const { return points_; }

 private:
  [[nodiscard]] std::size_t segment(double s) const;
  std::vector<Vec2> points_;
  std::vector<double> s_;
};

/// Where a road user stops and for how long.
struct Stop {
  double s = 0.0;         ///< m along the path
  double duration = 0.0;  ///< s standing still
};

struct SpeedLimits {
  double cruise = 10.0;   ///< m/s
  double accel = 1.5;     ///< m/s^2
  double brake = 2.0;     ///< m/s^2
  double lateral = 2.0;   ///< m/s^2, caps the speed in curves at sqrt(lateral / |curvature|)
};

class SpeedProfile {
 public:
  SpeedProfile() = default;
  /// Plans s(t) along `path` starting at time t0 with speed v0 (m/s).
  SpeedProfile(const Path2D& path, const SpeedLimits& limits, std::span<const Stop> stops,
               double t0, double v0 = 0.0);
  /// Constant speed from s0 at time t0 (may be negative for motion along -s).
  static SpeedProfile constant(double t0, double s0, double speed, double t1);

  /// Arc length at t (held at the ends before t0 / after the end of the table).
  [[nodiscard]] double distance(double t) const;
  [[nodiscard]] double speed(double t) const;
  [[nodiscard]] double t_begin() const { return t_.empty() ? 0.0 : t_.front(); }
  [[nodiscard]] double t_end() const { return t_.empty() ? 0.0 : t_.back(); }

 private:
  [[nodiscard]] std::size_t interval(double t) const;
  // Nodes: time, distance, speed; constant acceleration between nodes.
  std::vector<double> t_;
  std::vector<double> s_;
  std::vector<double> v_;
};

}  // namespace liotrack
