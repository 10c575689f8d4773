#include "liotrack/geometry/box.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace liotrack {

Box3 Box3::from_pose(const SE3& T_frame_box, const Vec3& size) {
  return {T_frame_box.translation(), size, T_frame_box.so3().yaw()};
}

Box3 Box3::transformed(const SE3& T_other_frame) const {
  // The heading is the azimuth of the rotated box x axis; roll and pitch are dropped.
  const SO3 R_other_box = T_other_frame.so3() * SO3::rot_z(yaw);
  return {T_other_frame * center, size, R_other_box.yaw()};
}

std::array<Vec3, 8> Box3::corners() const {
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  const double hl = 0.5 * size.x();
  const double hw = 0.5 * size.y();
  const double hh = 0.5 * size.z();
  // Counter-clockwise seen from above, starting at the front-left corner.
  constexpr double kSx[4] = {1.0, -1.0, -1.0, 1.0};
  constexpr double kSy[4] = {1.0, 1.0, -1.0, -1.0};
  std::array<Vec3, 8> out;
  for (int i = 0; i < 4; ++i) {
    const double x = kSx[i] * hl;
    const double y = kSy[i] * hw;
    const Vec3 p(center.x() + c * x - s * y, center.y() + s * x + c * y, center.z());
    out[i] = p - Vec3(0.0, 0.0, hh);
    out[i + 4] = p + Vec3(0.0, 0.0, hh);
  }
  return out;
}

bool Box3::contains(const Vec3& p, double margin) const {
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  const Vec3 d = p - center;
  // d in the box frame: R_z(yaw)^T d.
  const double x = c * d.x() + s * d.y();
  const double y = -s * d.x() + c * d.y();
  return std::abs(x) <= 0.5 * size.x() + margin && std::abs(y) <= 0.5 * size.y() + margin &&
         std::abs(d.z()) <= 0.5 * size.z() + margin;
}

Box3 Box3::flipped() const { return {center, size, wrap_angle(yaw + std::numbers::pi)}; }

Box2 Box2::clipped(double image_width, double image_height) const {
  if (!(image_width > 0.0) || !(image_height > 0.0)) {
    throw std::invalid_argument("Box2::clipped: image size must be positive");
  }
  return {std::clamp(x1, 0.0, image_width), std::clamp(y1, 0.0, image_height),
          std::clamp(x2, 0.0, image_width), std::clamp(y2, 0.0, image_height)};
}

}  // namespace liotrack
