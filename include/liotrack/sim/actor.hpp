#pragma once
// Simulated road users and vessels: a rigid set of boxes moving along a planar path with a
// speed profile. Ids are stable over the whole sequence (1, 2, ...). Parked actors never move;
// their boxes are baked into the static scene (their points are static, labelled
// kStaticLabel), but they are objects with ids in the ground truth and for the detector.

#include <string>
#include <vector>

#include "liotrack/io/object.hpp"
#include "liotrack/sim/path.hpp"
#include "liotrack/sim/scene.hpp"
#include "liotrack/sim/spline_trajectory.hpp"

namespace liotrack {

/// One box of an actor, in the actor frame (origin = centre of the actor's bounding box,
/// x forward, z up).
struct ActorPart {
  Vec3 center = Vec3::Zero();
  Vec3 half_size = Vec3::Constant(0.5);
};

/// An actor at one time.
struct ActorState {
  bool active = false;          ///< exists at this time (between spawn and end of its path)
  SE3 T_world_actor;            ///< upright: yaw only
  Vec3 velocity = Vec3::Zero(); ///< m/s, world
  double speed = 0.0;           ///< m/s along the path
};

struct Actor {
  int id = 0;                   ///< >= 1, stable over the sequence
  ObjectClass cls = ObjectClass::Car;
  Semantic semantic = Semantic::Vehicle;
  Vec3 size = Vec3(4.2, 1.8, 1.5);  ///< m, (l, w, h) of the bounding box of the parts
  std::vector<ActorPart> parts;
  float reflectivity = 0.35f;
  bool parked = false;          ///< static object (parked car, moored boat)
  bool persistent_flip = false; ///< the detector keeps confusing its heading (seed 000, Fig. 5)
  std::string profile;          ///< motion profile name (for the docs/tests: "oncoming", ...)

  Path2D path;
  SpeedProfile motion;          ///< s(t) along path
  double t_spawn = -1e9;        ///< s, active from here ...
  double t_despawn = 1e9;       ///< s, ... to here (also inactive beyond the path's end)
  double z_above_surface = 0.75;///< m, box centre above the ground / water
  Sinusoid heave;               ///< vertical bobbing (boats, buoys)

  /// Pose at time t; `scene` gives the surface height under the actor.
  [[nodiscard]] ActorState state(double t, const Scene& scene) const;
  /// Ground-truth box in the world at a state.
  [[nodiscard]] Box3 box(const ActorState& s) const { return Box3::from_pose(s.T_world_actor, size); }
  /// Closest hit of a world ray with the actor's parts at a state.
  [[nodiscard]] std::optional<Hit> intersect(const ActorState& s, const Vec3& o, const Vec3& d,
                                             double t_max) const;
};

/// The parts of a typical vehicle of the class (body + cabin for cars and vans, one box for
/// others), scaled to `size`.
[[nodiscard]] std::vector<ActorPart> default_parts(ObjectClass cls, const Vec3& size);

}  // namespace liotrack
