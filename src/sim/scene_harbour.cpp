// Harbour: a quay wall with piers, bollards, warehouses and cranes on land, a breakwater,
// moored (static) boats along the quay and the piers, moving boats and buoys, a water
// surface that returns almost nothing, and the ego vessel rolling, pitching and heaving.

#include <algorithm>
#include <cmath>
#include <numbers>

#include "builder.hpp"

namespace liotrack::sim_detail {

namespace {
constexpr double kQuayTop = 1.5;  // m above the water
}  // namespace

void build_harbour(Builder& b) {
  const ScenarioConfig& cfg = b.cfg;
  World& w = b.world;
  Rng& sr = b.scene_rng;
  Rng& tr = b.traffic_rng;
  w.scene.water = WaterModel{0.0, 0.02f};

  const double x_lo = -300.0;
  const double x_hi = std::max(500.0, cfg.ego_speed * cfg.duration + 300.0);
  // Ego vessel: along the pier heads with gentle S-bends (sharper when aggressive).
  const double y_ego = -38.0;
  const double bend = cfg.aggressive ? 15.0 : 8.0;
  std::vector<Vec2> corners;
  for (double x = -60.0; x < x_hi; x += cfg.aggressive ? 40.0 : 80.0) {
    corners.emplace_back(x, y_ego + (corners.size() % 2 == 0 ? 0.0 : bend));
  }
  const Path2D ego_path = rounded_path(corners, cfg.aggressive ? 12.0 : 40.0);
  SpeedLimits el = ego_limits(cfg);
  const SpeedProfile ego_motion(ego_path, el, {}, -0.5, cfg.ego_speed);
  w.ego = ego_trajectory(cfg, w.scene, ego_path, ego_motion, 0.2);
  auto ego_xy = [&](double t) { return ego_path.position(ego_motion.distance(t)); };

  // Land behind the quay (y > 0): its top is ground, its face the quay wall.
  b.box(Vec3(0.5 * (x_lo + x_hi), 100.0, 0.5 * (kQuayTop - 6.0)), Vec3(x_hi - x_lo, 200.0, kQuayTop + 6.0), 0.0,
        Semantic::Structure, 0.3f, Semantic::Ground);
  // Breakwater closing the basin.
  const double y_break = -sr.uniform(170.0, 220.0);
  b.box(Vec3(0.5 * (x_lo + x_hi), y_break, -0.5), Vec3(x_hi - x_lo, 10.0, 7.0), 0.0, Semantic::Structure, 0.35f);

  // Piers and their moored boats.
  std::vector<std::pair<double, double>> piers;  // x, length
  for (double x = x_lo + sr.uniform(30.0, 60.0); x < x_hi - 30.0; x += sr.uniform(70.0, 120.0)) {
    const double len = sr.uniform(15.0, 25.0);
    const double wid = sr.uniform(4.0, 8.0);
    b.box(Vec3(x, -0.5 * len, 0.5 * (1.2 - 4.0)), Vec3(wid, len, 5.2), 0.0, Semantic::Structure, 0.35f);
    for (double y = -len + 1.0; y < 0.0; y += 10.0) {
      for (const double side : {-1.0, 1.0}) {
        Primitive bollard;
        bollard.kind = PrimitiveKind::Cylinder;
        bollard.center = Vec3(x + side * (0.5 * wid - 0.4), y, 1.2 + 0.3);
        bollard.half_size = Vec3(0.18, 0.18, 0.3);
        bollard.semantic = Semantic::Structure;
        bollard.reflectivity = 0.4f;
        w.scene.primitives.push_back(bollard);
      }
    }
    piers.emplace_back(x, len);
    for (const double side : {-1.0, 1.0}) {
      for (double y = -4.0; y > -len + 3.0;) {
        const Vec3 size = b.random_size(ObjectClass::Boat);
        if (y - size.x() < -len) break;
        if (tr.chance(0.7)) {
          Actor a = b.make_parked(ObjectClass::Boat, Vec2(x + side * (0.5 * wid + 0.5 * size.y() + 0.5), y - 0.5 * size.x()),
                                  side > 0 ? -0.5 * kPi : 0.5 * kPi, size);
          a.z_above_surface = 0.5 * size.z() - 0.4;
          b.add(std::move(a));
        }
        y -= size.x() + tr.uniform(1.0, 4.0);
      }
    }
  }
  // Boats moored along the quay between the piers.
  for (double x = x_lo + 10.0; x < x_hi - 10.0;) {
    const Vec3 size = b.random_size(ObjectClass::Boat);
    const bool clear = std::none_of(piers.begin(), piers.end(), [&](const auto& p) {
      return std::abs(p.first - (x + 0.5 * size.x())) < 0.5 * size.x() + 10.0;
    });
    if (clear && tr.chance(0.55)) {
      Actor a = b.make_parked(ObjectClass::Boat, Vec2(x + 0.5 * size.x(), -0.5 * size.y() - 0.6), tr.chance(0.5) ? 0.0 : kPi, size);
      a.z_above_surface = 0.5 * size.z() - 0.4;
      b.add(std::move(a));
    }
    x += size.x() + tr.uniform(2.0, 8.0);
  }
  // Quay furniture, warehouses and cranes.
  for (double x = x_lo + 5.0; x < x_hi; x += 12.0) {
    Primitive bollard;
    bollard.kind = PrimitiveKind::Cylinder;
    bollard.center = Vec3(x, 0.6, kQuayTop + 0.35);
    bollard.half_size = Vec3(0.2, 0.2, 0.35);
    bollard.semantic = Semantic::Structure;
    bollard.reflectivity = 0.4f;
    w.scene.primitives.push_back(bollard);
  }
  for (double x = x_lo + 10.0; x < x_hi; x += 30.0) {
    Primitive p;
    p.kind = PrimitiveKind::Cylinder;
    p.center = Vec3(x, 6.0, kQuayTop + 4.5);
    p.half_size = Vec3(0.15, 0.15, 4.5);
    p.semantic = Semantic::Pole;
    p.reflectivity = 0.5f;
    w.scene.primitives.push_back(p);
  }
  for (double x = x_lo + sr.uniform(0.0, 20.0); x < x_hi; x += sr.uniform(10.0, 30.0)) {
    const double along = sr.uniform(20.0, 60.0);
    const double depth = sr.uniform(15.0, 30.0);
    const double height = sr.uniform(6.0, 14.0);
    b.box(Vec3(x + 0.5 * along, sr.uniform(15.0, 35.0) + 0.5 * depth, kQuayTop + 0.5 * height - 0.5),
          Vec3(along, depth, height + 1.0), 0.0, Semantic::Building, static_cast<float>(sr.uniform(0.25, 0.5)));
    x += along;
  }
  for (int k = 0; k < 2; ++k) {
    const double x = sr.uniform(0.0, x_hi - 100.0);
    b.box(Vec3(x, 4.0, kQuayTop + 15.0), Vec3(2.0, 2.0, 30.0), 0.0, Semantic::Structure, 0.5f);
    b.box(Vec3(x, -8.0, kQuayTop + 29.0), Vec3(1.5, 32.0, 1.5), 0.0, Semantic::Structure, 0.5f);
  }

  // Moving boats in lanes across the basin, both directions, and one leaving a pier.
  const double density = cfg.traffic_density;
  const int n_boats = static_cast<int>(std::lround(5.0 * density * cfg.duration / 60.0));
  for (int k = 0; k < n_boats; ++k) {
    const double t_meet = tr.uniform(5.0, std::max(6.0, cfg.duration - 5.0));
    const double v = tr.uniform(2.0, 6.0);
    const double y = y_ego - tr.uniform(15.0, 70.0);
    const double sgn = k % 2 == 0 ? 1.0 : -1.0;
    const double x_meet = ego_xy(t_meet).x() + tr.uniform(-20.0, 20.0);
    const Vec2 a(x_meet - sgn * v * (t_meet + 5.0), y);
    const Vec2 e(x_meet + sgn * v * (cfg.duration - t_meet + 5.0), y);
    Actor boat = b.make_actor(ObjectClass::Boat, Path2D({a, e}), SpeedProfile::constant(-5.0, 0.0, v, cfg.duration + 5.0), "boat");
    boat.z_above_surface = 0.5 * boat.size.z() - 0.4;
    boat.heave = Sinusoid{tr.uniform(0.05, 0.15), tr.uniform(3.0, 6.0), tr.uniform(0.0, 2.0 * kPi)};
    b.add(std::move(boat));
  }
  if (!piers.empty() && n_boats > 0) {
    const auto& pier = piers[static_cast<std::size_t>(tr.integer(0, static_cast<int>(piers.size()) - 1))];
    const double x = pier.first + 14.0;
    const Path2D p = rounded_path({Vec2(x, -5.0), Vec2(x, y_ego - 30.0), Vec2(x + 400.0, y_ego - 30.0)}, 15.0);
    SpeedLimits bl;
    bl.cruise = 4.0;
    bl.accel = 0.5;
    bl.brake = 0.5;
    bl.lateral = 0.8;
    Actor boat = b.make_actor(ObjectClass::Boat, p, SpeedProfile(p, bl, {}, tr.uniform(0.0, 20.0), 0.0), "leaving");
    boat.z_above_surface = 0.5 * boat.size.z() - 0.4;
    boat.heave = Sinusoid{0.08, 4.0, tr.uniform(0.0, 2.0 * kPi)};
    b.add(std::move(boat));
  }
  // Buoys bobbing on their moorings near the ego's track.
  for (int k = 0; k < 2; ++k) {
    const Vec2 c = ego_xy(tr.uniform(5.0, cfg.duration)) + Vec2(tr.uniform(-10.0, 10.0), tr.chance(0.5) ? -12.0 : 14.0);
    std::vector<Vec2> circle;
    for (int q = 0; q <= 24; ++q) circle.push_back(c + 0.4 * dir(2.0 * kPi * q / 24.0));
    Actor buoy = b.make_actor(ObjectClass::Buoy, Path2D(circle), SpeedProfile::constant(-1.0, 0.0, 0.02, cfg.duration + 5.0), "buoy");
    buoy.z_above_surface = 0.4;
    buoy.reflectivity = 0.6f;
    buoy.heave = Sinusoid{0.1, 3.0, tr.uniform(0.0, 2.0 * kPi)};
    b.add(std::move(buoy));
  }
  // Boats leaving their berths for the harbour mouth: from rest between two piers (y = -10),
  // southwards within 35 deg of due south, across the ego's course 15-50 m ahead of the ego
  // (so that the forward camera sees them pass at 15-50 m), to the breakwater. A start behind
  // a pier moves the crossing point or turns the course (first clear choice). Drawn last, so
  // that the actors above do not change.
  const int n_cross = static_cast<int>(std::lround(6.0 * density * cfg.duration / 60.0));
  for (int k = 0; k < n_cross; ++k) {
    const double t_cross = cfg.duration * (k + 0.5) / n_cross + tr.uniform(-2.0, 2.0);
    const double ahead0 = tr.uniform(15.0, 50.0);
    const double a0 = tr.uniform(-35.0, 35.0) * kPi / 180.0;
    SpeedLimits bl;
    bl.cruise = tr.uniform(2.5, 5.0);
    bl.accel = 0.6;
    bl.brake = 0.5;
    bl.lateral = 0.8;
    const double heave_amplitude = tr.uniform(0.05, 0.15);
    const double heave_period = tr.uniform(3.0, 6.0);
    const double heave_phase = tr.uniform(0.0, 2.0 * kPi);
    for (const double shift : {0.0, 8.0, -8.0, 16.0, -16.0}) {
      const double ahead = std::clamp(ahead0 + shift, 15.0, 50.0);
      bool placed = false;
      for (const double a : {a0, -a0, 0.0}) {
        const Vec2 x_c = ego_path.position(ego_motion.distance(t_cross) + ahead);
        const Vec2 u(std::sin(a), -std::cos(a));
        const double before = (-10.0 - x_c.y()) / std::cos(a);
        const double after = (x_c.y() - (y_break + 15.0)) / std::cos(a);
        const Vec2 start = x_c - before * u;
        const bool blocked = std::any_of(piers.begin(), piers.end(), [&](const auto& p) {
          for (double s = 0.0; s <= before; s += 1.0) {
            const Vec2 q = start + s * u;
            if (q.y() > -p.second - 3.0 && std::abs(q.x() - p.first) < 14.0) return true;
          }
          return false;
        });
        if (blocked) continue;
        const Path2D path({start, x_c + after * u});
        const double t_reach = time_at(SpeedProfile(path, bl, {}, 0.0, 0.0), before);
        Actor boat =
            b.make_actor(ObjectClass::Boat, path, SpeedProfile(path, bl, {}, t_cross - t_reach, 0.0), "crossing");
        boat.z_above_surface = 0.5 * boat.size.z() - 0.4;
        boat.heave = Sinusoid{heave_amplitude, heave_period, heave_phase};
        placed = b.add(std::move(boat));
        break;
      }
      if (placed) break;
    }
  }
  b.finish();
}

}  // namespace liotrack::sim_detail
