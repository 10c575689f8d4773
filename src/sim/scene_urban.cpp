// Urban streets (and the intersection scenario): a street grid with random block lengths
// and road widths, buildings set back from the road, walls, hedges, trees, poles, signs,
// parked cars, and traffic with distinct motion profiles around the ego's route.

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "builder.hpp"

namespace liotrack::sim_detail {

namespace {

constexpr double kLane = 1.6;        // m, lane centre from the road centre line (right-hand traffic)
constexpr double kTurnRadius = 10.0; // m, centre-line radius at corners
constexpr double kCycle = 3.1;       // m, cyclists from the centre line
// Intersection: the ego's approach is a 16 m arterial without parking: a right lane (-3 kLane),
// the ego's lane (-kLane), a left-turn lane (+kLane) and the oncoming lane (+3 kLane).
constexpr double kArterialWidth = 16.0;  // m
constexpr double kStopLine = 3.5;        // m, left-turn lane's stop line before the cross street's edge
constexpr double kStagger = 3.5;         // m, the other lanes' stop line is further back (room for turning trucks)
constexpr double kQueueSlot = 14.0;      // m, stop line to the ego's front: room for a truck ahead
constexpr double kEgoHalfLength = 2.3;   // m, as the Builder's ego footprint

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
                     bool near_route, bool parking = true) {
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
    if (parking && width >= 10.5 && r.chance(0.85)) {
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
  // Intersection: the ego waits second in its lane's queue, kQueueSlot behind the stop line
  // (the ego footprint's centre is the LiDAR's x in the body frame).
  const double ego_centre = b.cfg.T_lidar_imu().inverse().translation().x();
  const double start_gap = intersection ? 0.5 * g.wx[static_cast<std::size_t>(mid)] + kStopLine + kStagger + kQueueSlot +
                                              kEgoHalfLength + ego_centre
                                        : r.uniform(30.0, 50.0);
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
  Grid g = make_grid(b, n);
  if (intersection) g.wy[static_cast<std::size_t>(n / 2)] = kArterialWidth;  // the ego's approach
  std::vector<std::pair<int, int>> nodes;
  double start_x = 0.0;
  const double length = cfg.ego_speed * cfg.duration * 1.1 + 200.0;
  const std::vector<Vec2> corners = route_corners(b, g, n, length, intersection, nodes, start_x);
  const Path2D center = rounded_path(corners, kTurnRadius);
  const Path2D ego_path = center.offset([](double) { return -kLane; });
  // Intersection: the oncoming lane moves out to +3 kLane on the ego's approach (beside the
  // left-turn lane); elsewhere it is at +kLane.
  const double s_node0 = g.xs[static_cast<std::size_t>(n / 2)] - start_x;
  const Path2D oncoming_path =
      center
          .offset([&](double s) {
            return intersection ? kLane + 2.0 * kLane * (1.0 - smoothstep((s - s_node0 + 5.0) / 20.0)) : kLane;
          })
          .reversed();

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
          // (No parking on the intersection's four-lane arterial.)
          furnish_segment(b, a, e, g.wy[static_cast<std::size_t>(j)], g.wx[static_cast<std::size_t>(i)],
                          g.wx[static_cast<std::size_t>(i + 1)], near(0.5 * (a + e), 110.0),
                          !(intersection && j == n / 2));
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

  if (intersection && !route.empty() && density > 0.0) {
    // The ego waits in a queue on a four-lane approach, boxed in by large vehicles that start
    // slowly around it (a scan-to-map registration is dragged by them: the "train beside you
    // starts" illusion). Phases: cross traffic and pedestrians until t_left, then a protected
    // left turn for the left-turn lane, then the straight and right lanes (the ego at
    // stop_end) and the oncoming queue.
    const RouteNode& x = route.front();
    const Vec2 u = x.u_in;
    const Vec2 cross = left(u);
    const double stop_end = cfg.ego_stop_duration;
    const double t_left = stop_end - std::min(9.0, 0.6 * stop_end);
    const double a_stop = -(0.5 * x.width_cross + kStopLine + kStagger);  // along u from the node
    const double a_ego_rear = a_stop - kQueueSlot - 2.0 * kEgoHalfLength;  // the ego's rear
    auto at = [&](double along, double lateral) { return x.p + along * u + lateral * cross; };
    // Sizes of the heavy vehicles: buses 12 m (a city bus), trucks from random_size.
    auto heavy = [&](bool bus) {
      return bus ? Vec3(tr.uniform(11.5, 12.2), 2.55, tr.uniform(3.0, 3.3)) : b.random_size(ObjectClass::Truck);
    };
    // A vehicle standing at s = 0 of `path` until `depart`, then accelerating at `accel` (m/s^2)
    // from standstill: a creeping start. `stops` after the first are further stops.
    auto queued = [&](ObjectClass cls, const Vec3& size, const Path2D& path, double depart, double accel, double cruise,
                      const std::string& profile, std::vector<Stop> stops = {}) {
      SpeedLimits l = limits_at(cruise);
      l.accel = accel;
      stops.insert(stops.begin(), Stop{0.0, std::max(0.0, depart + 1.0)});
      Actor a = b.make_actor(cls, path, SpeedProfile(path, l, stops, -1.0, 0.0), profile);
      a.size = size;
      a.parts = default_parts(cls, size);
      a.z_above_surface = 0.5 * size.z();
      return b.add(std::move(a));
    };
    // A queue in one lane: vehicles front to back from the stop line, 2-3 m apart; each
    // departs `headway` s after the one ahead (and never accelerates harder than it).
    struct Queued {
      ObjectClass cls;
      Vec3 size;
      double accel;
    };
    auto lane_queue = [&](double stop_line, const std::vector<Queued>& q, double depart, double headway,
                          const std::function<Path2D(double)>& path_from, const std::string& profile) {
      double front = stop_line;
      double accel = 10.0;
      for (const auto& v : q) {
        const double c = front - 0.5 * v.size.x();
        accel = std::min(accel, v.accel);
        queued(v.cls, v.size, path_from(c), depart, accel, cfg.traffic_speed, profile);
        front -= v.size.x() + tr.uniform(2.0, 3.0);
        depart += headway;
      }
    };
    // Straight lane (-kLane): a truck ahead of the ego, to the far side and beyond.
    const Vec3 truck_ahead = b.random_size(ObjectClass::Truck);
    lane_queue(a_stop, {{ObjectClass::Truck, truck_ahead, 1.0}}, stop_end - 2.5, 0.0,
               [&](double c) { return Path2D({at(c, -kLane), at(c + 400.0, -kLane)}); }, "queue_straight");
    // Left-turn lane (+kLane): a car or van at the stop line, a truck beside the ego's front, a
    // car beside its rear; into the cross street's lane towards +cross. The boxes are rigid
    // (they turn about their centre), so the turn is tight (6 m) and starts past the stop
    // line: a wider one would swing a truck's rear into the straight lane.
    const ObjectClass first_left = tr.chance(0.5) ? ObjectClass::Car : ObjectClass::Van;
    lane_queue(a_stop + kStagger, {{first_left, b.random_size(first_left), 1.4},
                {ObjectClass::Truck, heavy(false), 1.0},
                {ObjectClass::Car, b.random_size(ObjectClass::Car), 1.0}},
               t_left, 1.5,
               [&](double c) { return rounded_path({at(c, kLane), at(kLane, kLane), at(kLane, 120.0)}, 6.0); },
               "queue_left");
    // Right lane (-3 kLane), straight on: a van at the stop line and a bus at the stop beside
    // the ego's front, both pulling away before the ego starts.
    lane_queue(a_stop, {{ObjectClass::Van, b.random_size(ObjectClass::Van), 0.8}, {ObjectClass::Truck, heavy(true), 0.8}},
               stop_end - 3.0, 1.8,
               [&](double c) { return Path2D({at(c, -3.0 * kLane), at(c + 400.0, -3.0 * kLane)}); }, "queue_right");
    // Behind the ego: a car and a bus that follow it on its route (with its stops, slower).
    {
      std::vector<Stop> later(stops.begin() + 1, stops.end());
      double rear = a_ego_rear;
      double depart = stop_end + 1.5;
      for (const bool bus : {false, true}) {
        const Vec3 size = bus ? heavy(true) : b.random_size(ObjectClass::Car);
        rear -= tr.uniform(2.0, 3.0);
        const double c = rear - 0.5 * size.x();
        std::vector<Vec2> pts{at(c, -kLane)};
        pts.insert(pts.end(), ego_path.points().begin(), ego_path.points().end());
        // ego_path s = 0 is the ego's IMU; the follower's s = 0 is its centre: stops stay at
        // the same s, i.e. as far behind the ego's stops as the follower is behind the ego.
        queued(bus ? ObjectClass::Truck : ObjectClass::Car, size, Path2D(pts), depart, 1.2,
               std::max(1.0, 0.85 * cfg.ego_speed), "queue_follow", later);
        rear -= size.x();
        depart += 1.5;
      }
    }
    // A cyclist crossing on the cross street (on the near side: the left turners take the far one).
    for (int k = 0; k < (count(1.0)); ++k) {
      const Vec2 a = -cross;
      const Path2D p = rounded_path({x.p - 80.0 * a, x.p + 80.0 * a}, 9.0).offset([](double) { return -3.0; });
      const double v = tr.uniform(4.0, 6.0);
      const double t0 = t_left - 2.0 - 80.0 / v - tr.uniform(0.0, 6.0);  // past the queue before t_left - 2
      b.actor(ObjectClass::Cyclist, p, SpeedProfile::constant(t0, 0.0, v, t0 + p.length() / v), "cyclist");
    }
    // Cross traffic in both directions until the protected left turn, many of them heavy and
    // at moderate speed, close in front of the queue.
    auto cross_class = [&](Vec3& size) {
      const double v = tr.uniform(0.0, 1.0);
      const ObjectClass cls = v < 0.35 ? ObjectClass::Car : (v < 0.6 ? ObjectClass::Van : ObjectClass::Truck);
      size = cls == ObjectClass::Truck ? heavy(v > 0.85) : b.random_size(cls);
      return cls;
    };
    for (const double sgn : {1.0, -1.0}) {
      for (double tc = -4.0 + tr.uniform(0.0, 2.0); tc < t_left - 2.0;
           tc += tr.uniform(2.5, 5.0) / std::max(0.2, density)) {
        const Vec2 a = sgn * cross;
        const double turn = tr.uniform(0.0, 1.0);
        // Most go straight; some turn into the ego's street, away from the ego.
        const Vec2 out = turn < 0.8 ? a : u;
        const Path2D p = lane_path(x.p, a, out, 100.0, 120.0);
        const double v = tr.uniform(5.0, 9.0);
        const double s_node = closest_s(p, x.p);
        SpeedProfile m(p, limits_at(v), {}, 0.0, v);
        m = SpeedProfile(p, limits_at(v), {}, tc - time_at(m, s_node), v);
        Vec3 size;
        const ObjectClass cls = cross_class(size);
        Actor actor = b.make_actor(cls, p, m, turn < 0.8 ? "crossing" : "turning");
        actor.size = size;
        actor.parts = default_parts(cls, size);
        actor.z_above_surface = 0.5 * size.z();
        b.add(std::move(actor));
      }
    }
    // Oncoming queue on the far side: waits, then drives past the ego (stop-and-go), out to
    // the oncoming lane at +3 kLane on the approach.
    for (int q = 0; q < (count(3.0)); ++q) {
      const double a0 = 0.5 * x.width_cross + 3.0 + 2.5 + 7.0 * q;
      const Vec2 start = x.p + a0 * u;
      const Path2D p = rounded_path({start, start - 250.0 * u}, 9.0).offset([&](double s) {
        return -kLane - 2.0 * kLane * smoothstep((s - a0 + 5.0) / 20.0);
      });
      const Stop st{0.0, stop_end + 1.0 + 1.5 * q};
      const SpeedProfile m(p, limits_at(cfg.traffic_speed), std::span<const Stop>(&st, 1), -0.5, 0.0);
      b.actor(ObjectClass::Car, p, m, "stop_and_go");
    }
    // Pedestrians on the crosswalk in front of the queue, done before the left turn starts.
    for (int k = 0; k < (count(5.0)); ++k) {
      const double sgn = tr.chance(0.5) ? 1.0 : -1.0;
      const Vec2 base = x.p - (0.5 * x.width_cross + 1.5) * u + tr.uniform(-1.0, 1.0) * u;
      const double half = 0.5 * x.width_in + 2.0;
      const Path2D p({base - sgn * half * cross, base + sgn * half * cross});
      const double v = tr.uniform(1.1, 1.6);
      const double t_end = tr.uniform(std::min(2.0, t_left - 0.5), t_left - 0.5);
      const double t0 = t_end - p.length() / v;
      b.actor(ObjectClass::Pedestrian, p, SpeedProfile::constant(t0, 0.0, v, t_end), "crossing");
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
