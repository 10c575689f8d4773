#include "liotrack/sim/world.hpp"

namespace liotrack {

std::vector<PosedActor> World::dynamic_at(double t) const {
  std::vector<PosedActor> out;
  for (const auto& a : actors) {
    if (a.parked) continue;
    const ActorState s = a.state(t, scene);
    if (s.active) out.push_back({&a, s});
  }
  return out;
}

std::optional<Hit> World::cast(const Vec3& o, const Vec3& d, double t_max,
                               std::span<const PosedActor> dynamic) const {
  std::optional<Hit> best;
  for (const auto& pa : dynamic) {
    // Cheap rejection by the bounding sphere of the actor.
    const Vec3 c = pa.state.T_world_actor.translation() - o;
    const double r = 0.5 * pa.actor->size.norm();
    const double tc = c.dot(d);
    if (tc + r < 0.0 || tc - r > t_max || (c - tc * d).squaredNorm() > r * r) continue;
    auto h = pa.actor->intersect(pa.state, o, d, t_max);
    if (h) {
      t_max = h->t;
      h->actor = pa.actor->id - 1;
      best = h;
    }
  }
  if (auto s = scene.cast(o, d, t_max)) best = s;
  return best;
}

double World::visible_fraction(const Vec3& origin, const Actor& target, const ActorState& state,
                               std::span<const PosedActor> dynamic) const {
  std::vector<PosedActor> others;
  others.reserve(dynamic.size());
  for (const auto& pa : dynamic) {
    if (pa.actor->id != target.id) others.push_back(pa);
  }
  const Vec3 half = 0.5 * target.size;
  int visible = 0;
  int total = 0;
  for (int i = -1; i < 8; ++i) {
    Vec3 p_actor = Vec3::Zero();
    if (i >= 0) {
      p_actor = Vec3((i & 1) ? 0.3 : -0.3, (i & 2) ? 0.3 : -0.3, (i & 4) ? 0.25 : -0.25)
                    .cwiseProduct(target.size);
    }
    const Vec3 p = state.T_world_actor * p_actor;
    const Vec3 v = p - origin;
    const double dist = v.norm();
    if (dist < 1e-6) continue;
    const Vec3 d = v / dist;
    // Where the ray enters the target's box.
    const SO3 R_aw = state.T_world_actor.so3().inverse();
    const Vec3 ol = R_aw * (origin - state.T_world_actor.translation());
    const auto entry = intersect_box(half, ol, R_aw * d, dist + 1.0);
    const double t_enter = entry ? entry->first : 0.0;
    ++total;
    if (t_enter <= 0.05) {
      ++visible;  // origin at or inside the box
      continue;
    }
    if (!cast(origin, d, t_enter - 0.05, others)) ++visible;
  }
  return total > 0 ? static_cast<double>(visible) / total : 0.0;
}

}  // namespace liotrack
