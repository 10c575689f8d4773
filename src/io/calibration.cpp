#include "liotrack/io/calibration.hpp"

namespace liotrack {

std::optional<Vec2> Camera::project(const Vec3& p_cam) const {
  const Eigen::Vector3d uvw = P.leftCols<3>() * p_cam + P.col(3);
  if (!(uvw.z() > 1e-6)) return std::nullopt;
  return Vec2(uvw.x() / uvw.z(), uvw.y() / uvw.z());
}

Vec3 Camera::optical_center() const {
  // P = [M | p4]; the centre C satisfies M C + p4 = 0.
  return -P.leftCols<3>().partialPivLu().solve(P.col(3));
}

}  // namespace liotrack
