#include "builder.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "sim_random.hpp"

namespace liotrack::sim_detail {

namespace {


Semantic class_semantic(ObjectClass cls) {
  switch (cls) {
    case ObjectClass::Pedestrian: return Semantic::Pedestrian;
    case ObjectClass::Cyclist: return Semantic::Cyclist;
    case ObjectClass::Boat: return Semantic::Boat;
    case ObjectClass::Buoy: return Semantic::Buoy;
    default: return Semantic::Vehicle;
  }
}

/// 2D oriented boxes (centre, half extents, yaw) overlap test by separating axes.
bool obb_overlap(const Vec2& ca, const Vec2& ha, double ya, const Vec2& cb, const Vec2& hb, double yb) {
  const Vec2 axes[4] = {dir(ya), left(dir(ya)), dir(yb), left(dir(yb))};
  const Vec2 d = cb - ca;
  for (const auto& ax : axes) {
    const double ra = ha.x() * std::abs(ax.dot(dir(ya))) + ha.y() * std::abs(ax.dot(left(dir(ya))));
    const double rb = hb.x() * std::abs(ax.dot(dir(yb))) + hb.y() * std::abs(ax.dot(left(dir(yb))));
    if (std::abs(d.dot(ax)) > ra + rb) return false;
  }
  return true;
}

}  // namespace

Builder::Builder(const ScenarioConfig& config, World& w)
    : cfg(config),
      world(w),
      scene_rng(stream_seed(config.seed, "scene")),
      traffic_rng(stream_seed(config.seed, "traffic")) {
  world.scene.seed = stream_seed(config.seed, "foliage");
}

void Builder::box(const Vec3& center, const Vec3& size, double yaw, Semantic sem, float refl, Semantic top) {
  Primitive p;
  p.kind = PrimitiveKind::Box;
  p.center = center;
  p.half_size = 0.5 * size;
  p.yaw = yaw;
  p.semantic = sem;
  p.top_semantic = top;
  p.reflectivity = refl;
  world.scene.primitives.push_back(p);
}

void Builder::grounded_box(const Vec2& xy, const Vec3& size, double yaw, Semantic sem, float refl, Semantic top) {
  const Vec2 u = dir(yaw);
  const Vec2 n = left(u);
  double lo = world.scene.surface_height(xy.x(), xy.y());
  for (const double a : {-0.5, 0.5}) {
    for (const double b : {-0.5, 0.5}) {
      const Vec2 q = xy + a * size.x() * u + b * size.y() * n;
      lo = std::min(lo, world.scene.surface_height(q.x(), q.y()));
    }
  }
  const double top_z = world.scene.surface_height(xy.x(), xy.y()) + size.z();
  const double bottom = lo - 1.0;
  box(Vec3(xy.x(), xy.y(), 0.5 * (top_z + bottom)), Vec3(size.x(), size.y(), top_z - bottom), yaw, sem, refl, top);
}

void Builder::pole(const Vec2& xy, double height, double radius, float refl) {
  const double z = world.scene.surface_height(xy.x(), xy.y());
  Primitive p;
  p.kind = PrimitiveKind::Cylinder;
  p.center = Vec3(xy.x(), xy.y(), z + 0.5 * (height - 0.5));
  p.half_size = Vec3(radius, radius, 0.5 * (height + 0.5));
  p.semantic = Semantic::Pole;
  p.reflectivity = refl;
  world.scene.primitives.push_back(p);
}

void Builder::sign(const Vec2& xy, double facing) {
  pole(xy, 2.6, 0.04, 0.5f);
  const double z = world.scene.surface_height(xy.x(), xy.y());
  // Retroreflective plate facing the traffic.
  box(Vec3(xy.x(), xy.y(), z + 2.25), Vec3(0.04, 0.7, 0.7), facing, Semantic::Pole, 0.9f);
}

void Builder::tree(const Vec2& xy) {
  Rng& r = scene_rng;
  const double trunk_h = r.uniform(1.8, 3.0);
  const double trunk_r = r.uniform(0.12, 0.25);
  const double z = world.scene.surface_height(xy.x(), xy.y());
  Primitive t;
  t.kind = PrimitiveKind::Cylinder;
  t.center = Vec3(xy.x(), xy.y(), z + 0.5 * trunk_h);
  t.half_size = Vec3(trunk_r, trunk_r, 0.5 * trunk_h + 0.3);
  t.semantic = Semantic::Vegetation;
  t.reflectivity = 0.35f;
  world.scene.primitives.push_back(t);
  Primitive c;
  c.kind = PrimitiveKind::Foliage;
  const double rxy = r.uniform(1.5, 3.0);
  const double rz = r.uniform(1.5, 2.8);
  c.half_size = Vec3(rxy * r.uniform(0.85, 1.15), rxy * r.uniform(0.85, 1.15), rz);
  c.center = Vec3(xy.x(), xy.y(), z + trunk_h + 0.8 * rz);
  c.semantic = Semantic::Vegetation;
  c.reflectivity = static_cast<float>(r.uniform(0.35, 0.55));
  c.fill = static_cast<float>(r.uniform(0.06, 0.15));  // ~20-40 % of rays cross the crown
  c.voxel = 0.25f;
  world.scene.primitives.push_back(c);
}

void Builder::bush(const Vec2& xy, double radius) {
  Primitive c;
  c.kind = PrimitiveKind::Foliage;
  const double z = world.scene.surface_height(xy.x(), xy.y());
  c.half_size = Vec3(radius, radius * scene_rng.uniform(0.6, 1.2), scene_rng.uniform(0.5, 0.9));
  c.center = Vec3(xy.x(), xy.y(), z + 0.6 * c.half_size.z());
  c.semantic = Semantic::Vegetation;
  c.reflectivity = static_cast<float>(scene_rng.uniform(0.35, 0.55));
  c.fill = static_cast<float>(scene_rng.uniform(0.15, 0.3));
  c.voxel = 0.2f;
  world.scene.primitives.push_back(c);
}

void Builder::building(const Vec2& xy, double along, double depth, double height, double yaw) {
  const auto refl = static_cast<float>(scene_rng.uniform(0.25, 0.5));
  grounded_box(xy, Vec3(along, depth, height), yaw, Semantic::Building, refl);
  if (scene_rng.chance(0.4)) {
    // A lower annex at one end (a garage, a shop front).
    const Vec2 u = dir(yaw);
    const double side = scene_rng.chance(0.5) ? 1.0 : -1.0;
    const double a = std::min(6.0, 0.3 * along);
    grounded_box(xy + side * (0.5 * along + 0.5 * a) * u, Vec3(a, 0.7 * depth, std::min(height, 3.5)), yaw,
                 Semantic::Building, refl);
  }
}

Vec3 Builder::random_size(ObjectClass cls) {
  Rng& r = traffic_rng;
  switch (cls) {
    case ObjectClass::Car: return {r.uniform(3.6, 4.9), r.uniform(1.65, 1.95), r.uniform(1.4, 1.65)};
    case ObjectClass::Van: return {r.uniform(4.8, 5.9), r.uniform(1.9, 2.1), r.uniform(1.9, 2.6)};
    case ObjectClass::Truck: return {r.uniform(8.0, 12.0), r.uniform(2.4, 2.55), r.uniform(3.0, 3.8)};
    case ObjectClass::Pedestrian: return {r.uniform(0.5, 0.9), r.uniform(0.45, 0.7), r.uniform(1.55, 1.9)};
    case ObjectClass::Cyclist: return {r.uniform(1.6, 1.9), r.uniform(0.5, 0.7), r.uniform(1.6, 1.85)};
    case ObjectClass::Boat: return {r.uniform(5.0, 14.0), r.uniform(2.0, 4.5), r.uniform(1.5, 3.5)};
    case ObjectClass::Buoy: return {0.9, 0.9, 1.6};
    default: return {1.0, 1.0, 1.0};
  }
}

Actor Builder::make_actor(ObjectClass cls, const Path2D& path, const SpeedProfile& motion, const std::string& profile) {
  Actor a;
  a.cls = cls;
  a.semantic = class_semantic(cls);
  a.size = random_size(cls);
  a.parts = default_parts(cls, a.size);
  a.reflectivity = static_cast<float>(cls == ObjectClass::Pedestrian ? traffic_rng.uniform(0.25, 0.45)
                                                                       : traffic_rng.uniform(0.2, 0.6));
  a.path = path;
  a.motion = motion;
  a.z_above_surface = 0.5 * a.size.z();
  a.profile = profile;
  return a;
}

Actor Builder::make_parked(ObjectClass cls, const Vec2& xy, double yaw, const Vec3& size) {
  Actor a;
  a.cls = cls;
  a.semantic = Semantic::ParkedVehicle;
  a.size = size;
  a.parts = default_parts(cls, size);
  a.reflectivity = static_cast<float>(traffic_rng.uniform(0.2, 0.6));
  a.parked = true;
  a.path = Path2D({xy, xy + 0.01 * dir(yaw)});
  a.motion = SpeedProfile::constant(-1e9, 0.0, 0.0, 1e9);
  a.z_above_surface = 0.5 * size.z();
  a.profile = "parked";
  return a;
}

namespace {
constexpr double kCheckDt = 0.02;  // s: fine enough that fast road users cannot pass through each other
constexpr double kMargin = 0.3;    // m between road users (half of it to the ego)
}  // namespace

std::vector<Builder::Footprint> Builder::footprints(const Actor& a) const {
  std::vector<Footprint> f(n_t_);
  for (std::size_t k = 0; k < n_t_; ++k) {
    const ActorState s = a.state(static_cast<double>(k) * kCheckDt, world.scene);
    if (!s.active) continue;
    f[k].active = true;
    f[k].c = s.T_world_actor.translation().head<2>();
    f[k].half = 0.5 * a.size.head<2>() + Vec2::Constant(0.5 * kMargin);
    f[k].yaw = s.T_world_actor.so3().yaw();
  }
  return f;
}

std::size_t Builder::conflict(const std::vector<Footprint>& a, const std::vector<Footprint>& b) const {
  for (std::size_t k = 0; k < n_t_; ++k) {
    if (!a[k].active || !b[k].active) continue;
    if ((a[k].c - b[k].c).norm() > a[k].half.norm() + b[k].half.norm()) continue;
    if (obb_overlap(a[k].c, a[k].half, a[k].yaw, b[k].c, b[k].half, b[k].yaw)) return k;
  }
  return n_t_;
}

bool Builder::add(Actor a) {
  if (world.ego.empty()) throw std::logic_error("Builder::add: set the ego trajectory first");
  if (ego_.empty()) {
    n_t_ = static_cast<std::size_t>(std::ceil(cfg.duration / kCheckDt)) + 1;
    const bool vessel = cfg.scene == SceneKind::Harbour;
    const Vec3 ego_size = vessel ? Vec3(6.0, 3.0, 2.0) : Vec3(4.6, 1.9, 1.6);
    const Vec3 p_lidar_body = cfg.T_lidar_imu().inverse().translation();
    ego_.resize(n_t_);
    for (std::size_t k = 0; k < n_t_; ++k) {
      const SE3 T = world.ego.pose(static_cast<double>(k) * kCheckDt);
      ego_[k].active = true;
      ego_[k].c = (T * Vec3(p_lidar_body.x(), 0.0, 0.0)).head<2>();
      ego_[k].half = 0.5 * ego_size.head<2>();
      ego_[k].yaw = T.so3().yaw();
    }
  }
  auto f = footprints(a);
  if (a.parked) {
    if (conflict(f, ego_) < n_t_) return false;
  } else {
    // Road users that never come near the ego would never be seen.
    const double relevant = cfg.gt_range + 60.0;
    bool near = false;
    for (std::size_t k = 0; k < n_t_ && !near; ++k) near = f[k].active && (f[k].c - ego_[k].c).norm() < relevant;
    if (!near) return false;
    std::size_t first = conflict(f, ego_);
    for (const auto& other : kept_) first = std::min(first, conflict(f, other));
    if (first < n_t_) {
      std::size_t begin = 0;
      while (begin < n_t_ && !f[begin].active) ++begin;
      std::size_t end = first >= 50 ? first - 50 : 0;
      while (end > begin && (f[end].c - ego_[end].c).norm() < 40.0) --end;
      if (end <= begin + 250) return false;  // less than 5 s left: drop it
      a.t_despawn = static_cast<double>(end) * kCheckDt;
      for (std::size_t k = end + 1; k < n_t_; ++k) f[k].active = false;
    }
  }
  kept_.push_back(std::move(f));
  world.actors.push_back(std::move(a));
  return true;
}

void Builder::finish() {
  for (std::size_t i = 0; i < world.actors.size(); ++i) world.actors[i].id = static_cast<int>(i) + 1;
  for (const auto& a : world.actors) {
    if (!a.parked) continue;
    const ActorState s = a.state(0.0, world.scene);
    for (const auto& part : a.parts) {
      box(s.T_world_actor * part.center, 2.0 * part.half_size, s.T_world_actor.so3().yaw(), Semantic::ParkedVehicle,
          a.reflectivity);
    }
  }
  world.scene.build();
}

Path2D rounded_path(const std::vector<Vec2>& corners, double radius) {
  std::vector<Vec2> pts{corners.front()};
  for (std::size_t i = 1; i + 1 < corners.size(); ++i) {
    const Vec2 u = (corners[i] - corners[i - 1]).normalized();
    const Vec2 w = (corners[i + 1] - corners[i]).normalized();
    const double cross = u.x() * w.y() - u.y() * w.x();
    const double theta = std::atan2(cross, u.dot(w));  // signed turning angle
    if (std::abs(theta) > 3.0) throw std::invalid_argument("rounded_path: U-turn at a corner");
    if (std::abs(theta) < 1e-3) {
      pts.push_back(corners[i]);
      continue;
    }
    const double tangent = radius * std::tan(0.5 * std::abs(theta));
    const Vec2 start = corners[i] - tangent * u;
    const double side = theta > 0.0 ? 1.0 : -1.0;
    const Vec2 center = start + side * radius * left(u);
    const double a0 = std::atan2(start.y() - center.y(), start.x() - center.x());
    const int n = std::max(2, static_cast<int>(std::ceil(std::abs(theta) * radius / 0.5)));
    for (int k = 0; k <= n; ++k) {
      const double a = a0 + theta * static_cast<double>(k) / n;
      pts.push_back(center + radius * Vec2(std::cos(a), std::sin(a)));
    }
  }
  pts.push_back(corners.back());
  return Path2D(pts);
}

double closest_s(const Path2D& path, const Vec2& p) {
  double best = 0.0;
  double best_d = std::numeric_limits<double>::infinity();
  for (double s = 0.0; s <= path.length(); s += 0.5) {
    const double d = (path.position(s) - p).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = s;
    }
  }
  return best;
}

Path2D sub_path(const Path2D& path, double s0, double s1) {
  s0 = std::clamp(s0, 0.0, path.length());
  s1 = std::clamp(s1, s0 + 1.0, path.length() + 1.0);
  std::vector<Vec2> pts;
  for (double s = s0; s < s1; s += 0.5) pts.push_back(path.position(s));
  if (s1 > path.length()) {
    // Extend straight beyond the end.
    const double h = path.heading(path.length());
    pts.push_back(path.position(path.length()) + (s1 - path.length()) * dir(h));
  } else {
    pts.push_back(path.position(s1));
  }
  return Path2D(pts);
}

double time_at(const SpeedProfile& motion, double s) {
  double lo = motion.t_begin();
  double hi = motion.t_end();
  if (motion.distance(hi) < s) return hi;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (motion.distance(mid) >= s ? hi : lo) = mid;
  }
  return hi;
}

SpeedLimits ego_limits(const ScenarioConfig& cfg) {
  SpeedLimits l;
  l.cruise = cfg.ego_speed;
  if (cfg.aggressive) {
    l.accel = 3.5;
    l.brake = 6.0;
    l.lateral = 6.0;
  } else {
    l.accel = 1.5;
    l.brake = 2.5;
    l.lateral = 2.5;
  }
  return l;
}

SplineTrajectory ego_trajectory(const ScenarioConfig& cfg, const Scene& scene, const Path2D& path,
                                const SpeedProfile& motion, double knot_dt) {
  Rng rng(stream_seed(cfg.seed, "ego"));
  const Vec3 p_lidar_body = cfg.T_lidar_imu().inverse().translation();
  const bool vessel = cfg.scene == SceneKind::Harbour;
  const auto n = static_cast<std::size_t>(std::ceil((cfg.duration + 1.0) / knot_dt)) + 4;
  std::vector<SplineTrajectory::Sample> samples;
  samples.reserve(n);
  double yaw_prev = 0.0;
  // Wheel positions relative to the body origin: the attitude follows the surface under the
  // wheels (a suspension that filters bumps shorter than the wheelbase).
  const double wheelbase = 2.7;
  const double track = 1.6;
  for (std::size_t j = 0; j < n; ++j) {
    const double tau = (static_cast<double>(j) - 1.0) * knot_dt;
    const double s = motion.distance(tau);
    const Vec2 a = path.position(s - 1.0);
    const Vec2 b = path.position(s + 1.0);
    double yaw = std::atan2(b.y() - a.y(), b.x() - a.x());
    if (j > 0) yaw = yaw_prev + std::remainder(yaw - yaw_prev, 2.0 * kPi);
    yaw_prev = yaw;
    const Vec2 xy = path.position(s);
    SplineTrajectory::Sample q;
    if (vessel) {
      const double level = scene.water ? scene.water->level : 0.0;
      q << xy.x(), xy.y(), level + cfg.mount_height - p_lidar_body.z(), 0.0, 0.0, yaw;
    } else {
      const Vec2 f = dir(yaw);
      const Vec2 l = left(f);
      const Vec2 c = xy + p_lidar_body.x() * f;  // roughly the middle of the car
      const auto h = [&](const Vec2& p) { return scene.surface_height(p.x(), p.y()); };
      const double hf = 0.5 * (h(c + 0.5 * wheelbase * f + 0.5 * track * l) + h(c + 0.5 * wheelbase * f - 0.5 * track * l));
      const double hr = 0.5 * (h(c - 0.5 * wheelbase * f + 0.5 * track * l) + h(c - 0.5 * wheelbase * f - 0.5 * track * l));
      const double hl = 0.5 * (h(c + 0.5 * wheelbase * f + 0.5 * track * l) + h(c - 0.5 * wheelbase * f + 0.5 * track * l));
      const double hrr = 0.5 * (h(c + 0.5 * wheelbase * f - 0.5 * track * l) + h(c - 0.5 * wheelbase * f - 0.5 * track * l));
      const double pitch = -std::atan2(hf - hr, wheelbase);
      const double roll = std::atan2(hl - hrr, track);
      const double z = 0.5 * (hf + hr) + cfg.mount_height - p_lidar_body.z();
      q << xy.x(), xy.y(), z, roll, pitch, yaw;
    }
    samples.push_back(q);
  }
  SplineTrajectory traj(-knot_dt, knot_dt, std::move(samples));
  if (vessel) {
    // Two wave components per channel (a dominant swell and a shorter chop of a third of its
    // amplitude), random phases.
    auto add = [&](SplineTrajectory::Channel c, double amplitude, double period) {
      traj.add_wave(c, {amplitude, period, rng.uniform(0.0, 2.0 * kPi)});
      traj.add_wave(c, {amplitude / 3.0, 0.55 * period, rng.uniform(0.0, 2.0 * kPi)});
    };
    add(SplineTrajectory::Roll, cfg.wave_roll_amplitude * kDeg, cfg.wave_roll_period);
    add(SplineTrajectory::Pitch, cfg.wave_pitch_amplitude * kDeg, cfg.wave_pitch_period);
    add(SplineTrajectory::Z, cfg.wave_heave_amplitude, cfg.wave_heave_period);
    add(SplineTrajectory::Yaw, cfg.wave_yaw_amplitude * kDeg, cfg.wave_yaw_period);
  }
  return traj;
}

}  // namespace liotrack::sim_detail
