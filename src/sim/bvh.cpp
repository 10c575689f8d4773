#include "liotrack/sim/bvh.hpp"

#include <algorithm>

namespace liotrack {

void Bvh::build(const std::vector<Aabb>& boxes) {
  nodes_.clear();
  order_.resize(boxes.size());
  for (std::uint32_t i = 0; i < order_.size(); ++i) order_[i] = i;
  if (boxes.empty()) return;
  nodes_.reserve(2 * boxes.size());
  Node root;
  root.first = 0;
  root.count = static_cast<std::uint32_t>(boxes.size());
  nodes_.push_back(root);
  split(0, boxes, 0);
}

void Bvh::split(std::uint32_t node, const std::vector<Aabb>& boxes, int depth) {
  Node& n = nodes_[node];
  Aabb box;
  Aabb centroids;
  for (std::uint32_t k = 0; k < n.count; ++k) {
    box.extend(boxes[order_[n.first + k]]);
    centroids.extend(boxes[order_[n.first + k]].center());
  }
  n.box = box;
  // The traversal stack holds at most depth + 1 entries per level; 60 levels keep it within 64.
  if (n.count <= 4 || depth >= 60) return;
  const Vec3 extent = centroids.hi - centroids.lo;
  int axis = 0;
  if (extent.y() > extent[axis]) axis = 1;
  if (extent.z() > extent[axis]) axis = 2;
  if (!(extent[axis] > 0.0)) return;  // all centroids coincide: keep a (large) leaf
  const std::uint32_t first = n.first;
  const std::uint32_t count = n.count;
  const std::uint32_t half = count / 2;
  auto begin = order_.begin() + first;
  std::nth_element(begin, begin + half, begin + count, [&](std::uint32_t a, std::uint32_t b) {
    return boxes[a].center()[axis] < boxes[b].center()[axis];
  });
  const auto left = static_cast<std::uint32_t>(nodes_.size());
  Node l;
  l.first = first;
  l.count = half;
  Node r;
  r.first = first + half;
  r.count = count - half;
  nodes_.push_back(l);
  nodes_.push_back(r);
  nodes_[node].first = left;  // `n` may dangle after push_back
  nodes_[node].count = 0;
  split(left, boxes, depth + 1);
  split(left + 1, boxes, depth + 1);
}

}  // namespace liotrack
