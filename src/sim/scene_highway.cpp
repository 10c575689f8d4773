// Highway: a dual carriageway (3 lanes each way, median barrier, guard rails) with gentle
// bends, sparse structure (lamp posts, signs, gantries, noise walls, a few trees and sheds),
// and fast traffic in every lane, overtaking, being overtaken and cutting in.

#include <algorithm>
#include <cmath>
#include <numbers>

#include "builder.hpp"

namespace liotrack::sim_detail {

namespace {
constexpr double kMedian = 1.5;   // m, half width of the median
constexpr double kLaneW = 3.5;    // m
double lane_offset(int k) { return kMedian + 0.5 * kLaneW + kLaneW * k; }  // to the right of the centre line
}  // namespace

void build_highway(Builder& b) {
  const ScenarioConfig& cfg = b.cfg;
  World& w = b.world;
  Rng& sr = b.scene_rng;
  Rng& tr = b.traffic_rng;

  GroundModel ground;
  ground.slope = Vec2(sr.uniform(-0.01, 0.01), sr.uniform(-0.01, 0.01));
  for (int k = 0; k < 2; ++k) {
    ground.waves.push_back({sr.uniform(0.01, 0.02), (2.0 * kPi / sr.uniform(20.0, 60.0)) * dir(sr.uniform(0.0, 2.0 * kPi)),
                            sr.uniform(0.0, 2.0 * kPi)});
  }
  ground.reflectivity = 0.2f;
  w.scene.ground = ground;

  // Centre line: long straights joined by large-radius bends.
  const double ego_start = 700.0;
  const double needed = ego_start + cfg.ego_speed * cfg.duration + 900.0;
  std::vector<Vec2> corners{Vec2(-ego_start, 0.0)};
  double heading = 0.0;
  double total = 0.0;
  while (total < needed) {
    const double len = sr.uniform(350.0, 600.0);
    corners.push_back(corners.back() + len * dir(heading));
    total += len;
    heading += sr.uniform(-0.25, 0.25);
  }
  const Path2D center = rounded_path(corners, 900.0);
  const double L = center.length();

  // Ego in the middle lane; the aggressive option weaves between lanes.
  const bool aggressive = cfg.aggressive;
  const Path2D ego_lane = sub_path(center, ego_start, L).offset([&](double s) {
    return -lane_offset(1) + (aggressive ? 0.5 * kLaneW * (1.0 - std::cos(2.0 * kPi * s / 250.0)) : 0.0);
  });
  SpeedLimits el = ego_limits(cfg);
  const SpeedProfile ego_motion(ego_lane, el, {}, -0.5, cfg.ego_speed);
  w.ego = ego_trajectory(cfg, w.scene, ego_lane, ego_motion, 0.2);
  auto ego_sigma = [&](double t) { return ego_start + ego_motion.distance(t); };  // on the centre line

  // Static structure along the driven stretch.
  const double s_lo = std::max(0.0, ego_start - 250.0);
  const double s_hi = std::min(L, ego_sigma(cfg.duration) + 250.0);
  const double rail = lane_offset(2) + 0.5 * kLaneW + 2.8;
  for (double s = s_lo; s < s_hi; s += 20.0) {
    const Vec2 p = center.position(s + 10.0);
    const double h = center.heading(s + 10.0);
    const Vec2 n = left(dir(h));
    b.grounded_box(p, Vec3(20.2, 0.5, 0.9), h, Semantic::Structure, 0.35f);  // median barrier
    for (const double side : {1.0, -1.0}) {
      const Vec2 q = p + side * rail * n;
      const double z = w.scene.surface_height(q.x(), q.y());
      b.box(Vec3(q.x(), q.y(), z + 0.6), Vec3(20.2, 0.12, 0.32), h, Semantic::Structure, 0.55f);
      for (double k = -8.0; k <= 8.0; k += 4.0) b.pole(q + k * dir(h) + side * 0.1 * n, 0.75, 0.06, 0.4f);
    }
  }
  for (double s = s_lo + sr.uniform(0.0, 50.0); s < s_hi; s += 50.0) {
    const Vec2 p = center.position(s);
    b.pole(p, 10.0, 0.15);
  }
  for (double s = s_lo + sr.uniform(50.0, 200.0); s < s_hi; s += sr.uniform(300.0, 500.0)) {
    const double h = center.heading(s);
    const Vec2 n = left(dir(h));
    for (const double side : {1.0, -1.0}) {
      const Vec2 p = center.position(s) + side * (rail + 3.0) * n;
      b.pole(p - 1.8 * n, 5.5, 0.1);
      b.pole(p + 1.8 * n, 5.5, 0.1);
      const double z = w.scene.surface_height(p.x(), p.y());
      b.box(Vec3(p.x(), p.y(), z + 4.2), Vec3(0.1, 4.2, 2.4), h, Semantic::Pole, 0.9f);
    }
  }
  for (double s = s_lo + sr.uniform(200.0, 600.0); s < s_hi; s += sr.uniform(700.0, 1000.0)) {
    const double h = center.heading(s);
    const Vec2 n = left(dir(h));
    const Vec2 p = center.position(s);
    b.pole(p + (rail + 1.0) * n, 7.2, 0.3);
    b.pole(p - (rail + 1.0) * n, 7.2, 0.3);
    const double z = w.scene.surface_height(p.x(), p.y());
    b.box(Vec3(p.x(), p.y(), z + 6.8), Vec3(0.8, 2.0 * rail + 2.0, 1.0), h, Semantic::Structure, 0.4f);
    b.box(Vec3(p.x(), p.y(), z + 5.6), Vec3(0.1, 8.0, 2.0), h, Semantic::Pole, 0.9f);  // sign panel
  }
  for (double s = s_lo; s < s_hi; s += 300.0) {
    const double h = center.heading(s + 150.0);
    const Vec2 n = left(dir(h));
    for (const double side : {1.0, -1.0}) {
      const double r = sr.uniform(0.0, 1.0);
      if (r < 0.3) {
        for (double q = 0.0; q < 300.0; q += 25.0) {
          const Vec2 c = center.position(s + q + 12.5) + side * (rail + 5.0) * n;
          b.grounded_box(c, Vec3(25.2, 0.25, sr.uniform(3.5, 4.5)), center.heading(s + q + 12.5), Semantic::Structure, 0.3f);
        }
      } else if (r < 0.75) {
        for (double q = 0.0; q < 300.0; q += sr.uniform(15.0, 45.0)) {
          const Vec2 c = center.position(s + q) + side * (rail + sr.uniform(8.0, 35.0)) * n;
          if (sr.chance(0.6)) {
            b.tree(c);
          } else {
            b.bush(c, sr.uniform(0.8, 2.0));
          }
        }
      }
      if (sr.chance(0.2)) {
        const Vec2 c = center.position(s + 150.0) + side * (rail + sr.uniform(40.0, 80.0)) * n;
        b.building(c, sr.uniform(20.0, 50.0), sr.uniform(12.0, 30.0), sr.uniform(5.0, 12.0), h);
      }
    }
  }

  // Traffic: every lane of both carriageways populated along the relevant stretch.
  const double density = std::max(1e-3, cfg.traffic_density);
  const double region_lo = std::max(0.0, ego_start - 600.0);
  const double region_hi = std::min(L - 50.0, ego_sigma(cfg.duration) + 600.0);
  const double v_ego = cfg.ego_speed;
  auto cls_for_lane = [&](int k) {
    const double u = tr.uniform(0.0, 1.0);
    if (k == 2 && u < 0.4) return ObjectClass::Truck;
    return u < 0.8 ? ObjectClass::Car : ObjectClass::Van;
  };
  // Cut-ins: from the fast lane into the ego lane, ahead of the ego.
  for (int c = 0; c < static_cast<int>(std::lround(2.0 * density * cfg.duration / 60.0)); ++c) {
    const double t0 = tr.uniform(0.0, std::max(1.0, cfg.duration - 25.0));
    const double s0 = ego_sigma(t0) - 20.0;
    const double v = v_ego + tr.uniform(2.0, 4.0);
    const double s_change = v * 40.0 / (v - v_ego);  // about 20 m ahead of the ego when it moves over
    const Path2D p = sub_path(center, s0, L).offset([&](double s) {
      return -lane_offset(0) - kLaneW * smoothstep((s - s_change) / 60.0);
    });
    b.actor(ObjectClass::Car, p, SpeedProfile::constant(t0, 0.0, v, t0 + p.length() / v), "cut_in");
  }
  const double lane_speed[3] = {std::max(v_ego + 4.0, 1.2 * cfg.traffic_speed), v_ego,
                               std::max(5.0, std::min(v_ego - 3.0, 0.8 * cfg.traffic_speed))};
  for (int k = 0; k < 3; ++k) {
    const Path2D lane = center.offset([&](double) { return -lane_offset(k); });
    for (double s = region_lo + tr.uniform(0.0, 40.0); s < region_hi; s += tr.uniform(40.0, 130.0) / density) {
      // Each lane flows at its own speed (small spread, so that followers rarely close up).
      double v = lane_speed[k] + tr.uniform(-0.3, 0.3);
      if (k == 1) v = s > ego_start ? v_ego + tr.uniform(0.8, 1.5) : v_ego - tr.uniform(0.8, 1.5);
      v = std::max(v, 5.0);
      if (std::abs(s - ego_start) < 12.0 && k == 1) continue;
      const Path2D p = sub_path(lane, s, lane.length());
      b.actor(cls_for_lane(k), p, SpeedProfile::constant(0.0, 0.0, v, p.length() / v), "same_direction");
    }
  }
  for (int k = 0; k < 3; ++k) {
    const Path2D lane = center.offset([&](double) { return lane_offset(k); }).reversed();
    const double Lr = lane.length();
    for (double s = region_lo + tr.uniform(0.0, 40.0); s < region_hi; s += tr.uniform(40.0, 130.0) / density) {
      const double v = cfg.traffic_speed * (k == 2 ? tr.uniform(0.7, 0.9) : tr.uniform(0.9, 1.25));
      const Path2D p = sub_path(lane, Lr - s, Lr);
      b.actor(cls_for_lane(k), p, SpeedProfile::constant(0.0, 0.0, v, p.length() / v), "oncoming");
    }
  }
  b.finish();
}

}  // namespace liotrack::sim_detail
