#include "liotrack/cloud/kdtree.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace liotrack {

namespace {

// Keeps the k best neighbours sorted (k is small in practice: insertion beats a heap).
void insert_bounded(std::vector<Neighbor>& out, std::size_t k, const Neighbor& n) {
  if (out.size() == k) {
    if (!nearer_first(n, out.back())) return;
    out.pop_back();
  }
  out.insert(std::upper_bound(out.begin(), out.end(), n, nearer_first), n);
}

}  // namespace

template <int Dim>
KdTree<Dim>::KdTree(std::span<const Point> points, std::size_t max_leaf_size) {
  build(points, max_leaf_size);
}

template <int Dim>
KdTree<Dim> KdTree<Dim>::from_xy(std::span<const Vec3> points, std::size_t max_leaf_size)
  requires(Dim == 2)
{
  std::vector<Point> xy(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) xy[i] = points[i].template head<2>();
  KdTree tree;
  tree.build(xy, max_leaf_size);
  return tree;
}

template <int Dim>
void KdTree<Dim>::build(std::span<const Point> points, std::size_t max_leaf_size) {
  if (max_leaf_size == 0) throw std::invalid_argument("KdTree: max_leaf_size must be > 0");
  if (points.size() >= std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument("KdTree: too many points");
  }
  // Points and their input indices move together during the build (no indirection, so the
  // median selections stream through memory).
  std::vector<Entry> entries;
  entries.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].allFinite()) entries.push_back(Entry{points[i], i});
  }
  if (entries.empty()) return;
  nodes_.reserve(2 * (entries.size() / max_leaf_size + 1));
  build_node(entries, 0, static_cast<std::uint32_t>(entries.size()), max_leaf_size);
  points_.resize(entries.size());
  index_.resize(entries.size());
  for (std::size_t j = 0; j < entries.size(); ++j) {
    points_[j] = entries[j].point;
    index_[j] = entries[j].index;
  }
}

template <int Dim>
std::uint32_t KdTree<Dim>::build_node(std::vector<Entry>& entries, std::uint32_t begin, std::uint32_t end,
                                      std::size_t max_leaf_size) {
  const auto id = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back(Node{0.0, begin, end, 0, -1});
  if (end - begin <= max_leaf_size) return id;

  Point lo = entries[begin].point;
  Point hi = lo;
  for (std::uint32_t i = begin + 1; i < end; ++i) {
    lo = lo.cwiseMin(entries[i].point);
    hi = hi.cwiseMax(entries[i].point);
  }
  int axis = 0;
  (hi - lo).maxCoeff(&axis);

  // Median split on the axis of largest extent.
  const std::uint32_t mid = begin + (end - begin) / 2;
  std::nth_element(entries.begin() + begin, entries.begin() + mid, entries.begin() + end,
                   [axis](const Entry& a, const Entry& b) { return a.point[axis] < b.point[axis]; });
  nodes_[id].axis = axis;
  nodes_[id].split = entries[mid].point[axis];
  build_node(entries, begin, mid, max_leaf_size);
  const std::uint32_t right = build_node(entries, mid, end, max_leaf_size);
  nodes_[id].right = right;
  return id;
}

template <int Dim>
std::vector<Neighbor> KdTree<Dim>::knn(const Point& query, std::size_t k) const {
  std::vector<Neighbor> out;
  knn(query, k, out);
  return out;
}

template <int Dim>
void KdTree<Dim>::knn(const Point& query, std::size_t k, std::vector<Neighbor>& out) const {
  out.clear();
  if (k == 0 || points_.empty() || !query.allFinite()) return;
  out.reserve(std::min(k, points_.size()) + 1);
  knn_node(0, query, k, out);
}

template <int Dim>
void KdTree<Dim>::knn_node(std::uint32_t id, const Point& q, std::size_t k, std::vector<Neighbor>& out) const {
  const Node& node = nodes_[id];
  if (node.axis < 0) {
    for (std::uint32_t i = node.begin; i < node.end; ++i) {
      insert_bounded(out, k, Neighbor{index_[i], (points_[i] - q).squaredNorm()});
    }
    return;
  }
  const double diff = q[node.axis] - node.split;
  const std::uint32_t near = diff < 0.0 ? id + 1 : node.right;
  const std::uint32_t far = diff < 0.0 ? node.right : id + 1;
  knn_node(near, q, k, out);
  // Points beyond the plane are at least |diff| away; <= keeps equal-distance ties exact.
  if (out.size() < k || diff * diff <= out.back().squared_distance) knn_node(far, q, k, out);
}

template <int Dim>
std::vector<Neighbor> KdTree<Dim>::radius(const Point& query, double r) const {
  std::vector<Neighbor> out;
  radius(query, r, out, true);
  return out;
}

template <int Dim>
void KdTree<Dim>::radius(const Point& query, double r, std::vector<Neighbor>& out, bool sorted) const {
  if (!(r >= 0.0)) throw std::invalid_argument("KdTree::radius: radius must be >= 0");
  out.clear();
  if (points_.empty() || !query.allFinite()) return;
  radius_node(0, query, r * r, out);
  if (sorted) std::sort(out.begin(), out.end(), nearer_first);
}

template <int Dim>
void KdTree<Dim>::radius_node(std::uint32_t id, const Point& q, double r2, std::vector<Neighbor>& out) const {
  const Node& node = nodes_[id];
  if (node.axis < 0) {
    for (std::uint32_t i = node.begin; i < node.end; ++i) {
      const double d2 = (points_[i] - q).squaredNorm();
      if (d2 <= r2) out.push_back(Neighbor{index_[i], d2});
    }
    return;
  }
  const double diff = q[node.axis] - node.split;
  const std::uint32_t near = diff < 0.0 ? id + 1 : node.right;
  const std::uint32_t far = diff < 0.0 ? node.right : id + 1;
  radius_node(near, q, r2, out);
  if (diff * diff <= r2) radius_node(far, q, r2, out);
}

template class KdTree<2>;
template class KdTree<3>;

}  // namespace liotrack
