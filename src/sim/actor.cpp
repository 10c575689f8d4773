#include "liotrack/sim/actor.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace liotrack {

ActorState Actor::state(double t, const Scene& scene) const {
  ActorState st;
  if (path.empty()) return st;
  const double s = motion.distance(t);
  st.active = t >= std::max(t_spawn, motion.t_begin()) && t <= std::min(t_despawn, motion.t_end());
  const Vec2 p = path.position(s);
  const double yaw = path.heading(s);
  st.speed = motion.speed(t);
  double z = scene.surface_height(p.x(), p.y()) + z_above_surface;
  double vz = 0.0;
  if (heave.amplitude != 0.0) {
    const double om = 2.0 * std::numbers::pi / heave.period;
    z += heave.amplitude * std::sin(om * t + heave.phase);
    vz = heave.amplitude * om * std::cos(om * t + heave.phase);
  }
  st.T_world_actor = SE3::from_xyz_yaw(Vec3(p.x(), p.y(), z), yaw);
  st.velocity = Vec3(st.speed * std::cos(yaw), st.speed * std::sin(yaw), vz);
  return st;
}

std::optional<Hit> Actor::intersect(const ActorState& s, const Vec3& o, const Vec3& d, double t_max) const {
  const SO3 R_actor_world = s.T_world_actor.so3().inverse();
  const Vec3 ol = R_actor_world * (o - s.T_world_actor.translation());
  const Vec3 dl = R_actor_world * d;
  std::optional<Hit> best;
  for (const auto& part : parts) {
    const auto h = intersect_box(part.half_size, ol - part.center, dl, t_max);
    if (h && h->first < t_max) {
      t_max = h->first;
      Hit hit;
      hit.t = h->first;
      hit.normal = s.T_world_actor.so3() * h->second;
      hit.semantic = semantic;
      hit.reflectivity = reflectivity;
      hit.label = id;
      best = hit;
    }
  }
  return best;
}

std::vector<ActorPart> default_parts(ObjectClass cls, const Vec3& size) {
  const double l = size.x();
  const double w = size.y();
  const double h = size.z();
  if (cls == ObjectClass::Car || cls == ObjectClass::Van) {
    // Lower body 60 % of the height over the full footprint, cabin set back and narrower.
    const double hb = (cls == ObjectClass::Car ? 0.55 : 0.7) * h;
    const double lc = (cls == ObjectClass::Car ? 0.55 : 0.8) * l;
    const double xc = (cls == ObjectClass::Car ? -0.08 : -0.05) * l;
    return {ActorPart{Vec3(0.0, 0.0, -h / 2 + 0.15 * h + (hb - 0.15 * h) / 2), Vec3(l / 2, w / 2, (hb - 0.15 * h) / 2)},
            ActorPart{Vec3(xc, 0.0, -h / 2 + hb + (h - hb) / 2), Vec3(lc / 2, 0.45 * w, (h - hb) / 2)},
            // Wheels region as a slightly narrower slab, so that the bottom is not open.
            ActorPart{Vec3(0.0, 0.0, -h / 2 + 0.075 * h), Vec3(0.4 * l, 0.47 * w, 0.075 * h)}};
  }
  if (cls == ObjectClass::Boat) {
    // Hull over the full footprint, cabin on the aft half.
    const double hh = 0.55 * h;
    return {ActorPart{Vec3(0.0, 0.0, -h / 2 + hh / 2), Vec3(l / 2, w / 2, hh / 2)},
            ActorPart{Vec3(-0.15 * l, 0.0, -h / 2 + hh + (h - hh) / 2), Vec3(0.25 * l, 0.35 * w, (h - hh) / 2)}};
  }
  if (cls == ObjectClass::Cyclist) {
    // Bicycle (thin, long) and rider (upper part).
    return {ActorPart{Vec3(0.0, 0.0, -h / 2 + 0.3 * h), Vec3(l / 2, 0.15, 0.3 * h)},
            ActorPart{Vec3(-0.05 * l, 0.0, -h / 2 + 0.6 * h + 0.2 * h), Vec3(0.2 * l, w / 2, 0.2 * h)}};
  }
  return {ActorPart{Vec3::Zero(), size / 2}};
}

}  // namespace liotrack
