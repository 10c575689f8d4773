#include "liotrack/detection/box_fitting.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "liotrack/cloud/voxel_key.hpp"

namespace liotrack {

namespace {

// Heading modulo pi in (-pi/2, pi/2] (the convention of cloud/cluster_geometry.hpp).
double heading_mod_pi(double a) {
  double h = std::remainder(a, std::numbers::pi);
  if (h <= -0.5 * std::numbers::pi) h += std::numbers::pi;
  return h;
}

double sign_of(double v) { return v >= 0.0 ? 1.0 : -1.0; }

// One point per occupied bird's-eye cell (the first in input order): the 64 beams of a
// spinning LiDAR stack many points on the same (x, y), which would only slow the heading search.
std::vector<Vec2> reduce_bev(std::span<const Vec3> points, double cell) {
  const double inv = 1.0 / cell;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;
  keyed.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    CellKey k;
    if (!try_cell_key(points[i].x(), points[i].y(), inv, k)) continue;
    const std::uint64_t packed = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.x)) << 32) |
                                 static_cast<std::uint32_t>(k.y);
    keyed.emplace_back(packed, static_cast<std::uint32_t>(i));
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<Vec2> out;
  out.reserve(keyed.size());
  for (std::size_t j = 0; j < keyed.size(); ++j) {
    if (j > 0 && keyed[j].first == keyed[j - 1].first) continue;
    out.push_back(points[keyed[j].second].head<2>());
  }
  return out;
}

}  // namespace

void BoxFitConfig::validate() const {
  require(std::isfinite(bev_cell) && bev_cell > 0.0, "bev_cell", "must be finite and > 0");
  require(min_lshape_cells >= 3, "min_lshape_cells", "must be >= 3");
  require(std::isfinite(min_lshape_extent) && min_lshape_extent >= 0.0, "min_lshape_extent", "must be finite and >= 0");
  lshape.validate();
}

ClusterShape cluster_shape(std::span<const Vec3> points, std::span<const float> heights, const BoxFitConfig& config) {
  if (points.empty()) throw std::invalid_argument("cluster_shape: no points");
  if (heights.size() != points.size()) throw std::invalid_argument("cluster_shape: heights and points differ in size");
  ClusterShape s;
  s.num_points = points.size();
  s.bottom_z = std::numeric_limits<double>::infinity();
  s.top_z = -s.bottom_z;
  double ground_sum = 0.0;
  std::size_t ground_count = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    if (!p.allFinite()) throw std::invalid_argument("cluster_shape: point " + std::to_string(i) + " is not finite");
    s.bottom_z = std::min(s.bottom_z, p.z());
    s.top_z = std::max(s.top_z, p.z());
    if (std::isfinite(heights[i])) {
      ground_sum += p.z() - heights[i];
      ++ground_count;
    }
  }
  s.ground_z = ground_count > 0 ? ground_sum / static_cast<double>(ground_count) : s.bottom_z;

  const std::vector<Vec2> bev = reduce_bev(points, config.bev_cell);
  Vec2 lo = bev.front();
  Vec2 hi = bev.front();
  for (const Vec2& q : bev) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const double extent = (hi - lo).maxCoeff();
  s.lshape = bev.size() >= config.min_lshape_cells && extent >= config.min_lshape_extent;
  s.rect = s.lshape ? lshape_fit(bev, config.lshape) : pca_rect(bev);
  return s;
}

Box3 complete_box(const ClusterShape& shape, const BoxPrior& prior, const Vec2& sensor_xy) {
  const OrientedRect& r = shape.rect;
  Vec2 a1(std::cos(r.heading), std::sin(r.heading));
  Vec2 a2(-a1.y(), a1.x());
  double l_vis = r.length;
  double w_vis = r.width;
  const Vec2 ray = r.center - sensor_xy;
  const double range = ray.norm();
  const Vec2 ray_dir = range > 1e-9 ? Vec2(ray / range) : a1;
  // A thin face seen head-on, short enough to be a width: the rear or front of the object.
  if (w_vis < 0.5 * prior.min_width && l_vis <= prior.max_width &&
      std::abs(a1.dot(ray_dir)) < std::cos(0.25 * std::numbers::pi)) {
    std::swap(l_vis, w_vis);
    const Vec2 turned = a2;
    a2 = -a1;
    a1 = turned;
  }
  const double l = l_vis < prior.min_length ? std::max(prior.typical_size.x(), l_vis) : l_vis;
  const double w = w_vis < prior.min_width ? std::max(prior.typical_size.y(), w_vis) : w_vis;
  // The hidden parts lie beyond the visible ones, seen from the sensor.
  const Vec2 c = r.center + 0.5 * (l - l_vis) * sign_of(a1.dot(ray)) * a1 + 0.5 * (w - w_vis) * sign_of(a2.dot(ray)) * a2;
  const double top = std::max(shape.top_z, shape.ground_z + 0.1);
  Box3 box;
  box.center = Vec3(c.x(), c.y(), 0.5 * (top + shape.ground_z));
  box.size = Vec3(l, w, top - shape.ground_z);
  box.yaw = heading_mod_pi(std::atan2(a1.y(), a1.x()));
  return box;
}

Box3 visible_box(const ClusterShape& shape) {
  const double top = std::max(shape.top_z, shape.ground_z + 0.1);
  Box3 box;
  box.center = Vec3(shape.rect.center.x(), shape.rect.center.y(), 0.5 * (top + shape.ground_z));
  box.size = Vec3(shape.rect.length, shape.rect.width, top - shape.ground_z);
  box.yaw = shape.rect.heading;
  return box;
}

}  // namespace liotrack
