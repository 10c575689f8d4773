#pragma once
// The static scene the ray caster renders: primitives (oriented boxes, vertical cylinders,
// foliage volumes), an analytic height-field ground and an optional water surface.
//
// Foliage ("randomly perforated volume"): an ellipsoid filled with cubic voxels on a world
// grid, each occupied with probability `fill` by a hash of its integer coordinates and the
// scene seed. Rays pass through the holes, and a hit lands on the face of an occupied voxel,
// so a tree is the same solid from every viewpoint (a static point stays static).
//
// Ground: z = z0 + slope . (x, y) + sum_k a_k sin(k_k . (x, y) + phase_k); a ray is marched
// only inside the band where the bumps can be (|z - plane| <= sum |a_k|) and the crossing is
// refined by bisection.

#include <cstdint>
#include <optional>
#include <vector>

#include "liotrack/geometry/point_cloud.hpp"
#include "liotrack/sim/bvh.hpp"

namespace liotrack {

enum class PrimitiveKind : std::uint8_t { Box, Cylinder, Foliage };

struct Primitive {
  PrimitiveKind kind = PrimitiveKind::Box;
  Vec3 center = Vec3::Zero();       ///< m, world
  Vec3 half_size = Vec3::Ones();    ///< m; cylinder: (radius, radius, half height); foliage: semi-axes
  double yaw = 0.0;                 ///< rad, boxes only
  Semantic semantic = Semantic::Unknown;
  Semantic top_semantic = Semantic::Unknown;  ///< class of a box's top face; Unknown = semantic
  float reflectivity = 0.3f;        ///< [0, 1], diffuse reflectance at the LiDAR wavelength
  float fill = 0.5f;                ///< foliage: probability that a voxel is occupied
  float voxel = 0.25f;              ///< foliage: voxel edge (m)
};

/// A ray-surface intersection.
struct Hit {
  double t = 0.0;                   ///< m along the (unit) ray direction
  Vec3 normal = Vec3::UnitZ();      ///< unit, world
  Semantic semantic = Semantic::Unknown;
  float reflectivity = 0.3f;
  std::int32_t label = kStaticLabel;
  int actor = -1;                   ///< index of the dynamic actor hit, -1 for static geometry
};

/// Axis-aligned bounds of a primitive.
[[nodiscard]] Aabb bounds(const Primitive& p);
/// Closest hit of the ray o + t d (|d| = 1) with p for t in (0, t_max).
[[nodiscard]] std::optional<Hit> intersect(const Primitive& p, const Vec3& o, const Vec3& d,
                                           double t_max, std::uint64_t seed);
/// Ray against an axis-aligned box [-half, half] in its own frame; t and the outward normal.
[[nodiscard]] std::optional<std::pair<double, Vec3>> intersect_box(const Vec3& half, const Vec3& o,
                                                                   const Vec3& d, double t_max);

struct GroundWave {
  double amplitude = 0.0;           ///< m
  Vec2 k = Vec2::Zero();            ///< rad/m, wave vector
  double phase = 0.0;               ///< rad
};

struct GroundModel {
  double z0 = 0.0;                  ///< m, height at the origin
  Vec2 slope = Vec2::Zero();        ///< dz/dx, dz/dy
  std::vector<GroundWave> waves;    ///< small bumps
  float reflectivity = 0.2f;

  [[nodiscard]] double height(double x, double y) const;
  [[nodiscard]] Vec2 gradient(double x, double y) const;
  [[nodiscard]] double bump_bound() const;
  [[nodiscard]] std::optional<Hit> intersect(const Vec3& o, const Vec3& d, double t_max) const;
};

struct WaterModel {
  double level = 0.0;               ///< m
  float reflectivity = 0.02f;
};

class Scene {
 public:
  std::vector<Primitive> primitives;
  std::optional<GroundModel> ground;
  std::optional<WaterModel> water;
  std::uint64_t seed = 0;           ///< foliage occupancy

  /// Builds the BVH; call after the last primitive is added.
  void build();
  /// Closest static hit for t in (0, t_max).
  [[nodiscard]] std::optional<Hit> cast(const Vec3& o, const Vec3& d, double t_max) const;
  /// The same by testing every primitive (reference for tests).
  [[nodiscard]] std::optional<Hit> cast_brute_force(const Vec3& o, const Vec3& d, double t_max) const;
  /// Ground height at (x, y): the ground model, else the water level, else 0.
  [[nodiscard]] double surface_height(double x, double y) const;
  [[nodiscard]] const Bvh& bvh() const { return bvh_; }

 private:
  [[nodiscard]] std::optional<Hit> cast_surfaces(const Vec3& o, const Vec3& d, double t_max) const;
  Bvh bvh_;
};

}  // namespace liotrack
