#pragma once
// An oriented box per cluster: the visible bird's-eye rectangle (L-shape fit by search over
// heading, PCA for small or few-cell clusters; cloud/cluster_geometry.hpp), the height from the
// local ground to the highest point, and the completion of a partly seen object to its class's
// size (the hidden sides lie away from the sensor).
//
// Frames: points, heights and the sensor position are in the detector's working frame (z up,
// origin at the sensor unless stated). Headings are modulo pi, in (-pi/2, pi/2].

#include <cstddef>
#include <span>

#include "liotrack/cloud/cluster_geometry.hpp"
#include "liotrack/core/config.hpp"
#include "liotrack/geometry/box.hpp"

namespace liotrack {

struct BoxFitConfig {
  double bev_cell = 0.1;               ///< m, points are reduced to one per bird's-eye cell before fitting
  std::size_t min_lshape_cells = 6;    ///< bird's-eye cells needed for the L-shape fit; fewer: PCA
  double min_lshape_extent = 1.0;      ///< m, smaller clusters (largest axis-aligned extent) are fitted by PCA
  LShapeConfig lshape;                 ///< heading search step and d0

  template <class V>
  void fields(V& v) {
    v("bev_cell", bev_cell, "m, bird's-eye cell of the point reduction before fitting");
    v("min_lshape_cells", min_lshape_cells, "cells needed for the L-shape fit (else PCA)");
    v("min_lshape_extent", min_lshape_extent, "m, smaller clusters are fitted by PCA");
    v("lshape", lshape, "L-shape fit");
  }
  /// Throws ConfigError naming the field.
  void validate() const;
};

/// What a cluster looks like.
struct ClusterShape {
  OrientedRect rect;          ///< visible bird's-eye rectangle
  double ground_z = 0.0;      ///< m, local ground under the cluster (mean of z - height above ground)
  double bottom_z = 0.0;      ///< m, lowest point
  double top_z = 0.0;         ///< m, highest point
  std::size_t num_points = 0;
  bool lshape = false;        ///< rect from the L-shape fit (else PCA)

  /// Top above the local ground (m).
  [[nodiscard]] double height() const { return top_z - ground_z; }
  /// Lowest point above the local ground (m).
  [[nodiscard]] double clearance() const { return bottom_z - ground_z; }
};

/// Shape of the points of one cluster; heights[i] is point i's height above the local ground
/// (NaN: unknown, then the ground is the lowest point). Throws std::invalid_argument for empty
/// input, non-finite points or sizes that differ.
[[nodiscard]] ClusterShape cluster_shape(std::span<const Vec3> points, std::span<const float> heights,
                                         const BoxFitConfig& config);

/// How a visible rectangle is completed to an object of a class.
struct BoxPrior {
  Vec3 typical_size = Vec3(4.2, 1.7, 1.5);  ///< m, (l, w, h) given to sides seen too short
  double min_length = 3.2;                  ///< m, a visible length below this becomes typical l
  double min_width = 1.4;                   ///< m, a visible width below this becomes typical w
  double max_width = 2.2;                   ///< m, a visible face no longer than this may be the width
};

/// The box of an object of the prior's class seen as `shape` from `sensor_xy`:
///  - orientation: the visible long side is the length, unless it is one thin face (width <
///    0.5 min_width) no longer than max_width that the sensor sees head-on (the ray meets it
///    at more than 45 degrees): the rear or front of a vehicle, so the heading turns by 90 deg;
///  - a side shorter than its minimum takes the typical size, grown away from the sensor;
///  - z from the local ground to the top (at least 0.1 m).
[[nodiscard]] Box3 complete_box(const ClusterShape& shape, const BoxPrior& prior, const Vec2& sensor_xy = Vec2::Zero());

/// The visible box: the rectangle as it is, z from the local ground to the top.
[[nodiscard]] Box3 visible_box(const ClusterShape& shape);

}  // namespace liotrack
