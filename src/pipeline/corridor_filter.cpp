#include "liotrack/pipeline/corridor_filter.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace liotrack {

void CorridorConfig::validate() const {
  require(k_steps >= 0, "k_steps", "must be >= 0");
  require(std::isfinite(map_latency) && map_latency >= 0.0, "map_latency", "must be finite and >= 0");
  require(std::isfinite(margin) && margin >= 0.0 && margin < 5.0, "margin", "must be in [0, 5) m");
  require(std::isfinite(ground_clearance) && ground_clearance >= 0.0 && ground_clearance <= margin + 1.0,
          "ground_clearance", "must be in [0, margin + 1] m");
  require(std::isfinite(ground_margin) && ground_margin >= 0.0, "ground_margin", "must be >= 0 m");
  require(std::isfinite(map_ground_margin) && map_ground_margin >= 0.0, "map_ground_margin", "must be >= 0 m");
  require(std::isfinite(max_coast) && max_coast >= 0.0, "max_coast", "must be >= 0 s");
  require(std::isfinite(max_extrapolation) && max_extrapolation >= 0.0, "max_extrapolation", "must be >= 0 s");
  require(std::isfinite(max_gap) && max_gap > 0.0, "max_gap", "must be > 0 s");
  require(std::isfinite(moving_speed) && moving_speed >= 0.0, "moving_speed", "must be >= 0 m/s");
  require(std::isfinite(time_margin) && time_margin >= 0.0 && time_margin <= 1.0, "time_margin", "must be in [0, 1] s");
  require(std::isfinite(stitch_gate) && stitch_gate >= 0.0, "stitch_gate", "must be >= 0 m");
  require(std::isfinite(stitch_displacement) && stitch_displacement >= 0.0, "stitch_displacement", "must be >= 0 m");
  require(std::isfinite(stitch_velocity_window) && stitch_velocity_window >= 0.0, "stitch_velocity_window",
          "must be >= 0 s");
}

std::vector<ObjectCorridor> stitch_corridors(std::span<const ObjectCorridor> corridors, const CorridorConfig& config) {
  config.validate();
  std::vector<ObjectCorridor> out;
  if (config.stitch_gate <= 0.0) {
    out.assign(corridors.begin(), corridors.end());
    return out;
  }
  // Corridors with points, by start time.
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < corridors.size(); ++i) {
    if (!corridors[i].points.empty()) order.push_back(i);
  }
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return corridors[a].points.front().t < corridors[b].points.front().t;
  });
  // The corridors are linked in order of their start times; those that start together (one
  // sweep) compete for the predecessors nearest first. Each corridor has at most one successor
  // and one predecessor, so when C is linked, the chain that ends in its candidate P is final.
  const std::size_t none = corridors.size();
  std::vector<std::size_t> next(corridors.size(), none);
  std::vector<std::size_t> prev(corridors.size(), none);
  std::vector<std::size_t> by_end = order;  // candidates P by end time
  const auto end_t = [&](std::size_t i) { return corridors[i].points.back().t; };
  std::sort(by_end.begin(), by_end.end(), [&](std::size_t a, std::size_t b) { return end_t(a) < end_t(b); });
  // Where the chain that ends in P heads: its mean velocity from the last point at least
  // stitch_velocity_window before P's end (or its first point) to P's end; with a window of 0,
  // P's last segment. A single point without predecessor stands.
  const auto heading = [&](std::size_t p) -> Vec3 {
    const CorridorPoint& end = corridors[p].points.back();
    const CorridorPoint* from = nullptr;
    if (config.stitch_velocity_window <= 0.0) {
      if (corridors[p].points.size() >= 2) from = &corridors[p].points[corridors[p].points.size() - 2];
    } else {
      for (std::size_t q = p; q != none && !from; q = prev[q]) {
        const auto& pts = corridors[q].points;
        for (auto it = pts.rbegin(); it != pts.rend(); ++it) {
          if (it->t <= end.t - config.stitch_velocity_window) {
            from = &*it;
            break;
          }
        }
        if (!from && prev[q] == none && &pts.front() != &end) from = &pts.front();
      }
    }
    if (!from || !(end.t > from->t)) return Vec3::Zero();
    return (end.T_world_obj.translation() - from->T_world_obj.translation()) / (end.t - from->t);
  };
  struct Link {
    double d;
    std::size_t p, c;
  };
  std::vector<Link> links;
  for (std::size_t b = 0; b < order.size();) {
    std::size_t e = b + 1;
    const double t0 = corridors[order[b]].points.front().t;
    while (e < order.size() && corridors[order[e]].points.front().t <= t0 + 1e-9) ++e;
    links.clear();
    for (std::size_t k = b; k < e; ++k) {
      const std::size_t c = order[k];
      const CorridorPoint& first = corridors[c].points.front();
      auto it = std::lower_bound(by_end.begin(), by_end.end(), first.t - config.max_gap,
                                 [&](std::size_t i, double t) { return end_t(i) < t; });
      for (; it != by_end.end() && end_t(*it) < first.t; ++it) {
        const std::size_t p = *it;
        if (p == c || next[p] != none || corridors[p].cls != corridors[c].cls) continue;
        const CorridorPoint& end = corridors[p].points.back();
        const double dt = first.t - end.t;
        if (!(dt > 0.0) || dt > config.max_gap) continue;
        const double d = (end.T_world_obj.translation() + heading(p) * dt - first.T_world_obj.translation()).head<2>().norm();
        if (d <= config.stitch_gate) links.push_back({d, p, c});
      }
    }
    std::sort(links.begin(), links.end(), [](const Link& x, const Link& y) { return x.d < y.d; });
    for (const Link& l : links) {
      if (next[l.p] != none || prev[l.c] != none) continue;
      next[l.p] = l.c;
      prev[l.c] = l.p;
    }
    b = e;
  }
  for (const std::size_t head : order) {
    if (prev[head] != none) continue;
    ObjectCorridor joined = corridors[head];
    for (std::size_t c = next[head]; c != none; c = next[c]) {
      joined.points.insert(joined.points.end(), corridors[c].points.begin(), corridors[c].points.end());
      joined.moving_updates += corridors[c].moving_updates;
    }
    if (next[head] != none) {
      const CorridorPoint& a = joined.points.front();
      const CorridorPoint& b = joined.points.back();
      const double travel = (b.T_world_obj.translation() - a.T_world_obj.translation()).head<2>().norm();
      if (travel >= config.stitch_displacement && b.t > a.t && travel / (b.t - a.t) > config.moving_speed) {
        joined.moving_updates = std::max(joined.moving_updates, config.k_steps + 1);
      }
    }
    out.push_back(std::move(joined));
  }
  return out;
}

namespace {

struct Aabb3 {
  Vec3 lo = Vec3::Constant(1e300);
  Vec3 hi = Vec3::Constant(-1e300);
  void add(const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void grow(double m) {
    lo.array() -= m;
    hi.array() += m;
  }
  [[nodiscard]] bool contains(const Vec3& p) const {
    return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
  }
};

// The corners of a box of half extents h at pose T, added to an AABB in the frame T_frame_world.
void add_box(Aabb3& a, const SE3& T_frame_world, const SE3& T_world_obj, const Vec3& h) {
  for (int c = 0; c < 8; ++c) {
    const Vec3 corner((c & 1) ? h.x() : -h.x(), (c & 2) ? h.y() : -h.y(), (c & 4) ? h.z() : -h.z());
    a.add(T_frame_world * (T_world_obj * corner));
  }
}

// Eq. 14's membership test: p inside the box (half extents `half`) at T_world_obj grown to
// `half_grown`; outside the box's footprint grown by `ground.y()` only from `ground.x()` above
// its bottom (the ground around the vehicle).
bool inside(const SE3& T_world_obj, const Vec3& half, const Vec3& half_grown, const Vec2& ground, const Vec3& p_world) {
  const Vec3 q = T_world_obj.so3().inverse() * (p_world - T_world_obj.translation());
  if (!(q.cwiseAbs().array() <= half_grown.array()).all()) return false;
  if (q.z() >= ground.x() - half.z()) return true;
  return std::abs(q.x()) <= half.x() + ground.y() && std::abs(q.y()) <= half.y() + ground.y();
}

}  // namespace

CorridorFilter::CorridorFilter(const CorridorConfig& config)
    : config_(config), ground_(config.ground_clearance, config.ground_margin) {
  config_.validate();
}

CorridorFilter CorridorFilter::for_map() const {
  CorridorConfig c = config_;
  c.ground_margin = config_.map_ground_margin;
  return CorridorFilter(c);
}

// The box grows along its own axes by |v| time_margin: a detection is taken when the beam
// crossed the object, anywhere in the sweep, but stamped at the sweep's time.
Vec3 CorridorFilter::motion_margin(const Vec6& xi) const { return config_.time_margin * xi.head<3>().cwiseAbs(); }

std::vector<std::uint8_t> CorridorFilter::filter_sweep(const PointCloud& sweep, double stamp,
                                                       const SE3& T_world_lidar,
                                                       std::span<const MovingObject> objects) const {
  std::vector<std::uint8_t> keep(sweep.size(), 1);
  if (objects.empty() || sweep.empty()) return keep;
  double t_min = 0.0;
  double t_max = 0.0;
  if (sweep.has_time()) {
    const auto [lo, hi] = std::minmax_element(sweep.time.begin(), sweep.time.end());
    t_min = *lo;
    t_max = *hi;
  }
  const SE3 T_lidar_world = T_world_lidar.inverse();
  for (const MovingObject& o : objects) {
    const Vec3 half = 0.5 * o.size + Vec3::Constant(config_.margin) + motion_margin(o.xi);
    // Eq. 1 over the sweep: the box at its first and last capture times (and the middle, for
    // the arc of a turning object) bounds where its points can be.
    Aabb3 box_lidar;
    for (const double s : {0.0, 0.5, 1.0}) {
      const double t = stamp + t_min + s * (t_max - t_min);
      add_box(box_lidar, T_lidar_world, o.T_world_obj * SE3::exp(o.xi * (t - o.t)), half);
    }
    box_lidar.grow(0.05);
    for (std::size_t i = 0; i < sweep.size(); ++i) {
      if (!keep[i] || !box_lidar.contains(sweep.points[i])) continue;
      const double t = stamp + (sweep.has_time() ? static_cast<double>(sweep.time[i]) : 0.0);
      const SE3 T_world_obj = o.T_world_obj * SE3::exp(o.xi * (t - o.t));
      if (inside(T_world_obj, 0.5 * o.size, half, ground_, T_world_lidar * sweep.points[i])) keep[i] = 0;
    }
  }
  return keep;
}

std::vector<std::uint8_t> CorridorFilter::filter_map(std::span<const Vec3> points_world, std::span<const double> times,
                                                     std::span<const ObjectCorridor> corridors) const {
  if (points_world.size() != times.size()) {
    throw std::invalid_argument("CorridorFilter::filter_map: " + std::to_string(points_world.size()) +
                                " points but " + std::to_string(times.size()) + " times");
  }
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (!std::isfinite(times[i])) {
      throw std::invalid_argument("CorridorFilter::filter_map: the time of point " + std::to_string(i) + " is not finite");
    }
  }
  std::vector<std::uint8_t> removed(points_world.size(), 0);
  std::vector<std::size_t> order(points_world.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return times[a] < times[b]; });
  const auto first_at = [&](double t) {
    return std::lower_bound(order.begin(), order.end(), t, [&](std::size_t i, double v) { return times[i] < v; });
  };
  const SE3 I;
  const Vec3 m = Vec3::Constant(config_.margin);
  // Body velocity of the segment a -> b (zero across a gap).
  const auto segment_velocity = [&](const CorridorPoint& a, const CorridorPoint& b) -> Vec6 {
    const double dt = b.t - a.t;
    if (!(dt > 1e-6) || dt > config_.max_gap) return Vec6::Zero();
    return (a.T_world_obj.inverse() * b.T_world_obj).log() / dt;
  };
  // One interpolated segment of a corridor: the box from a at ta to b at tb.
  const auto sweep_segment = [&](const CorridorPoint& a, const CorridorPoint& b, const Vec6& xi) {
    const Vec3 mm = m + motion_margin(xi);
    Aabb3 bounds;
    add_box(bounds, I, a.T_world_obj, 0.5 * a.box.size + mm);
    add_box(bounds, I, b.T_world_obj, 0.5 * b.box.size + mm);
    // The midpoint too (as filter_sweep samples it): a turning box's interpolated corners pass
    // outside the end boxes' bounds.
    add_box(bounds, I, a.T_world_obj.interpolate_decoupled(b.T_world_obj, 0.5), 0.25 * (a.box.size + b.box.size) + mm);
    for (auto it = first_at(a.t); it != order.end() && times[*it] <= b.t; ++it) {
      const std::size_t i = *it;
      if (removed[i] || !bounds.contains(points_world[i])) continue;
      const double s = b.t > a.t ? std::clamp((times[i] - a.t) / (b.t - a.t), 0.0, 1.0) : 0.0;
      const SE3 T = a.T_world_obj.interpolate_decoupled(b.T_world_obj, s);
      const Vec3 box = 0.5 * ((1.0 - s) * a.box.size + s * b.box.size);
      if (inside(T, box, box + mm, ground_, points_world[i])) removed[i] = 1;
    }
  };
  // Beyond an end of the corridor (before its first or after its last point): the end box moved
  // with the CLAV model (Eq. 1) at the velocity of the end segment, for times in [t0, t1].
  const auto sweep_extrapolated = [&](const CorridorPoint& end, const Vec6& xi, double t0, double t1) {
    const Vec3 half = 0.5 * end.box.size + m + motion_margin(xi);
    Aabb3 bounds;
    for (const double t : {t0, 0.5 * (t0 + t1), t1}) add_box(bounds, I, end.T_world_obj * SE3::exp(xi * (t - end.t)), half);
    for (auto it = first_at(t0); it != order.end() && times[*it] <= t1; ++it) {
      const std::size_t i = *it;
      if (removed[i] || !bounds.contains(points_world[i])) continue;
      if (inside(end.T_world_obj * SE3::exp(xi * (times[i] - end.t)), 0.5 * end.box.size, half, ground_,
                 points_world[i])) {
        removed[i] = 1;
      }
    }
  };
  const double ext = config_.max_extrapolation;
  for (const ObjectCorridor& c : corridors) {
    if (!dynamic(c.moving_updates) || c.points.empty()) continue;
    const auto& p = c.points;
    const std::size_t n = p.size();
    const Vec6 xi_front = n >= 2 ? segment_velocity(p[0], p[1]) : Vec6::Zero();
    const Vec6 xi_back = n >= 2 ? segment_velocity(p[n - 2], p[n - 1]) : Vec6::Zero();
    sweep_extrapolated(p.front(), xi_front, p.front().t - ext, p.front().t);
    for (std::size_t i = 0; i + 1 < n; ++i) {
      if (p[i + 1].t - p[i].t <= config_.max_gap) {
        sweep_segment(p[i], p[i + 1], segment_velocity(p[i], p[i + 1]));
      } else {
        sweep_extrapolated(p[i], i >= 1 ? segment_velocity(p[i - 1], p[i]) : Vec6::Zero(), p[i].t, p[i].t + ext);
        sweep_extrapolated(p[i + 1], i + 2 < n ? segment_velocity(p[i + 1], p[i + 2]) : Vec6::Zero(),
                           p[i + 1].t - ext, p[i + 1].t);
      }
    }
    sweep_extrapolated(p.back(), xi_back, p.back().t, p.back().t + ext);
  }
  return removed;
}

}  // namespace liotrack
