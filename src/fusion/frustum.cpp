#include "liotrack/fusion/frustum.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace liotrack {

namespace {

bool finite_box(const Box2& b) {
  return std::isfinite(b.x1) && std::isfinite(b.y1) && std::isfinite(b.x2) && std::isfinite(b.y2);
}

Box2 inflated(const Box2& b, const Camera& camera, const FrustumConfig& c) {
  const double dx = c.inflate_px + c.inflate_ratio * b.width();
  const double dy = c.inflate_px + c.inflate_ratio * b.height();
  Box2 out{b.x1 - dx, b.y1 - dy, b.x2 + dx, b.y2 + dy};
  if (c.clip_to_image) out = out.clipped(camera.width, camera.height);
  return out;
}

// Plane scaled so that its normal has unit length (values become metric distances).
Vec4 normalized_plane(const Vec4& pi) {
  const double n = pi.head<3>().norm();
  return n > 0.0 ? Vec4(pi / n) : pi;
}

bool inside(const std::array<Vec4, 6>& planes, const Vec3& p) {
  for (const Vec4& pi : planes) {
    if (!(pi.x() * p.x() + pi.y() * p.y() + pi.z() * p.z() + pi.w() >= 0.0)) return false;
  }
  return true;
}

}  // namespace

void FrustumConfig::validate() const {
  require(std::isfinite(inflate_px) && inflate_px >= 0.0, "inflate_px", "must be finite and >= 0");
  require(std::isfinite(inflate_ratio) && inflate_ratio >= 0.0 && inflate_ratio <= 1.0,
          "inflate_ratio", "must be in [0, 1]");
  require(std::isfinite(near) && near > 0.0, "near", "must be finite and > 0");
  require(std::isfinite(far) && far > near, "far", "must be finite and > near");
}

Frustum::Frustum() {
  planes_cam_.fill(Vec4(0, 0, 0, -1));
  planes_lidar_.fill(Vec4(0, 0, 0, -1));
}

Frustum::Frustum(const Box2& box, const Camera& camera, const FrustumConfig& config) {
  config.validate();
  if (!finite_box(box)) throw std::invalid_argument("Frustum: non-finite box");
  const Box2 b = inflated(box, camera, config);
  if (b.empty()) throw std::invalid_argument("Frustum: box is empty after inflation and clipping");
  build(b, camera, config.near, config.far);
}

void Frustum::build(const Box2& box, const Camera& camera, double near, double far) {
  box_ = box;
  const Vec4 P0 = camera.P.row(0).transpose();
  const Vec4 P1 = camera.P.row(1).transpose();
  const Vec4 P2 = camera.P.row(2).transpose();
  const double m3 = P2.head<3>().norm();
  if (!(m3 > 0.0) || !camera.P.allFinite()) throw std::invalid_argument("Frustum: degenerate camera matrix P");
  const Vec4 depth = P2 / m3;  // depth . X~ = distance along the optical axis
  // Near first: it rejects the half of a 360-degree sweep behind the camera in one test.
  planes_cam_[0] = depth - Vec4(0, 0, 0, near);
  planes_cam_[1] = normalized_plane(P0 - box.x1 * P2);
  planes_cam_[2] = normalized_plane(box.x2 * P2 - P0);
  planes_cam_[3] = Vec4(0, 0, 0, far) - depth;
  planes_cam_[4] = normalized_plane(P1 - box.y1 * P2);
  planes_cam_[5] = normalized_plane(box.y2 * P2 - P1);
  const Mat4 T = camera.T_cam_lidar.matrix();
  for (std::size_t i = 0; i < 6; ++i) planes_lidar_[i] = T.transpose() * planes_cam_[i];
}

bool Frustum::contains_cam(const Vec3& p_cam) const { return inside(planes_cam_, p_cam); }

bool Frustum::contains_lidar(const Vec3& p_lidar) const { return inside(planes_lidar_, p_lidar); }

FrustumSet::FrustumSet(std::span<const Box2> boxes, const Camera& camera, const FrustumConfig& config) {
  config.validate();
  frustums_.reserve(boxes.size());
  valid_.assign(boxes.size(), 0);
  Box2 u{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
         -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    Frustum f;
    if (finite_box(boxes[i])) {
      const Box2 b = inflated(boxes[i], camera, config);
      if (!b.empty()) {
        f.build(b, camera, config.near, config.far);
        valid_[i] = 1;
        u = {std::min(u.x1, b.x1), std::min(u.y1, b.y1), std::max(u.x2, b.x2), std::max(u.y2, b.y2)};
      }
    }
    frustums_.push_back(f);
  }
  if (u.x2 < u.x1) return;  // no valid box: select() finds nothing
  union_ = u;
  G_ = camera.P * camera.T_cam_lidar.matrix();
  const double m3 = camera.P.row(2).head<3>().norm();
  w_near_ = config.near * m3;
  w_far_ = config.far * m3;
  // About 4 columns per box, at most 256; a box is listed in every column it overlaps.
  const std::size_t ncols = std::clamp<std::size_t>(4 * boxes.size(), 1, 256);
  const double span = std::max(u.width(), 1e-9);
  col_scale_ = static_cast<double>(ncols) / span;
  columns_.assign(ncols, {});
  for (std::size_t i = 0; i < frustums_.size(); ++i) {
    if (!valid_[i]) continue;
    const Box2& b = frustums_[i].box();
    const auto c0 = static_cast<std::size_t>(std::clamp((b.x1 - u.x1) * col_scale_, 0.0, double(ncols - 1)));
    const auto c1 = static_cast<std::size_t>(std::clamp((b.x2 - u.x1) * col_scale_, 0.0, double(ncols - 1)));
    for (std::size_t c = c0; c <= c1; ++c) columns_[c].push_back(static_cast<std::uint32_t>(i));
  }
}

std::vector<std::vector<std::uint32_t>> FrustumSet::select(std::span<const Vec3> points) const {
  std::vector<std::vector<std::uint32_t>> out(frustums_.size());
  if (columns_.empty()) return out;
  const auto g0 = G_.row(0);
  const auto g1 = G_.row(1);
  const auto g2 = G_.row(2);
  const double last_col = static_cast<double>(columns_.size() - 1);
  const std::size_t n = points.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3& p = points[k];
    const double w = g2(0) * p.x() + g2(1) * p.y() + g2(2) * p.z() + g2(3);
    if (!(w >= w_near_ && w <= w_far_)) continue;  // also rejects NaN
    // u >= x1 <=> U - x1 W >= 0 for W > 0: the union's planes, without a division.
    const double U = g0(0) * p.x() + g0(1) * p.y() + g0(2) * p.z() + g0(3);
    if (!(U >= union_.x1 * w && U <= union_.x2 * w)) continue;
    const double V = g1(0) * p.x() + g1(1) * p.y() + g1(2) * p.z() + g1(3);
    if (!(V >= union_.y1 * w && V <= union_.y2 * w) || !p.allFinite()) continue;
    const double px = U / w;
    const double py = V / w;
    const auto col = static_cast<std::size_t>(std::clamp((px - union_.x1) * col_scale_, 0.0, last_col));
    for (const std::uint32_t i : columns_[col]) {
      const Box2& b = frustums_[i].box();
      if (px >= b.x1 && px <= b.x2 && py >= b.y1 && py <= b.y2) out[i].push_back(static_cast<std::uint32_t>(k));
    }
  }
  return out;
}

}  // namespace liotrack
