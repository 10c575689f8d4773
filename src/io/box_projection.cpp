#include "liotrack/io/box_projection.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace liotrack {

namespace {

// Edges between Box3::corners(): bottom face counter-clockwise, then the top face.
constexpr std::array<std::array<int, 2>, 12> kEdges{{
    {0, 1}, {1, 2}, {2, 3}, {3, 0},  // bottom
    {4, 5}, {5, 6}, {6, 7}, {7, 4},  // top
    {0, 4}, {1, 5}, {2, 6}, {3, 7},  // vertical
}};

}  // namespace

std::optional<Box2> project_box(const Box3& box_lidar, const Camera& camera, double near_plane) {
  if (!(near_plane > 0.0)) throw std::invalid_argument("project_box: near_plane must be > 0");
  // Homogeneous pixels h = P [p_cam; 1]; h.z() is the projective depth. The map is affine in
  // the point, so the crossing of an edge with h.z() = near_plane interpolates linearly.
  std::array<Vec3, 8> h;
  const auto corners = box_lidar.corners();
  for (std::size_t i = 0; i < 8; ++i) {
    const Vec3 p_cam = camera.T_cam_lidar * corners[i];
    h[i] = camera.P.leftCols<3>() * p_cam + camera.P.col(3);
  }
  double u_min = std::numeric_limits<double>::infinity();
  double v_min = u_min;
  double u_max = -u_min;
  double v_max = -u_min;
  bool any = false;
  const auto add = [&](const Vec3& q) {
    const double u = q.x() / q.z();
    const double v = q.y() / q.z();
    u_min = std::min(u_min, u);
    u_max = std::max(u_max, u);
    v_min = std::min(v_min, v);
    v_max = std::max(v_max, v);
    any = true;
  };
  for (const Vec3& q : h) {
    if (q.z() >= near_plane) add(q);
  }
  for (const auto& [a, b] : kEdges) {
    const Vec3& ha = h[static_cast<std::size_t>(a)];
    const Vec3& hb = h[static_cast<std::size_t>(b)];
    if ((ha.z() < near_plane) != (hb.z() < near_plane)) {
      const double s = (near_plane - ha.z()) / (hb.z() - ha.z());
      Vec3 q = ha + s * (hb - ha);
      q.z() = near_plane;  // exactly on the plane despite rounding
      add(q);
    }
  }
  if (!any || !std::isfinite(u_min + u_max + v_min + v_max)) return std::nullopt;
  const Box2 clipped = Box2{u_min, v_min, u_max, v_max}.clipped(camera.width, camera.height);
  if (clipped.empty()) return std::nullopt;
  return clipped;
}

}  // namespace liotrack
