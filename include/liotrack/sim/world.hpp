#pragma once
// The simulated reality of one scenario: the static scene, the actors and the ego's
// continuous-time trajectory (T_world_imu; the IMU frame is the vehicle body, x forward,
// y left, z up). Sensors observe it; nothing in it depends on a sensor.

#include <span>
#include <string>
#include <vector>

#include "liotrack/sim/actor.hpp"
#include "liotrack/sim/scene.hpp"
#include "liotrack/sim/spline_trajectory.hpp"

namespace liotrack {

/// An actor with its state at the time of a ray.
struct PosedActor {
  const Actor* actor = nullptr;
  ActorState state;
};

class World {
 public:
  Scene scene;
  std::vector<Actor> actors;   ///< actors[i].id == i + 1
  SplineTrajectory ego;        ///< T_world_imu(t)
  std::string name;            ///< scene name
  /// The ego platform in the LiDAR frame (car body, vessel hull): rays into it give no return,
  /// as self-returns are filtered in recorded data (KITTI's roof mount shadows the near ground).
  std::vector<Box3> self_occlusion;

  /// The moving (non-parked) actors active at time t, with their states.
  [[nodiscard]] std::vector<PosedActor> dynamic_at(double t) const;

  /// Closest hit among the static scene and the given posed actors, for t in (0, t_max).
  [[nodiscard]] std::optional<Hit> cast(const Vec3& o, const Vec3& d, double t_max,
                                        std::span<const PosedActor> dynamic) const;

  /// Fraction (0..1) of 9 sample points inside the target's box that a ray from `origin`
  /// reaches without hitting anything else first: the occlusion estimate of the camera and
  /// detector models. `dynamic` holds the other actors at the same time (the target is skipped).
  [[nodiscard]] double visible_fraction(const Vec3& origin, const Actor& target, const ActorState& state,
                                        std::span<const PosedActor> dynamic) const;
};

}  // namespace liotrack
