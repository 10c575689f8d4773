#pragma once
// A static kd-tree over 2D or 3D points: k-nearest and radius queries.
//
// The tree copies the points (in tree order, for locality), so the input may go away. Splits
// are at the median of the axis of largest extent; leaves hold at most max_leaf_size points.
// Build O(n log n), a query O(log n + output) on well-spread data.
//
// Results are exact and deterministic: neighbours are ordered by (squared distance, input
// index), so duplicates come out in input order and equal the brute-force answer exactly.
// A radius query is inclusive (|p - q| <= r). Input points with a NaN or infinite coordinate
// are left out of the tree (never returned); a non-finite query returns no neighbours.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "liotrack/geometry/types.hpp"

namespace liotrack {

/// One neighbour: the index into the array the tree was built from and |p - q|^2 (m^2).
struct Neighbor {
  std::size_t index = 0;
  double squared_distance = 0.0;

  friend bool operator==(const Neighbor&, const Neighbor&) = default;
};

/// The order of sorted query results: nearer first, the lower input index on equal distances
/// (so that ties are deterministic).
inline bool nearer_first(const Neighbor& a, const Neighbor& b) {
  return a.squared_distance < b.squared_distance ||
         (a.squared_distance == b.squared_distance && a.index < b.index);
}

template <int Dim>
class KdTree {
 public:
  static_assert(Dim == 2 || Dim == 3, "KdTree is instantiated for 2D and 3D");
  using Point = Eigen::Matrix<double, Dim, 1>;

  /// Throws std::invalid_argument when max_leaf_size is 0.
  explicit KdTree(std::span<const Point> points, std::size_t max_leaf_size = 12);

  /// Bird's-eye tree over (x, y) of 3D points (z dropped); indices refer to `points`.
  static KdTree from_xy(std::span<const Vec3> points, std::size_t max_leaf_size = 12)
    requires(Dim == 2);

  /// Points in the tree (finite input points).
  [[nodiscard]] std::size_t size() const { return points_.size(); }
  [[nodiscard]] bool empty() const { return points_.empty(); }

  /// The min(k, size()) nearest points, nearest first (ties: lower index first).
  [[nodiscard]] std::vector<Neighbor> knn(const Point& query, std::size_t k) const;
  /// Same, into `out` (cleared first; reuse it to avoid allocations).
  void knn(const Point& query, std::size_t k, std::vector<Neighbor>& out) const;

  /// Every point with |p - q| <= radius, nearest first (ties: lower index first). Throws
  /// std::invalid_argument for a negative or NaN radius.
  [[nodiscard]] std::vector<Neighbor> radius(const Point& query, double radius) const;
  /// Same, into `out` (cleared first); with sorted = false the order is the tree's (faster).
  void radius(const Point& query, double radius, std::vector<Neighbor>& out, bool sorted = true) const;

 private:
  struct Node {
    double split = 0.0;       // coordinate of the splitting plane
    std::uint32_t begin = 0;  // points_[begin, end) below this node
    std::uint32_t end = 0;
    std::uint32_t right = 0;  // index of the right child (the left child is this + 1)
    std::int32_t axis = -1;   // -1 for a leaf
  };

  struct Entry {
    Point point;
    std::size_t index;
  };

  KdTree() = default;
  void build(std::span<const Point> points, std::size_t max_leaf_size);
  std::uint32_t build_node(std::vector<Entry>& entries, std::uint32_t begin, std::uint32_t end,
                           std::size_t max_leaf_size);
  void knn_node(std::uint32_t node, const Point& q, std::size_t k, std::vector<Neighbor>& out) const;
  void radius_node(std::uint32_t node, const Point& q, double r2, std::vector<Neighbor>& out) const;

  std::vector<Node> nodes_;
  std::vector<Point> points_;        // tree order
  std::vector<std::size_t> index_;   // tree order -> input index
};

using KdTree2 = KdTree<2>;
using KdTree3 = KdTree<3>;

extern template class KdTree<2>;
extern template class KdTree<3>;

}  // namespace liotrack
