#include "liotrack/tracking/track.hpp"

namespace liotrack {

SE3 Track::pose() const {
  if (const auto* f = eskf()) return f->pose();
  return ab3dmot()->box().pose();
}

Box3 Track::box() const {
  if (const auto* f = eskf()) return Box3::from_pose(f->pose(), size.size());
  return ab3dmot()->box();
}

Vec3 Track::velocity(double frame_period) const {
  if (const auto* f = eskf()) return f->linear_velocity_world();
  return ab3dmot()->velocity(frame_period);
}

}  // namespace liotrack
