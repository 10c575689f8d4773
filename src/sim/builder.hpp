#pragma once
// Private helpers of the scene builders (src/sim/scene_*.cpp): random numbers per stream,
// street furniture, routes with rounded corners, the ego trajectory from a planned path, and
// the removal of road users whose boxes would overlap.

#include <functional>
#include <random>
#include <vector>

#include "liotrack/sim/scenario_config.hpp"
#include "liotrack/sim/world.hpp"

namespace liotrack::sim_detail {

struct Rng {
  std::mt19937_64 gen;
  explicit Rng(std::uint64_t seed) : gen(seed) {}
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(gen); }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }
  int integer(int a, int b) { return std::uniform_int_distribution<int>(a, b)(gen); }
};

/// Unit vector of a heading and its left normal.
inline Vec2 dir(double heading) { return {std::cos(heading), std::sin(heading)}; }
inline Vec2 left(const Vec2& u) { return {-u.y(), u.x()}; }

class Builder {
 public:
  Builder(const ScenarioConfig& config, World& world);

  const ScenarioConfig& cfg;
  World& world;
  Rng scene_rng;
  Rng traffic_rng;

  // Static geometry (bottoms reach below the local surface so that slopes leave no gaps).
  void box(const Vec3& center, const Vec3& size, double yaw, Semantic sem, float refl,
           Semantic top = Semantic::Unknown);
  void grounded_box(const Vec2& xy, const Vec3& size, double yaw, Semantic sem, float refl,
                    Semantic top = Semantic::Unknown);
  void pole(const Vec2& xy, double height, double radius, float refl = 0.5f);
  void sign(const Vec2& xy, double facing);
  void tree(const Vec2& xy);
  void bush(const Vec2& xy, double radius);
  void building(const Vec2& xy, double along, double depth, double height, double yaw);

  /// A road user of a class with a random size, default parts and reflectance (not added yet).
  Actor make_actor(ObjectClass cls, const Path2D& path, const SpeedProfile& motion, const std::string& profile);
  /// A parked object (parked car, moored boat) at a fixed pose (not added yet).
  Actor make_parked(ObjectClass cls, const Vec2& xy, double yaw, const Vec3& size);
  /// Adds an actor unless its box would come closer than 0.3 m (0.15 m for the ego) to the ego,
  /// a parked object or an earlier actor at any time (checked every 0.02 s), or it never comes
  /// within gt_range + 60 m of the ego. A road user that would collide late in its life
  /// instead leaves the scene early, when it is more than 40 m from the ego. The ego
  /// trajectory must be set first. Returns whether it was added.
  bool add(Actor actor);
  bool actor(ObjectClass cls, const Path2D& path, const SpeedProfile& motion, const std::string& profile) {
    return add(make_actor(cls, path, motion, profile));
  }
  bool parked(ObjectClass cls, const Vec2& xy, double yaw, const Vec3& size) {
    return add(make_parked(cls, xy, yaw, size));
  }
  /// Random size of a class (m).
  Vec3 random_size(ObjectClass cls);

  /// Numbers the actors 1..N, bakes the parked ones into the scene and builds the BVH.
  void finish();

 private:
  struct Footprint {
    bool active = false;
    Vec2 c = Vec2::Zero();
    Vec2 half = Vec2::Zero();
    double yaw = 0.0;
  };
  [[nodiscard]] std::vector<Footprint> footprints(const Actor& a) const;
  [[nodiscard]] std::size_t conflict(const std::vector<Footprint>& a, const std::vector<Footprint>& b) const;
  std::vector<Footprint> ego_;
  std::vector<std::vector<Footprint>> kept_;
  std::size_t n_t_ = 0;
};

/// A polyline through `corners` with every interior corner rounded by a circular arc of
/// `radius` (m), sampled every ~0.5 m.
[[nodiscard]] Path2D rounded_path(const std::vector<Vec2>& corners, double radius);

/// Arc length on `path` of the point closest to p (searched every 0.5 m).
[[nodiscard]] double closest_s(const Path2D& path, const Vec2& p);

/// The part of a path between arc lengths s0 and s1.
[[nodiscard]] Path2D sub_path(const Path2D& path, double s0, double s1);

/// The ego (IMU-frame) trajectory following a planned path: knots every `knot_dt` s from
/// -knot_dt to beyond `duration`; z and attitude from the surface under the vehicle (ground
/// gradient), or the water level plus waves for a vessel.
[[nodiscard]] SplineTrajectory ego_trajectory(const ScenarioConfig& cfg, const Scene& scene, const Path2D& path,
                                              const SpeedProfile& motion, double knot_dt);

/// First time at which the profile reaches arc length s (its end time if never).
[[nodiscard]] double time_at(const SpeedProfile& motion, double s);

/// Smooth step 0 -> 1 over [0, 1].
[[nodiscard]] inline double smoothstep(double x) {
  x = x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x);
  return x * x * (3.0 - 2.0 * x);
}

/// Speed limits of the ego from the scenario (aggressive or not).
[[nodiscard]] SpeedLimits ego_limits(const ScenarioConfig& cfg);

// Scene builders (one file each).
void build_urban(Builder& b, bool intersection);
void build_highway(Builder& b);
void build_harbour(Builder& b);

}  // namespace liotrack::sim_detail
