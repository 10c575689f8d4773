// Urban streets (and the intersection scenario): a street grid with random block lengths
// and road widths, buildings set back from the road, walls, hedges, trees, poles, signs,
// parked cars, and traffic with distinct motion profiles around the ego's route.

#include <algorithm>
#include <cmath>
#include <numbers>

#include "builder.hpp"

namespace liotrack::sim_detail {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kLane = 1.6;        // m, lane centre from the road centre line (right-hand traffic)
constexpr double kTurnRadius = 10.0; // m, centre-line radius at corners
constexpr double kCycle = 3.1;       // m, cyclists from the centre line

struct Grid {
  std::vector<double> xs;  ///< x of the streets running along y
  std::vector<double> ys;  ///< y of the streets running along x
  std::vector<double> wx;  ///< width of street x = xs[i]
  std::vector<double> wy;  ///< width of street y = ys[j]
  [[nodiscard]] Vec2 node(int i, int j) const { return {xs[static_cast<std::size_t>(i)], ys[static_cast<std::size_t>(j)]}; }
};

/// A node of the route: where the ego passes an intersection.
struct RouteNode {
  Vec2 p;
  Vec2 u_in;           ///< heading of the ego arriving
  Vec2 u_out;          ///< heading of the ego leaving
  double width_in;     ///< m, the street the ego arrives on
  double width_cross;  ///< m, the crossing street
  double s_ego = 0.0;  ///< arc length of the node on the ego path
  double t_ego = 0.0;  ///< s, ego passes the node
};

Grid make_grid(Builder& b, int n) {
  Rng& r = b.scene_rng;
  const auto& c = b.cfg;
  Grid g;
  g.xs.assign(static_cast<std::size_t>(n), 0.0);
  g.ys.assign(static_cast<std::size_t>(n), 0.0);
  const int mid = n / 2;
  for (auto* v : {&g.xs, &g.ys}) {
    for (int i = mid + 1; i < n; ++i) (*v)[static_cast<std::size_t>(i)] = (*v)[static_cast<std::size_t>(i - 1)] + r.uniform(c.block_length_min, c.block_length_max);
    for (int i = mid - 1; i >= 0; --i) (*v)[static_cast<std::size_t>(i)] = (*v)[static_cast<std::size_t>(i + 1)] - r.uniform(c.block_length_min, c.block_length_max);
  }
  for (int i = 0; i < n; ++i) {
    g.wx.push_back(r.uniform(c.road_width_min, c.road_width_max));
    g.wy.push_back(r.uniform(c.road_width_min, c.road_width_max));
  }
  return g;
}

void furnish_segment(Builder& b, const Vec2& a, const Vec2& e, double width, double wa, double wb,
                     bool near_route) {
  Rng& r = b.scene_rng;
  const auto& cfg = b.cfg;
  const double L = (e - a).norm();
  const Vec2 u = (e - a) / L;
  const Vec2 n = left(u);
  const double yaw = std::atan2(u.y(), u.x());
  const double edge = 0.5 * width;
  const double s_begin = 0.5 * wa + 3.0;
  const double s_end = L - 0.5 * wb - 3.0;
  for (const double side : {1.0, -1.0}) {
    const double setback = r.uniform(cfg.building_setback_min, cfg.building_setback_max);
    // Buildings with gaps; the large gaps get a wall, a hedge or stay open.
    for (double s = s_begin + r.uniform(0.0, 5.0); s < s_end - 8.0;) {
      const double along = std::min(r.uniform(12.0, 35.0), s_end - s);
      if (along < 8.0) break;
      const double depth = r.uniform(10.0, 22.0);
      const double height = r.uniform(6.0, 22.0);
      b.building(a + (s + 0.5 * along) * u + side * (edge + setback + 0.5 * depth) * n, along, depth, height, yaw);
      if (near_route && setback > 6.5) {
        for (int k = r.integer(0, 2); k > 0; --k) {
          b.bush(a + (s + r.uniform(0.0, along)) * u + side * (edge + r.uniform(4.0, setback - 1.5)) * n,
                 r.uniform(0.5, 1.2));
        }
      }
      s += along;
      if (r.chance(0.6)) {
        s += r.uniform(0.5, 4.0);
      } else {
        const double gap = std::min(r.uniform(8.0, 25.0), std::max(0.0, s_end - s));
        const double kind = r.uniform(0.0, 1.0);
        const Vec2 mid = a + (s + 0.5 * gap) * u + side * (edge + setback - 0.5) * n;
        if (gap > 1.0 && kind < 0.5) {
          b.grounded_box(mid, Vec3(gap, 0.3, r.uniform(1.2, 2.5)), yaw, Semantic::Structure,
                         static_cast<float>(r.uniform(0.25, 0.45)));
        } else if (gap > 1.0 && kind < 0.8 && near_route) {
          for (double q = 0.5; q < gap; q += 1.6) {
            b.bush(a + (s + q) * u + side * (edge + setback - 0.8) * n, 0.9);
          }
        }
        s += gap;
      }
    }
    if (!near_route) continue;
    // Sidewalk: lamp poles, street trees, signs at the block ends.
    std::vector<double> lamps;
    for (double s = s_begin + r.uniform(2.0, 15.0); s < s_end; s += r.uniform(25.0, 35.0)) {
      b.pole(a + s * u + side * (edge + 0.6) * n, r.uniform(6.0, 8.0), 0.12);
      lamps.push_back(s);
    }
    if (r.chance(0.5)) {
      for (double s = s_begin + r.uniform(3.0, 8.0); s < s_end; s += r.uniform(8.0, 14.0)) {
        const bool clash = std::any_of(lamps.begin(), lamps.end(), [&](double l) { return std::abs(l - s) < 2.5; });
        if (!clash) b.tree(a + s * u + side * (edge + 2.6) * n);
      }
    }
    if (r.chance(0.6)) b.sign(a + (s_begin + 1.0) * u + side * (edge + 0.6) * n, yaw);
    if (r.chance(0.6)) b.sign(a + (s_end - 1.0) * u + side * (edge + 0.6) * n, yaw + kPi);
    // Parked cars along the kerb of wide streets.
    if (width >= 10.5 && r.chance(0.85)) {
      for (double s = s_begin + 8.0; s < s_end - 8.0;) {
        if (!r.chance(0.7)) {
          s += r.uniform(5.0, 7.0);  // an empty slot
          continue;
        }
        const ObjectClass cls = r.chance(0.85) ? ObjectClass::Car : ObjectClass::Van;
        const Vec3 size = b.random_size(cls);
        const Vec2 xy = a + (s + 0.5 * size.x()) * u + side * (edge - 0.5 * size.y() + 0.35) * n;  // half on the kerb
        const double heading = (side < 0 ? yaw : yaw + kPi) + r.uniform(-0.05, 0.05);
        b.parked(cls, xy, heading, size);
        s += size.x() + r.uniform(0.8, 2.0);
      }
    }
  }
}

/// Corners of a route through the grid: start point, then the nodes.
std::vector<Vec2> route_corners(Builder& b, const Grid& g, int n, double length, bool intersection,
                                std::vector<std::pair<int, int>>& nodes, double& start_x) {
  Rng& r = b.scene_rng;
  const int mid = n / 2;
  const double start_gap = intersection ? 0.5 * g.wx[static_cast<std::size_t>(mid)] + 2.5 + 4.5 : r.uniform(30.0, 50.0);
  start_x = g.xs[static_cast<std::size_t>(mid)] - start_gap;
  std::vector<Vec2> corners{Vec2(start_x, g.ys[static_cast<std::size_t>(mid)])};
  int i = mid;
  int j = mid;
  int d = 0;  // 0 +x, 1 +y, 2 -x, 3 -y
  const int di[4] = {1, 0, -1, 0};
  const int dj[4] = {0, 1, 0, -1};
  double total = start_gap;
  nodes.emplace_back(i, j);
  corners.push_back(g.node(i, j));
  for (int step = 0; total < length && step < 200; ++step) {
    // Straight, left or right; stay inside the grid.
    std::vector<int> options;
    const double u = r.uniform(0.0, 1.0);
    const int first = (intersection && step < 2) ? d : (u < 0.5 ? d : (u < 0.75 ? (d + 1) % 4 : (d + 3) % 4));
    options = {first, d, (d + 1) % 4, (d + 3) % 4};
    bool moved = false;
    for (const int o : options) {
      const int ni = i + di[o];
      const int nj = j + dj[o];
      if (ni < 1 || nj < 1 || ni > n - 2 || nj > n - 2) continue;
      total += (g.node(ni, nj) - g.node(i, j)).norm();
      i = ni;
      j = nj;
      d = o;
      moved = true;
      break;
    }
    if (!moved) break;
    nodes.emplace_back(i, j);
    corners.push_back(g.node(i, j));
  }
  return corners;
}

}  // namespace

void build_urban(Builder& b, bool intersection) {
  const ScenarioConfig& cfg = b.cfg;
  World& w = b.world;
  Rng& sr = b.scene_rng;
  Rng& tr = b.traffic_rng;

  GroundModel ground;
  ground.slope = Vec2(sr.uniform(-0.02, 0.02), sr.uniform(-0.015, 0.015));
  for (int k = 0; k < 3; ++k) {
    const double wavelength = sr.uniform(6.0, 30.0);
    const double heading = sr.uniform(0.0, 2.0 * kPi);
    ground.waves.push_back({sr.uniform(0.015, 0.04), (2.0 * kPi / wavelength) * dir(heading), sr.uniform(0.0, 2.0 * kPi)});
  }
  ground.reflectivity = 0.22f;
  w.scene.ground = ground;

  const int n = 13;
  const Grid g = make_grid(b, n);
  std::vector<std::pair<int, int>> nodes;
  double start_x = 0.0;
  const double length = cfg.ego_speed * cfg.duration * 1.1 + 200.0;
  const std::vector<Vec2> corners = route_corners(b, g, n, length, intersection, nodes, start_x);
  const Path2D center = rounded_path(corners, kTurnRadius);
  const Path2D ego_path = center.offset([](double) { return -kLane; });
  const Path2D oncoming_path = center.offset([](double) { return kLane; }).reversed();

  // Route nodes with the widths of their streets.
  std::vector<RouteNode> route;
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    RouteNode rn;
    rn.p = g.node(nodes[k].first, nodes[k].second);
    const Vec2 prev = k == 0 ? corners.front() : g.node(nodes[k - 1].first, nodes[k - 1].second);
    rn.u_in = (rn.p - prev).normalized();
    rn.u_out = k + 1 < nodes.size() ? (g.node(nodes[k + 1].first, nodes[k + 1].second) - rn.p).normalized() : rn.u_in;
    const bool along_x = std::abs(rn.u_in.x()) > 0.5;
    rn.width_in = along_x ? g.wy[static_cast<std::size_t>(nodes[k].second)] : g.wx[static_cast<std::size_t>(nodes[k].first)];
    rn.width_cross = along_x ? g.wx[static_cast<std::size_t>(nodes[k].first)] : g.wy[static_cast<std::size_t>(nodes[k].second)];
    rn.s_ego = closest_s(ego_path, rn.p);
    route.push_back(rn);
  }

  // Ego: stops at some junctions (stop-and-go); at the intersection it waits first.
  std::vector<Stop> stops;
  if (intersection) {
    stops.push_back({0.0, cfg.ego_stop_duration + 0.5});
  }
  for (std::size_t k = intersection ? 1 : 0; k < route.size(); ++k) {
    if (sr.chance(0.35)) stops.push_back({route[k].s_ego - 0.5 * route[k].width_cross - 5.0, sr.uniform(2.0, 6.0)});
  }
  const SpeedProfile ego_motion(ego_path, ego_limits(cfg), stops, -0.5, intersection ? 0.0 : cfg.ego_speed);
  w.ego = ego_trajectory(cfg, w.scene, ego_path, ego_motion, 0.2);
  for (auto& rn : route) rn.t_ego = time_at(ego_motion, rn.s_ego);
  auto ego_s = [&](double t) { return ego_motion.distance(t); };

  // Static scene around the route.
  std::vector<Vec2> samples;
  for (double s = 0.0; s <= center.length(); s += 10.0) samples.push_back(center.position(s));
  auto near = [&](const Vec2& p, double r) {
    return std::any_of(samples.begin(), samples.end(), [&](const Vec2& q) { return (q - p).norm() < r; });
  };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i + 1 < n) {  // street y = ys[j] from x_i to x_{i+1}
        const Vec2 a = g.node(i, j);
        const Vec2 e = g.node(i + 1, j);
        if (near(0.5 * (a + e), 170.0)) {
          furnish_segment(b, a, e, g.wy[static_cast<std::size_t>(j)], g.wx[static_cast<std::size_t>(i)],
                          g.wx[static_cast<std::size_t>(i + 1)], near(0.5 * (a + e), 110.0));
        }
      }
      if (j + 1 < n) {
        const Vec2 a = g.node(i, j);
        const Vec2 e = g.node(i, j + 1);
        if (near(0.5 * (a + e), 170.0)) {
          furnish_segment(b, a, e, g.wx[static_cast<std::size_t>(i)], g.wy[static_cast<std::size_t>(j)],
                          g.wy[static_cast<std::size_t>(j + 1)], near(0.5 * (a + e), 110.0));
        }
      }
      // Traffic lights at two corners of the junctions on the route.
      if (near(g.node(i, j), 30.0)) {
        const Vec2 c = g.node(i, j);
        const Vec2 off(0.5 * g.wx[static_cast<std::size_t>(i)] + 0.8, 0.5 * g.wy[static_cast<std::size_t>(j)] + 0.8);
        for (const double sgn : {1.0, -1.0}) {
          const Vec2 p = c + sgn * off;
          b.pole(p, 3.2, 0.08);
          b.box(Vec3(p.x(), p.y(), w.scene.surface_height(p.x(), p.y()) + 3.6), Vec3(0.3, 0.3, 0.9), 0.0,
                Semantic::Pole, 0.4f);
        }
      }
    }
  }

  // --- Traffic -----------------------------------------------------------------------------
  const double density = cfg.traffic_density;
  const double scale = density * cfg.duration / 60.0;
  auto count = [&](double base) { return static_cast<int>(std::lround(base * scale)); };
  const double t_first_traffic = intersection ? std::max(0.0, cfg.ego_stop_duration - 6.0) : 0.0;
  auto vehicle_class = [&] {
    const double u = tr.uniform(0.0, 1.0);
    return u < 0.7 ? ObjectClass::Car : (u < 0.88 ? ObjectClass::Van : ObjectClass::Truck);
  };
  SpeedLimits car_limits;
  car_limits.cruise = cfg.traffic_speed;
  car_limits.accel = 1.8;
  car_limits.brake = 2.5;
  car_limits.lateral = 2.5;
  auto limits_at = [&](double cruise) {
    SpeedLimits l = car_limits;
    l.cruise = cruise;
    return l;
  };
  // Vehicles ahead of the ego in its lane take the corners faster than the ego, so that the
  // ego never catches up with them.
  auto ahead_limits = [&](double cruise) {
    SpeedLimits l = limits_at(cruise);
    l.lateral = 3.6;
    l.accel = 2.5;
    return l;
  };
  // Straight path through a node along `a` with the lane to the right of the direction.
  auto lane_path = [&](const Vec2& node, const Vec2& a, const Vec2& out, double before, double after) {
    const Path2D c = rounded_path({node - before * a, node, node + after * out}, 9.0);
    return c.offset([](double) { return -kLane; });
  };

  if (intersection && !route.empty()) {
    const RouteNode& x = route.front();
    const Vec2 cross = left(x.u_in);
    const double stop_end = cfg.ego_stop_duration;
    // Dense cross traffic in both directions while the ego waits.
    for (const double sgn : {1.0, -1.0}) {
      for (double tc = -4.0 + tr.uniform(0.0, 2.0); tc < stop_end - 3.0; tc += tr.uniform(2.5, 5.0) / std::max(0.2, density)) {
        const Vec2 a = sgn * cross;
        const double turn = tr.uniform(0.0, 1.0);
        // Most go straight; some turn into the ego's street, away from the ego.
        const Vec2 out = turn < 0.8 ? a : x.u_in;
        const Path2D p = lane_path(x.p, a, out, 100.0, 120.0);
        const double v = tr.uniform(8.0, 13.0);
        const double s_node = closest_s(p, x.p);
        SpeedProfile m(p, limits_at(v), {}, 0.0, v);
        const double shift = tc - time_at(m, s_node);
        m = SpeedProfile(p, limits_at(v), {}, shift, v);
        b.actor(vehicle_class(), p, m, turn < 0.8 ? "crossing" : "turning");
      }
    }
    // Oncoming queue on the far side: waits, then drives past the ego (stop-and-go).
    for (int q = 0; q < (count(3.0)); ++q) {
      const Vec2 start = x.p + (0.5 * x.width_cross + 3.0 + 2.5 + 7.0 * q) * x.u_in;
      const Path2D p = rounded_path({start, start - 250.0 * x.u_in}, 9.0).offset([](double) { return -kLane; });
      const Stop st{0.0, stop_end + 1.0 + 1.5 * q};
      const SpeedProfile m(p, limits_at(cfg.traffic_speed), std::span<const Stop>(&st, 1), -0.5, 0.0);
      b.actor(ObjectClass::Car, p, m, "stop_and_go");
    }
    // Pedestrians on the crosswalk in front of the ego during the wait.
    for (int k = 0; k < (count(5.0)); ++k) {
      const double sgn = tr.chance(0.5) ? 1.0 : -1.0;
      const Vec2 base = x.p - (0.5 * x.width_cross + 1.5) * x.u_in + tr.uniform(-1.0, 1.0) * x.u_in;
      const double half = 0.5 * x.width_in + 2.0;
      const Path2D p({base - sgn * half * cross, base + sgn * half * cross});
      const double v = tr.uniform(1.1, 1.6);
      const double t0 = tr.uniform(0.5, std::max(1.0, stop_end - 2.0 * half / v - 1.0));
      b.actor(ObjectClass::Pedestrian, p, SpeedProfile::constant(t0, 0.0, v, t0 + p.length() / v), "crossing");
    }
    // A cyclist crossing on the cross street.
    for (int k = 0; k < (count(1.0)); ++k) {
      const Vec2 a = (tr.chance(0.5) ? 1.0 : -1.0) * cross;
      const Path2D p = rounded_path({x.p - 80.0 * a, x.p + 80.0 * a}, 9.0).offset([](double) { return -3.0; });
      const double v = tr.uniform(4.0, 6.0);
      const double t0 = tr.uniform(0.0, std::max(0.5, stop_end - 80.0 / v));
      b.actor(ObjectClass::Cyclist, p, SpeedProfile::constant(t0, 0.0, v, t0 + p.length() / v), "cyclist");
    }
  }

  // Road users in order of priority: when two would collide, the later one is dropped, so the
  // rarer motion profiles come first and the plain traffic fills in around them.
  const double t_ego_40 = time_at(ego_motion, 40.0);
  const double t_lo = std::max(t_first_traffic, 0.0);
  const double t_hi = std::max(t_lo + 1.0, cfg.duration - 5.0);
  const double L_on = oncoming_path.length();
  // Overtaking: from behind in the ego lane, out into the oncoming lane, past, and back in.
  auto overtaking = [&] {
    const double t0 = tr.uniform(std::max(t_lo, t_ego_40), std::max(t_ego_40 + 1.0, cfg.duration - 20.0));
    const double s0 = ego_s(t0) - tr.uniform(25.0, 35.0);
    if (s0 < 0.0) return false;
    const Path2D straight = sub_path(ego_path, s0, ego_path.length());
    const double v = std::max(cfg.ego_speed, 6.0) + 4.0;
    const SpeedProfile m0(straight, ahead_limits(v), {}, t0, v);
    double s_out = -1.0;
    double s_back = -1.0;
    for (double t = t0; t < std::min(m0.t_end(), cfg.duration + 5.0); t += 0.1) {
      const double s_car = s0 + m0.distance(t);
      if (s_out < 0.0 && s_car > ego_s(t) - 10.0) s_out = m0.distance(t);
      if (s_out >= 0.0 && s_car > ego_s(t) + 10.0) {
        s_back = m0.distance(t);
        break;
      }
    }
    if (s_out < 0.0 || s_back < 0.0) return false;
    // Lane changes over 45 m (lateral acceleration ~2 m/s^2 at 15 m/s).
    const auto offset = [&](double s) {
      return 2.0 * kLane * (smoothstep((s - s_out + 35.0) / 45.0) - smoothstep((s - s_back) / 45.0));
    };
    const Path2D p = straight.offset(offset);
    // Check with the profile on the final path: in the other lane whenever beside the ego.
    const SpeedProfile m(p, ahead_limits(v), {}, t0, v);
    for (double t = t0; t < std::min(m.t_end(), cfg.duration + 5.0); t += 0.1) {
      const double s_local = m.distance(t);
      if (std::abs(s0 + s_local - ego_s(t)) < 7.0 && offset(s_local) < 2.0 * kLane - 0.1) return false;
    }
    return b.actor(ObjectClass::Car, p, m, "overtaking");
  };
  // Stop-and-go on a crossing street: arrives, waits at the stop line while the ego passes, goes on.
  std::size_t next_node = intersection ? 1 : 0;
  auto stop_and_go = [&] {
    for (; next_node < route.size(); ++next_node) {
      const RouteNode& x = route[next_node];
      if (x.t_ego < std::max(6.0, t_lo) || x.t_ego > cfg.duration - 8.0) continue;
      const Vec2 a = (tr.chance(0.5) ? 1.0 : -1.0) * left(x.u_in);
      const Path2D p = lane_path(x.p, a, a, 80.0, 100.0);
      const Stop st{80.0 - 0.5 * x.width_in - 4.0, tr.uniform(4.0, 7.0)};
      const double v = cfg.traffic_speed * 0.9;
      SpeedProfile m(p, limits_at(v), std::span<const Stop>(&st, 1), 0.0, v);
      const double t_arrive = time_at(m, st.s - 0.05);
      m = SpeedProfile(p, limits_at(v), std::span<const Stop>(&st, 1), x.t_ego - 3.0 - t_arrive, v);
      if (b.actor(vehicle_class(), p, m, "stop_and_go")) {
        ++next_node;
        return true;
      }
    }
    return false;
  };
  // Oncoming: constant cruise, or braking to a stop and accelerating again.
  auto oncoming = [&](bool initial, bool braking) {
    const double t0 = initial ? t_lo : tr.uniform(t_lo, t_hi);
    const double sigma = ego_s(t0) + (initial ? tr.uniform(20.0, 140.0) : tr.uniform(90.0, 140.0));
    if (sigma > L_on - 5.0) return false;
    const Path2D p = sub_path(oncoming_path, L_on - sigma, L_on);
    const double v = cfg.traffic_speed * tr.uniform(0.8, 1.2);
    const Stop st{tr.uniform(20.0, 60.0), tr.uniform(0.0, 3.0)};
    const SpeedProfile m(p, limits_at(v), braking ? std::span<const Stop>(&st, 1) : std::span<const Stop>(), t0, v);
    return b.actor(vehicle_class(), p, m, braking ? "braking" : "oncoming");
  };
  // Accelerating from standstill (pulling out from the kerb) in the oncoming lane ahead.
  auto accelerating = [&] {
    const double t0 = tr.uniform(t_lo, std::max(t_lo, cfg.duration - 15.0));
    const double sigma = ego_s(t0) + tr.uniform(40.0, 80.0);
    if (sigma > L_on - 5.0) return false;
    const Path2D p = sub_path(oncoming_path, L_on - sigma, L_on);
    return b.actor(ObjectClass::Car, p, SpeedProfile(p, limits_at(cfg.traffic_speed * 1.2), {}, t0, 0.0), "accelerating");
  };
  // Cross and turning traffic at a junction of the route.
  auto crossing = [&](bool turn) {
    const RouteNode& x = route[static_cast<std::size_t>(tr.integer(intersection ? 1 : 0, static_cast<int>(route.size()) - 1))];
    if (x.t_ego < t_lo - 5.0 || x.t_ego > cfg.duration + 5.0) return false;
    const Vec2 a = (tr.chance(0.5) ? 1.0 : -1.0) * left(x.u_in);
    Vec2 out = turn ? (tr.chance(0.5) ? x.u_out : -x.u_in) : a;
    if (out.dot(a) < -0.5) out = -x.u_in;  // no U-turns
    const Path2D p = lane_path(x.p, a, out, 100.0, 100.0);
    const double v = cfg.traffic_speed * tr.uniform(0.7, 1.1);
    SpeedProfile m(p, limits_at(v), {}, 0.0, v);
    const double tc = x.t_ego + (tr.chance(0.5) ? 1.0 : -1.0) * tr.uniform(4.0, 12.0);
    if (turn && (tc < 2.0 || tc > cfg.duration - 3.0)) return false;  // the turn happens in the sequence
    m = SpeedProfile(p, limits_at(v), {}, tc - time_at(m, closest_s(p, x.p)), v);
    return b.actor(vehicle_class(), p, m, turn ? "turning" : "crossing");
  };
  // Cyclists at the road edge, both directions.
  auto cyclist = [&](bool same_direction) {
    const double t0 = tr.uniform(t_lo, std::max(t_lo, cfg.duration - 10.0));
    const double v = tr.uniform(4.0, 6.0);
    if (same_direction) {
      const Path2D edge = center.offset([](double) { return -kCycle; });
      const Path2D p = sub_path(edge, ego_s(t0) + tr.uniform(25.0, 60.0), edge.length());
      return b.actor(ObjectClass::Cyclist, p, SpeedProfile::constant(t0, 0.0, v, t0 + p.length() / v), "cyclist");
    }
    const Path2D edge = center.offset([](double) { return kCycle; }).reversed();
    const double sigma = ego_s(t0) + tr.uniform(40.0, 90.0);
    if (sigma > edge.length() - 5.0) return false;
    const Path2D p = sub_path(edge, edge.length() - sigma, edge.length());
    return b.actor(ObjectClass::Cyclist, p, SpeedProfile::constant(t0, 0.0, v, t0 + p.length() / v), "cyclist");
  };
  // Leading vehicles in the ego lane, pulling away.
  auto leading = [&](bool first) {
    const double t0 = first ? t_lo : tr.uniform(t_lo, t_hi);
    const Path2D p = sub_path(ego_path, ego_s(t0) + tr.uniform(20.0, 45.0), ego_path.length());
    const double v = cfg.ego_speed * tr.uniform(1.3, 1.5);
    return b.actor(tr.chance(0.7) ? ObjectClass::Car : ObjectClass::Van, p, SpeedProfile(p, ahead_limits(v), {}, t0, v), "leading");
  };
  // Pedestrians: walking or standing on the sidewalks of the route, crossing at junctions.
  auto pedestrian = [&](bool crossing_street) {
    if (route.size() < 2) return false;
    const double tp = tr.uniform(std::max(2.0, t_lo), std::max(3.0, cfg.duration - 2.0));
    const double sp = ego_s(tp) + tr.uniform(-10.0, 30.0);
    std::size_t seg = 0;
    while (seg + 1 < route.size() && route[seg + 1].s_ego < sp) ++seg;
    if (seg + 1 >= route.size()) return false;
    const RouteNode& na = route[seg];
    const RouteNode& nb = route[seg + 1];
    const Vec2 u = (nb.p - na.p).normalized();
    const double L = (nb.p - na.p).norm();
    if (!crossing_street) {
      const double side = tr.chance(0.5) ? 1.0 : -1.0;
      const double lo = 0.5 * na.width_cross + 2.0;
      const double hi = L - 0.5 * nb.width_cross - 2.0;
      if (hi - lo < 6.0) return false;
      const double along = std::clamp((ego_path.position(sp) - na.p).dot(u), lo, hi);
      const double a0 = std::max(lo, along - 30.0);
      const double a1 = std::min(hi, along + 30.0);
      const bool forward = tr.chance(0.5);
      const Vec2 off = side * (0.5 * nb.width_in + 1.4) * left(u);
      const Path2D p({na.p + (forward ? a0 : a1) * u + off, na.p + (forward ? a1 : a0) * u + off});
      if (tr.chance(0.25)) {
        const Path2D ps = sub_path(p, 0.5 * p.length(), 0.5 * p.length() + 1.0);
        return b.actor(ObjectClass::Pedestrian, ps, SpeedProfile::constant(tp - 20.0, 0.0, 0.0, tp + 20.0), "standing");
      }
      const double v = tr.uniform(1.0, 1.6);
      const double t0 = tp - 0.5 * p.length() / v;
      return b.actor(ObjectClass::Pedestrian, p, SpeedProfile::constant(t0, 0.0, v, t0 + p.length() / v), "walking");
    }
    // Across the ego's street in front of junction nb, while the ego is elsewhere.
    const Vec2 n = left(nb.u_in);
    const Vec2 base = nb.p - (0.5 * nb.width_cross + 2.0) * nb.u_in;
    const double half = 0.5 * nb.width_in + 1.4;
    const double sgn = tr.chance(0.5) ? 1.0 : -1.0;
    const Path2D p({base - sgn * half * n, base + sgn * half * n});
    const double v = tr.uniform(1.0, 1.5);
    const double wait = tr.chance(0.4) ? tr.uniform(1.0, 4.0) : 0.0;
    const double tc = nb.t_ego + (tr.chance(0.5) ? 1.0 : -1.0) * tr.uniform(4.0, 12.0);
    const Stop st{0.0, wait};
    SpeedLimits walk;
    walk.cruise = v;
    walk.accel = 1.0;
    walk.brake = 1.5;
    walk.lateral = 10.0;
    return b.actor(ObjectClass::Pedestrian, p, SpeedProfile(p, walk, std::span<const Stop>(&st, 1), tc - wait, 0.0),
            wait > 0.0 ? "waiting_crossing" : "crossing");
  };
  // Each generator is tried a few times until it has placed its share.
  auto place = [&](double base, const auto& gen) {
    const int n = count(base);
    int placed = 0;
    for (int attempt = 0; attempt < 8 * n && placed < n; ++attempt) placed += gen() ? 1 : 0;
  };
  place(1.0, [&] { return leading(true); });
  place(2.0, stop_and_go);
  place(2.0, [&] { return oncoming(false, true); });
  place(1.0, accelerating);
  place(2.0, overtaking);
  place(2.0, [&] { return crossing(true); });
  place(4.0, [&] { return cyclist(tr.chance(0.5)); });
  place(1.0, [&] { return leading(false); });
  place(3.0, [&] { return oncoming(true, false); });
  place(10.0, [&] { return oncoming(false, false); });
  place(6.0, [&] { return crossing(false); });
  place(10.0, [&] { return pedestrian(false); });
  place(5.0, [&] { return pedestrian(true); });
  b.finish();
}

}  // namespace liotrack::sim_detail
