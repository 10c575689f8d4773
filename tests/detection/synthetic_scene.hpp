#pragma once
// A small ray caster for the detection tests: a spinning LiDAR at the origin of its frame
// (64 beams like an HDL-64E, or any elevation table) against a ground height field and
// upright boxes, with Gaussian range noise. Every point carries a semantic label (Ground or
// the box's label), so ground and detection results can be counted exactly.

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include "liotrack/geometry/box.hpp"
#include "liotrack/geometry/point_cloud.hpp"

namespace liotrack::testing {

struct SceneBox {
  Box3 box;
  Semantic semantic = Semantic::Vehicle;
};

struct SyntheticScene {
  std::function<double(double, double)> ground = [](double, double) { return -1.73; };
  std::vector<SceneBox> boxes;
};

struct ScanPattern {
  std::vector<double> elevations;  ///< deg
  int columns = 900;               ///< azimuth steps per revolution
  double max_range = 80.0;         ///< m
  double noise = 0.01;             ///< m, 1-sigma along the ray
};

/// 64 beams from -24.8 to +2.0 deg (the span of an HDL-64E, evenly spaced).
inline ScanPattern hdl64_like(int columns = 900) {
  ScanPattern s;
  for (int k = 0; k < 64; ++k) s.elevations.push_back(-24.8 + 26.8 * k / 63.0);
  s.columns = columns;
  return s;
}

/// Distance along the unit ray o + t d to an upright box, if it is hit for t in (0, t_max).
inline std::optional<double> ray_box(const Vec3& o, const Vec3& d, const Box3& b, double t_max) {
  const double c = std::cos(-b.yaw);
  const double s = std::sin(-b.yaw);
  const Vec3 q = o - b.center;
  const Vec3 ol(c * q.x() - s * q.y(), s * q.x() + c * q.y(), q.z());
  const Vec3 dl(c * d.x() - s * d.y(), s * d.x() + c * d.y(), d.z());
  double t0 = 0.0;
  double t1 = t_max;
  for (int a = 0; a < 3; ++a) {
    const double h = 0.5 * b.size[a];
    if (std::abs(dl[a]) < 1e-12) {
      if (std::abs(ol[a]) > h) return std::nullopt;
      continue;
    }
    double ta = (-h - ol[a]) / dl[a];
    double tb = (h - ol[a]) / dl[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::nullopt;
  }
  return t0 > 1e-6 ? std::optional<double>(t0) : std::nullopt;
}

/// Distance to the ground height field (marched in 0.2 m steps, refined by bisection).
inline std::optional<double> ray_ground(const Vec3& o, const Vec3& d, const std::function<double(double, double)>& g,
                                        double t_max) {
  auto above = [&](double t) {
    const Vec3 p = o + t * d;
    return p.z() - g(p.x(), p.y());
  };
  double prev = 0.0;
  for (double t = 0.2; t <= t_max; t += 0.2) {
    if (above(t) <= 0.0) {
      double lo = prev;
      double hi = t;
      for (int k = 0; k < 30; ++k) {
        const double mid = 0.5 * (lo + hi);
        (above(mid) > 0.0 ? lo : hi) = mid;
      }
      return 0.5 * (lo + hi);
    }
    prev = t;
  }
  return std::nullopt;
}

/// One sweep of the scene; points in the sensor frame, `semantic` filled, `label` = box index + 1
/// (kStaticLabel for the ground).
inline PointCloud cast_sweep(const SyntheticScene& scene, const ScanPattern& scan, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, scan.noise);
  PointCloud cloud;
  const Vec3 o = Vec3::Zero();
  for (const double el_deg : scan.elevations) {
    const double el = el_deg * std::numbers::pi / 180.0;
    for (int c = 0; c < scan.columns; ++c) {
      const double az = 2.0 * std::numbers::pi * c / scan.columns;
      const Vec3 d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      double best = scan.max_range;
      Semantic sem = Semantic::Unknown;
      std::int32_t label = -1;
      for (std::size_t k = 0; k < scene.boxes.size(); ++k) {
        const auto t = ray_box(o, d, scene.boxes[k].box, best);
        if (t && *t < best) {
          best = *t;
          sem = scene.boxes[k].semantic;
          label = static_cast<std::int32_t>(k) + 1;
        }
      }
      if (const auto t = ray_ground(o, d, scene.ground, best); t && *t < best) {
        best = *t;
        sem = Semantic::Ground;
        label = kStaticLabel;
      }
      if (label < 0) continue;
      cloud.points.push_back((best + noise(rng)) * d);
      cloud.semantic.push_back(sem);
      cloud.label.push_back(label);
    }
  }
  return cloud;
}

}  // namespace liotrack::testing
