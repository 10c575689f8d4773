#pragma once
// Euclidean cluster extraction with the semantics of pcl::EuclideanClusterExtraction: the
// clusters are the connected components of the graph that links every two points at most
// `tolerance` apart (3D, or bird's-eye with z dropped); components with fewer than
// min_cluster_size or more than max_cluster_size points are dropped, never split.
//
// Output: clusters as lists of input indices (increasing), largest cluster first; clusters of
// equal size are ordered by their smallest index. Points with a NaN or infinite coordinate
// belong to no cluster. Departure from PCL: a pair exactly `tolerance` apart is linked here
// (|p - q| <= tolerance); PCL's FLANN radius search is strict (<) and works in float.
//
// Adaptive tolerance (range_alpha > 0): point i has tolerance t_i = max(tolerance,
// range_alpha * r_i), r_i = |p_i| in the clustering space (the points must be in the sensor
// frame, origin at the sensor), and points i, j are linked when |p_i - p_j| <= max(t_i, t_j).
// This keeps the sparse far returns of one object together (beam spacing grows with range).
//
// Search (measured in docs/cloud.md, the grid is faster): Grid links the cells of a uniform
// grid of edge tolerance / sqrt(dim), inside which every pair is linked, by testing point pairs
// only between neighbouring cells of different components (union-find); O(n) expected. With
// an adaptive tolerance a cell reaches as far as its largest point tolerance. KdTree grows
// each cluster by radius queries as PCL does (adaptive: one radius query of t_i per point);
// O(n log n). Both give identical clusters.

#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/geometry/types.hpp"

namespace liotrack {

enum class ClusterSpace {
  Xyz,  ///< 3D distances
  Xy,   ///< bird's-eye distances (z dropped)
};
inline constexpr EnumNames<ClusterSpace, 2> kClusterSpaceNames{{
    {ClusterSpace::Xyz, "xyz"},
    {ClusterSpace::Xy, "xy"},
}};

enum class ClusterSearch {
  Grid,    ///< cell union-find (fastest)
  KdTree,  ///< radius-query region growing, as PCL
};
inline constexpr EnumNames<ClusterSearch, 2> kClusterSearchNames{{
    {ClusterSearch::Grid, "grid"},
    {ClusterSearch::KdTree, "kdtree"},
}};

struct ClusteringConfig {
  double tolerance = 0.5;  ///< m, largest gap inside a cluster (PCL's cluster_tolerance)
  std::size_t min_cluster_size = 1;  ///< points; smaller clusters are dropped
  std::size_t max_cluster_size = std::numeric_limits<std::size_t>::max();  ///< points; larger are dropped
  double range_alpha = 0.0;  ///< m/m; > 0 grows a point's tolerance to range_alpha * range
  ClusterSpace space = ClusterSpace::Xyz;
  ClusterSearch search = ClusterSearch::Grid;

  template <class V>
  void fields(V& v) {
    v("tolerance", tolerance, "m, largest gap inside a cluster");
    v("min_cluster_size", min_cluster_size, "points, smaller clusters are dropped");
    v("max_cluster_size", max_cluster_size, "points, larger clusters are dropped");
    v("range_alpha", range_alpha, "m/m, tolerance = max(tolerance, range_alpha * range); 0 = fixed");
    v("space", space, "xyz|xy", kClusterSpaceNames);
    v("search", search, "grid|kdtree", kClusterSearchNames);
  }
  /// Throws ConfigError naming the field: tolerance finite > 0, min_cluster_size >= 1,
  /// max_cluster_size >= min_cluster_size, range_alpha finite >= 0.
  void validate() const;
};

using Cluster = std::vector<std::size_t>;

/// Clusters of 3D points (config.space chooses 3D or bird's-eye distances). Validates config.
[[nodiscard]] std::vector<Cluster> euclidean_clusters(std::span<const Vec3> points,
                                                      const ClusteringConfig& config);

/// Clusters of 2D points (config.space is ignored).
[[nodiscard]] std::vector<Cluster> euclidean_clusters(std::span<const Vec2> points,
                                                      const ClusteringConfig& config);

}  // namespace liotrack
