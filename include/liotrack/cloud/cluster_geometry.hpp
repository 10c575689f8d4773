#pragma once
// Bird's-eye geometry of a cluster: centroid, PCA box, minimum-area rectangle, L-shape fit.
//
// Every rectangle is an OrientedRect: `heading` is the direction of the long side, defined
// modulo pi (a rectangle is the same after a half turn) and reported in (-pi/2, pi/2], like the
// atan(major.y / major.x) of seed 001, Eq. 2; length >= width. When both sides are equal the
// heading is that of the first axis the method found. All inputs are 2D points (m); use
// bev_points() to take (x, y) of a cluster of 3D points. Empty input throws
// std::invalid_argument; non-finite points throw too (they would make every result garbage).
// A single point (or identical points) gives a zero-size rectangle with heading 0; collinear
// points give width 0.

#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/geometry/types.hpp"

namespace liotrack {

struct OrientedRect {
  Vec2 center = Vec2::Zero();  ///< m, centre of the rectangle (not the centroid of the points)
  double heading = 0.0;        ///< rad, direction of the long side, in (-pi/2, pi/2]
  double length = 0.0;         ///< m, along heading
  double width = 0.0;          ///< m, across heading; width <= length

  [[nodiscard]] double area() const { return length * width; }
  /// The 4 corners counter-clockwise from (+l/2, +w/2) in the rectangle's frame.
  [[nodiscard]] std::array<Vec2, 4> corners() const;
};

/// (x, y) of points[i] for every i in `indices` (all points when indices is empty).
[[nodiscard]] std::vector<Vec2> bev_points(std::span<const Vec3> points, std::span<const std::size_t> indices = {});

/// Mean of the points.
[[nodiscard]] Vec2 centroid(std::span<const Vec2> points);

/// Rectangle along the principal axes (seed 001, Eq. 2): heading from the eigenvector of the
/// largest eigenvalue of the points' covariance, extents = the spread of the projections on the
/// two axes (length along the major axis; if the minor spread is larger, the axes swap).
[[nodiscard]] OrientedRect pca_rect(std::span<const Vec2> points);

/// The rectangle of least area holding every point: rotating calipers over the convex hull's
/// edges (one side of the optimum lies on a hull edge). O(n log n). Ties: the first hull edge.
[[nodiscard]] OrientedRect min_area_rect(std::span<const Vec2> points);

/// L-shape fitting by search over heading (Zhang et al., "Efficient L-Shape Fitting for Vehicle
/// Detection Using Laser Scanners", IV 2017, closeness criterion).
struct LShapeConfig {
  double angle_step = 0.017453292519943295;  ///< rad, search step over [0, pi/2) (1 degree)
  double min_distance = 0.01;                ///< m, d0: floor of a point's distance to an edge

  template <class V>
  void fields(V& v) {
    v("angle_step", angle_step, "rad, heading search step over [0, pi/2)");
    v("min_distance", min_distance, "m, d0 of the closeness criterion");
  }
  /// Throws ConfigError: angle_step in (0, pi/2], min_distance finite > 0.
  void validate() const;
};

/// The rectangle whose two visible sides the points hug best: for each candidate theta the
/// points are projected on e1 = (cos, sin) and e2 = (-sin, cos); per axis the nearer bounding
/// edge (by the L2 norm of all distances) is chosen, and the closeness score sum_i 1 / max(min(
/// d1_i, d2_i), d0) is maximised. The rectangle spans the projections at the best theta.
/// O(n pi / (2 angle_step)).
[[nodiscard]] OrientedRect lshape_fit(std::span<const Vec2> points, const LShapeConfig& config = {});

}  // namespace liotrack
