// The intersection scenario: the ego waits in a queue boxed in by large vehicles that start
// slowly around it (docs/simulator.md, "intersection"): the queues exist and start while the
// ego waits, with creeping accelerations; nobody overlaps; moving objects fill most of the
// sweep while the ego waits.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "liotrack/sim/simulator.hpp"
#include "liotrack/sim/world_builder.hpp"
#include "overlap_check.hpp"

namespace liotrack {
namespace {

/// Position of an actor relative to the ego at time t: along the ego's heading, to its left.
Vec2 relative_to_ego(const World& w, const Actor& a, double t, const ScenarioConfig& c) {
  const SE3 T_world_lidar = w.ego.pose(t) * c.T_lidar_imu().inverse();
  const ActorState s = a.state(t, w.scene);
  const Vec3 p = T_world_lidar.inverse() * s.T_world_actor.translation();
  return p.head<2>();
}

/// First time the actor's speed exceeds v (s), or +inf.
double start_time(const Actor& a, const Scene& scene, double v, double t_max) {
  for (double t = 0.0; t <= t_max; t += 0.01) {
    if (a.state(t, scene).speed > v) return t;
  }
  return INFINITY;
}

TEST(Intersection, QueuesAroundTheEgoStartSlowlyWhileItWaits) {
  const ScenarioConfig c = scenario_preset(SceneKind::Intersection);
  const World w = build_world(c);
  const double wait = c.ego_stop_duration;
  std::map<std::string, int> profiles;
  for (const auto& a : w.actors) ++profiles[a.profile];
  // Every queue vehicle was kept: 1 ahead, 3 in the left-turn lane, 2 in the right lane,
  // 2 behind the ego.
  EXPECT_EQ(profiles["queue_straight"], 1);
  EXPECT_EQ(profiles["queue_left"], 3);
  EXPECT_EQ(profiles["queue_right"], 2);
  EXPECT_EQ(profiles["queue_follow"], 2);
  EXPECT_GE(profiles["stop_and_go"], 3);  // the oncoming queue
  EXPECT_GE(profiles["crossing"] + profiles["turning"], 4);
  // Pedestrians on the crosswalk in front of the queue during the wait, and the cyclist.
  int walkers = 0;
  int cyclists = 0;
  const Vec3 p_lidar = c.T_lidar_imu().inverse().translation();
  for (const auto& a : w.actors) {
    bool near = false;
    for (double t = 0.0; t < wait && !near; t += 0.5) {
      const ActorState s = a.state(t, w.scene);
      near = s.active && s.speed > 0.5 && (s.T_world_actor.translation() - w.ego.pose(t) * p_lidar).norm() < 40.0;
    }
    walkers += near && a.cls == ObjectClass::Pedestrian ? 1 : 0;
    cyclists += near && a.cls == ObjectClass::Cyclist ? 1 : 0;
  }
  std::printf("profiles:");
  for (const auto& [name, k] : profiles) std::printf(" %s %d", name.c_str(), k);
  std::printf("; walking near the ego while it waits: %d pedestrians, %d cyclists\n", walkers, cyclists);
  EXPECT_GE(walkers, 4);
  EXPECT_GE(cyclists, 1);
  int left = 0;
  int right = 0;
  double longest_right = 0.0;
  for (const auto& a : w.actors) {
    if (a.profile.rfind("queue", 0) != 0) continue;
    const Vec2 rel = relative_to_ego(w, a, 1.0, c);
    // Large vehicles beside the LiDAR in the adjacent lanes (2-4 m sideways, their length
    // reaching within 3 m of the LiDAR along the road).
    if (std::abs(rel.y()) < 4.0 && std::abs(rel.y()) > 2.0 && std::abs(rel.x()) < 0.5 * a.size.x() + 3.0 &&
        a.size.z() > 1.8) {
      (rel.y() > 0.0 ? left : right) += 1;
      if (rel.y() < 0.0) longest_right = std::max(longest_right, a.size.x());
    }
    // Creeping start from standstill: stationary for the first second, then 0.5-1.5 m/s^2.
    EXPECT_LT(a.state(0.5, w.scene).speed, 1e-9) << a.id;
    const double t0 = start_time(a, w.scene, 1e-3, c.duration);
    ASSERT_LT(t0, c.duration) << a.id;
    const double accel = (a.state(t0 + 1.0, w.scene).speed - a.state(t0, w.scene).speed) / 1.0;
    EXPECT_GE(accel, 0.5) << a.id << " " << a.profile;
    EXPECT_LE(accel, 1.5) << a.id << " " << a.profile;
    // The ones around and ahead of the ego move off while it still waits.
    if (a.profile != "queue_follow") {
      EXPECT_LT(t0, wait) << a.id << " " << a.profile;
    }
  }
  EXPECT_GE(left, 1);
  EXPECT_GE(right, 1);
  EXPECT_GE(longest_right, 11.5);  // the bus at its stop
  // The ego: waits, then drives on behind the truck.
  EXPECT_LT(w.ego.state(wait - 0.5).velocity.norm(), 1e-6);
  EXPECT_GT(w.ego.state(wait + 5.0).velocity.norm(), 2.0);
}

TEST(Intersection, NoRoadUsersOverlapAroundTheQueue) {
  // Brute force between the builder's 0.02 s samples, over the wait and the start (the
  // scenario-wide check is in scenario_test): no two active boxes overlap by more than 0.1 m.
  const ScenarioConfig c = scenario_preset(SceneKind::Intersection);
  const World w = build_world(c);
  liotrack::testing::expect_no_overlaps(w, 0.007, c.ego_stop_duration + 15.0, 0.1);
}

TEST(Intersection, MovingObjectsFillMostOfTheSweepWhileTheEgoWaits) {
  // A quarter of the HDL-64E columns (the share does not depend on the azimuth resolution).
  ScenarioConfig c = scenario_preset(SceneKind::Intersection);
  c.lidar.azimuth_steps /= 4;
  c.duration = 20.0;
  const Simulator sim(c);
  std::vector<double> share;
  for (std::size_t i = 5; i + 1 < static_cast<std::size_t>(c.ego_stop_duration * c.rate); i += 10) {
    const Frame f = sim.frame(i);
    std::size_t dynamic = 0;
    for (const auto l : f.cloud.label) dynamic += l != kStaticLabel ? 1 : 0;
    share.push_back(static_cast<double>(dynamic) / static_cast<double>(f.cloud.size()));
  }
  std::sort(share.begin(), share.end());
  const double median = share[share.size() / 2];
  std::printf("dynamic share while waiting: min %.3f median %.3f max %.3f (%zu sweeps)\n", share.front(), median,
              share.back(), share.size());
  // Measured (seed 1): min 0.503, median 0.747, max 0.748; the bounds leave a margin of ~0.1.
  EXPECT_GT(median, 0.65);
  EXPECT_GT(share.back(), 0.65);
  EXPECT_GT(share.front(), 0.4);  // even as the left-turn lane empties
}

}  // namespace
}  // namespace liotrack
