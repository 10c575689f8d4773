#include "liotrack/sim/lidar_model.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "sim_random.hpp"

namespace liotrack {

namespace {


struct RayResult {
  Vec3 p = Vec3::Zero();
  float intensity = 0.0f;
  float time = 0.0f;
  std::int32_t label = kStaticLabel;
  Semantic semantic = Semantic::Unknown;
  bool valid = false;
};

/// An actor that may be seen during the sweep, with a bounding sphere at mid-sweep that covers
/// its motion over the sweep.
struct Candidate {
  const Actor* actor;
  Vec3 center;
  double radius;
};

}  // namespace

std::vector<double> hdl64e_elevations() {
  std::vector<double> e;
  for (int k = 0; k < 32; ++k) e.push_back(-24.33 + 0.5 * k);                 // lower block
  for (int k = 0; k < 32; ++k) e.push_back(-8.33 + (10.33 / 31.0) * k);      // upper block
  return e;
}

void LidarConfig::validate() const {
  require(beams >= 1 && beams <= 256, "lidar.beams", "must be in [1, 256]");
  require(elevations.empty() || static_cast<int>(elevations.size()) == beams, "lidar.elevations",
          "must list one elevation per beam");
  for (double e : elevations) require(std::isfinite(e) && std::abs(e) < 90.0, "lidar.elevations", "must be in (-90, 90) deg");
  require(elevations.size() > 0 || beams == 64, "lidar.elevations", "required unless beams = 64 (HDL-64E table)");
  require(azimuth_steps >= 16 && azimuth_steps <= 20000, "lidar.azimuth_steps", "must be in [16, 20000]");
  require(std::isfinite(max_range) && max_range > 0.0, "lidar.max_range", "must be positive");
  require(std::isfinite(min_range) && min_range >= 0.0 && min_range < max_range, "lidar.min_range",
          "must be in [0, max_range)");
  require(std::isfinite(range_noise) && range_noise >= 0.0, "lidar.range_noise", "must be >= 0");
  require(dropout >= 0.0 && dropout < 1.0, "lidar.dropout", "must be in [0, 1)");
  require(reference_reflectivity > 0.0 && reference_reflectivity <= 1.0, "lidar.reference_reflectivity",
          "must be in (0, 1]");
  require(std::isfinite(intensity_noise) && intensity_noise >= 0.0, "lidar.intensity_noise", "must be >= 0");
  require(water_return_probability >= 0.0 && water_return_probability <= 1.0, "lidar.water_return_probability",
          "must be in [0, 1]");
}

std::vector<double> LidarConfig::elevation_table() const {
  std::vector<double> e = elevations.empty() ? hdl64e_elevations() : elevations;
  std::sort(e.begin(), e.end());
  return e;
}

LidarModel::LidarModel(LidarConfig config) : config_(std::move(config)) {
  config_.validate();
  for (double e : config_.elevation_table()) {
    elevations_.push_back(e * kDeg);
    directions_.emplace_back(std::cos(e * kDeg), 0.0, std::sin(e * kDeg));
  }
}

double LidarModel::column_fraction(int k) const {
  return (static_cast<double>(k) + 0.5) / static_cast<double>(config_.azimuth_steps);
}

double LidarModel::column_azimuth(int k) const {
  // Clockwise from behind: +pi (back) -> +pi/2 (left) -> 0 (front) -> -pi/2 (right).
  return std::numbers::pi - 2.0 * std::numbers::pi * column_fraction(k);
}

PointCloud LidarModel::render(const World& world, const PoseAt& T_world_lidar, double t_begin, double duration,
                              double stamp, std::uint64_t seed) const {
  const int n_cols = config_.azimuth_steps;
  const int n_beams = static_cast<int>(directions_.size());
  // Actors that exist at some time of the sweep.
  std::vector<Candidate> candidates;
  const double t_mid = t_begin + 0.5 * duration;
  for (const auto& a : world.actors) {
    if (a.parked) continue;
    const ActorState s0 = a.state(t_begin, world.scene);
    const ActorState s1 = a.state(t_begin + duration, world.scene);
    if (!s0.active && !s1.active) continue;
    const ActorState sm = a.state(t_mid, world.scene);
    const double travel = std::max(s0.speed, s1.speed) * 0.5 * duration +
                          (s1.T_world_actor.translation() - s0.T_world_actor.translation()).norm();
    candidates.push_back({&a, sm.T_world_actor.translation(), 0.5 * a.size.norm() + travel + 0.2});
  }

  std::vector<RayResult> results(static_cast<std::size_t>(n_cols) * static_cast<std::size_t>(n_beams));
  const double max_r = config_.max_range;
  tbb::parallel_for(tbb::blocked_range<int>(0, n_cols, 16), [&](const tbb::blocked_range<int>& range) {
    std::vector<PosedActor> posed;
    for (int k = range.begin(); k < range.end(); ++k) {
      std::mt19937_64 rng(stream_seed(seed, static_cast<std::uint64_t>(k)));
      std::uniform_real_distribution<double> uni(0.0, 1.0);
      std::normal_distribution<double> gauss(0.0, 1.0);
      const double t = t_begin + column_fraction(k) * duration;
      const SE3 T = T_world_lidar(t);
      const Vec3 o = T.translation();
      const SO3 R_lw = T.so3().inverse();
      const double az = column_azimuth(k);
      const double ca = std::cos(az);
      const double sa = std::sin(az);
      posed.clear();
      for (const auto& c : candidates) {
        const Vec3 p = R_lw * (c.center - o);
        const double h = std::hypot(p.x(), p.y());
        bool near = h <= c.radius + 0.1;
        if (!near) {
          const double half_angle = std::asin(std::min(1.0, c.radius / h));
          double diff = std::atan2(p.y(), p.x()) - az;
          diff = std::atan2(std::sin(diff), std::cos(diff));
          near = std::abs(diff) <= half_angle + 0.01;
        }
        if (!near) continue;
        const ActorState s = c.actor->state(t, world.scene);
        if (s.active) posed.push_back({c.actor, s});
      }
      for (int b = 0; b < n_beams; ++b) {
        const double u_drop = uni(rng);
        const double n_range = gauss(rng);
        const double n_int = gauss(rng);
        const double u_water = uni(rng);
        const Vec3& d0 = directions_[static_cast<std::size_t>(b)];
        const Vec3 d_l(d0.x() * ca, d0.x() * sa, d0.z());
        bool blocked = false;
        for (const auto& b : world.self_occlusion) {
          blocked = blocked || intersect_box(0.5 * b.size, -b.center, d_l, max_r).has_value();
        }
        if (blocked) continue;
        const Vec3 d_w = T.so3() * d_l;
        const auto hit = world.cast(o, d_w, max_r, posed);
        if (!hit) continue;
        if (hit->semantic == Semantic::Water && u_water >= config_.water_return_probability) continue;
        const double cos_inc = std::abs(hit->normal.dot(d_w));
        const double rho_eff = hit->reflectivity * (0.5 + 0.5 * cos_inc);
        const double r_limit = max_r * std::sqrt(std::min(1.0, rho_eff / config_.reference_reflectivity));
        if (hit->semantic != Semantic::Water && hit->t > r_limit) continue;
        if (u_drop < config_.dropout) continue;
        const double r = hit->t + config_.range_noise * n_range;
        if (r < config_.min_range || r > max_r) continue;
        RayResult& out = results[static_cast<std::size_t>(k) * static_cast<std::size_t>(n_beams) +
                                 static_cast<std::size_t>(b)];
        out.p = r * d_l;
        out.intensity = static_cast<float>(std::clamp(rho_eff + config_.intensity_noise * n_int, 0.0, 1.0));
        out.time = static_cast<float>(t - stamp);
        out.label = hit->label;
        out.semantic = hit->semantic;
        out.valid = true;
      }
    }
  });

  PointCloud cloud;
  std::size_t n = 0;
  for (const auto& r : results) n += r.valid ? 1 : 0;
  cloud.reserve(n);
  cloud.intensity.reserve(n);
  cloud.time.reserve(n);
  cloud.ring.reserve(n);
  cloud.label.reserve(n);
  cloud.semantic.reserve(n);
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    if (!r.valid) continue;
    cloud.points.push_back(r.p);
    cloud.intensity.push_back(r.intensity);
    cloud.time.push_back(r.time);
    cloud.ring.push_back(static_cast<std::uint16_t>(i % static_cast<std::size_t>(n_beams)));
    cloud.label.push_back(r.label);
    cloud.semantic.push_back(r.semantic);
  }
  return cloud;
}

}  // namespace liotrack
