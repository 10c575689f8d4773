#pragma once
// Bounding volume hierarchy over axis-aligned boxes: the acceleration structure of the ray
// caster. Built once over the static scene (median split of the centroids along the widest
// axis, up to 4 primitives a leaf); closest() visits the leaves a ray can reach, nearest
// child first, and lets the caller's leaf test shrink the search interval.

#include <cstdint>
#include <limits>
#include <vector>

#include "liotrack/geometry/types.hpp"

namespace liotrack {

struct Aabb {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());

  void extend(const Aabb& b) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  void extend(const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  [[nodiscard]] Vec3 center() const { return 0.5 * (lo + hi); }
  /// Slab test: entry distance of the ray o + t d (inv_d = 1 / d) within [0, t_max], or a
  /// negative value when it misses.
  [[nodiscard]] double entry(const Vec3& o, const Vec3& inv_d, double t_max) const {
    double t0 = 0.0;
    double t1 = t_max;
    for (int a = 0; a < 3; ++a) {
      double ta = (lo[a] - o[a]) * inv_d[a];
      double tb = (hi[a] - o[a]) * inv_d[a];
      if (ta > tb) std::swap(ta, tb);
      // NaN (0 * inf when the origin lies on a slab plane) must not shrink the interval.
      if (ta > t0) t0 = ta;
      if (tb < t1) t1 = tb;
      if (t0 > t1) return -1.0;
    }
    return t0;
  }
};

class Bvh {
 public:
  void build(const std::vector<Aabb>& boxes);
  [[nodiscard]] std::size_t num_nodes() const { return nodes_.size(); }
  [[nodiscard]] bool empty() const { return nodes_.empty(); }

  /// Calls leaf(index, t_max) for every primitive whose box the ray may reach before t_max;
  /// the callback lowers t_max (by reference) when it finds a closer hit.
  template <class F>
  void closest(const Vec3& o, const Vec3& d, double& t_max, F&& leaf) const {
    if (nodes_.empty()) return;
    const Vec3 inv_d = d.cwiseInverse();
    std::uint32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[stack[--top]];
      if (n.box.entry(o, inv_d, t_max) < 0.0) continue;
      if (n.count > 0) {
        for (std::uint32_t k = 0; k < n.count; ++k) leaf(order_[n.first + k], t_max);
        continue;
      }
      const std::uint32_t a = n.first;      // left child
      const std::uint32_t b = n.first + 1;  // right child
      const double ta = nodes_[a].box.entry(o, inv_d, t_max);
      const double tb = nodes_[b].box.entry(o, inv_d, t_max);
      // Push the farther child first so that the nearer one is visited first.
      if (ta >= 0.0 && tb >= 0.0) {
        stack[top++] = ta <= tb ? b : a;
        stack[top++] = ta <= tb ? a : b;
      } else if (ta >= 0.0) {
        stack[top++] = a;
      } else if (tb >= 0.0) {
        stack[top++] = b;
      }
    }
  }

 private:
  struct Node {
    Aabb box;
    std::uint32_t first = 0;  ///< leaf: first index into order_; inner: left child (right = +1)
    std::uint32_t count = 0;  ///< primitives in a leaf, 0 for an inner node
  };
  void split(std::uint32_t node, const std::vector<Aabb>& boxes, int depth);
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> order_;
};

}  // namespace liotrack
