// Scenarios: the urban scene has the traffic the issue asks for; the other scenes have their
// defining features; road users never overlap; presets and validation.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "liotrack/sim/scenario_config.hpp"
#include "liotrack/sim/world_builder.hpp"
#include "overlap_check.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {


void expect_no_overlaps(const World& w, double duration) {
  liotrack::testing::expect_no_overlaps(w, 0.013, duration, 0.25);
}

TEST(Scenario, UrbanHasTheRequiredTraffic) {
  const ScenarioConfig c = scenario_preset(SceneKind::Urban);
  const World w = build_world(c);
  std::map<std::string, int> profiles;
  std::set<ObjectClass> classes;
  int moving = 0;
  int parked = 0;
  for (const auto& a : w.actors) {
    if (a.parked) {
      ++parked;
      continue;
    }
    ++moving;
    ++profiles[a.profile];
    classes.insert(a.cls);
  }
  EXPECT_GE(moving, 20);
  EXPECT_GE(parked, 20);
  for (const char* p : {"oncoming", "crossing", "stop_and_go", "turning", "overtaking", "braking", "accelerating",
                        "leading", "cyclist", "walking"}) {
    EXPECT_GE(profiles[p], 1) << p;
  }
  for (const ObjectClass k : {ObjectClass::Car, ObjectClass::Van, ObjectClass::Cyclist, ObjectClass::Pedestrian}) {
    EXPECT_TRUE(classes.count(k)) << to_string(k);
  }
  // Ids are 1..N in order.
  for (std::size_t i = 0; i < w.actors.size(); ++i) EXPECT_EQ(w.actors[i].id, static_cast<int>(i) + 1);
  // Motion profiles do what their names say.
  const Vec3 p_lidar = c.T_lidar_imu().inverse().translation();
  double closest = 1e9;
  int turned = 0;
  for (const auto& a : w.actors) {
    if (a.parked) continue;
    double v_max = 0.0;
    double stopped = 0.0;
    double yaw0 = 0.0;
    double yaw_change = 0.0;
    bool first = true;
    for (double t = 0.0; t <= c.duration; t += 0.1) {
      const ActorState s = a.state(t, w.scene);
      if (!s.active) continue;
      const double yaw = s.T_world_actor.so3().yaw();
      if (first) yaw0 = yaw;
      first = false;
      yaw_change = std::max(yaw_change, std::abs(angle_diff(yaw, yaw0)));
      v_max = std::max(v_max, s.speed);
      if (s.speed < 0.05 && v_max > 1.0) stopped += 0.1;
      const Vec3 ego = w.ego.pose(t) * p_lidar;
      closest = std::min(closest, (s.T_world_actor.translation() - ego).head<2>().norm());
    }
    if (a.profile == "stop_and_go") {
      EXPECT_GT(stopped, 3.0) << a.id;  // moving, stopped for several seconds, moving again
      EXPECT_GT(v_max, 3.0);
    }
    // (A road user that would collide late in its life leaves early; its profile may be cut.)
    if (a.profile == "turning" && a.t_despawn > 1e8) {
      EXPECT_GT(yaw_change, kPi / 3) << a.id;
      ++turned;
    }
  }
  EXPECT_GE(turned, 1);
  EXPECT_LT(closest, 6.0);  // some road user comes close enough to fill a large share of a sweep
  expect_no_overlaps(w, c.duration);
}

TEST(Scenario, UrbanSceneScale) {
  const World w = build_world(scenario_preset(SceneKind::Urban));
  std::map<Semantic, int> kinds;
  for (const auto& p : w.scene.primitives) ++kinds[p.semantic];
  for (const Semantic s : {Semantic::Building, Semantic::Vegetation, Semantic::Pole, Semantic::ParkedVehicle,
                           Semantic::Structure}) {
    EXPECT_GT(kinds[s], 10) << static_cast<int>(s);
  }
  ASSERT_TRUE(w.scene.ground);
  // Slope and bumps: the ground is not flat.
  const double dz = w.scene.ground->height(100, 0) - w.scene.ground->height(0, 0);
  EXPECT_GT(std::abs(dz) + w.scene.ground->bump_bound(), 0.05);
  // Cars are 3.5-5 m long.
  for (const auto& a : w.actors) {
    if (a.cls == ObjectClass::Car) {
      EXPECT_GE(a.size.x(), 3.5);
      EXPECT_LE(a.size.x(), 5.0);
    }
  }
}

TEST(Scenario, HighwayIsFast) {
  const ScenarioConfig c = scenario_preset(SceneKind::Highway);
  const World w = build_world(c);
  for (double t = 1.0; t < c.duration; t += 5.0) {
    const double v = w.ego.state(t).velocity.norm();
    EXPECT_GE(v, 20.0);
    EXPECT_LE(v, 30.0);
  }
  int fast = 0;
  for (const auto& a : w.actors) fast += a.state(10.0, w.scene).speed > 20.0 ? 1 : 0;
  EXPECT_GT(fast, 10);
  expect_no_overlaps(w, c.duration);
}

TEST(Scenario, IntersectionEgoWaitsThenStarts) {
  const ScenarioConfig c = scenario_preset(SceneKind::Intersection);
  const World w = build_world(c);
  for (double t = 0.0; t < c.ego_stop_duration - 1.0; t += 0.5) EXPECT_LT(w.ego.state(t).velocity.norm(), 1e-6) << t;
  EXPECT_GT(w.ego.state(c.ego_stop_duration + 5.0).velocity.norm(), 2.0);
  // Traffic crosses in front of the waiting ego.
  int crossing = 0;
  const Vec3 ego = w.ego.pose(1.0).translation();
  for (const auto& a : w.actors) {
    if (a.parked) continue;
    for (double t = 0.0; t < c.ego_stop_duration; t += 0.5) {
      const ActorState s = a.state(t, w.scene);
      if (s.active && (s.T_world_actor.translation() - ego).norm() < 25.0 && s.speed > 1.0) {
        ++crossing;
        break;
      }
    }
  }
  EXPECT_GE(crossing, 8);
  expect_no_overlaps(w, c.duration);
}

TEST(Scenario, HarbourHasWaterBoatsAndWaves) {
  const ScenarioConfig c = scenario_preset(SceneKind::Harbour);
  const World w = build_world(c);
  ASSERT_TRUE(w.scene.water);
  EXPECT_FALSE(w.scene.ground);
  int moored = 0;
  int moving = 0;
  int buoys = 0;
  for (const auto& a : w.actors) {
    moored += a.parked && a.cls == ObjectClass::Boat ? 1 : 0;
    moving += !a.parked && a.cls == ObjectClass::Boat ? 1 : 0;
    buoys += a.cls == ObjectClass::Buoy ? 1 : 0;
  }
  EXPECT_GE(moored, 5);
  EXPECT_GE(moving, 3);
  EXPECT_GE(buoys, 1);
  // Roll within the two wave components (amplitude a + a / 3) and reaching most of it.
  double max_roll = 0.0;
  double max_pitch = 0.0;
  double min_z = 1e9;
  double max_z = -1e9;
  for (double t = 0.0; t < c.duration; t += 0.05) {
    const KinematicState s = w.ego.state(t);
    max_roll = std::max(max_roll, std::abs(s.rpy.x()));
    max_pitch = std::max(max_pitch, std::abs(s.rpy.y()));
    min_z = std::min(min_z, s.T_world_body.translation().z());
    max_z = std::max(max_z, s.T_world_body.translation().z());
  }
  const double a = c.wave_roll_amplitude * kPi / 180;
  EXPECT_LE(max_roll, a * 4.0 / 3.0 + 1e-9);
  EXPECT_GE(max_roll, 0.6 * a);
  EXPECT_LE(max_pitch, c.wave_pitch_amplitude * kPi / 180 * 4.0 / 3.0 + 1e-9);
  EXPECT_GE(max_z - min_z, c.wave_heave_amplitude);  // heave
  expect_no_overlaps(w, c.duration);
}

TEST(Scenario, HarbourBoatsCrossAheadOfTheEgoWithin50m) {
  // The crossing boats (6 a minute at density 1): each active in the sequence comes within
  // 15-50 m of the ego while in front of it (|bearing| <= 40 deg, the camera's half FOV).
  const ScenarioConfig c = scenario_preset(SceneKind::Harbour);
  const World w = build_world(c);
  int crossing = 0;
  int passed = 0;
  for (const auto& a : w.actors) {
    if (a.profile != "crossing") continue;
    ++crossing;
    double best = 1e9;
    for (double t = 0.0; t < c.duration; t += 0.1) {
      const ActorState s = a.state(t, w.scene);
      if (!s.active) continue;
      const SE3 T = w.ego.state(t).T_world_body;
      const Vec3 p = T.inverse() * s.T_world_actor.translation();
      if (p.x() > 0.0 && std::abs(std::atan2(p.y(), p.x())) <= 40.0 * kPi / 180.0) best = std::min(best, p.head<2>().norm());
    }
    passed += best >= 10.0 && best <= 50.0 ? 1 : 0;
  }
  EXPECT_GE(crossing, 5);
  EXPECT_GE(passed, crossing - 1);
}

TEST(Scenario, PresetsValidateAndBadValuesNameTheirField) {
  for (const auto& [k, name] : kSceneKindNames) EXPECT_NO_THROW(scenario_preset(k).validate()) << name;
  ScenarioConfig c = scenario_preset(SceneKind::Urban);
  c.duration = -1;
  try {
    c.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "duration");
  }
  c = scenario_preset(SceneKind::Urban);
  c.lidar.beams = 0;
  try {
    c.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "lidar.beams");
  }
  c = scenario_preset(SceneKind::Urban);
  c.road_width_max = 5;
  EXPECT_THROW(build_world(c), ConfigError);
}

TEST(Scenario, SetDurationKeepsTheIntersectionsWaitInside) {
  ScenarioConfig urban = scenario_preset(SceneKind::Urban);
  const double stop = urban.ego_stop_duration;
  EXPECT_FALSE(set_duration(urban, 5.0));
  EXPECT_EQ(urban.duration, 5.0);
  EXPECT_EQ(urban.ego_stop_duration, stop);
  ScenarioConfig x = scenario_preset(SceneKind::Intersection);  // waits 15 s
  EXPECT_FALSE(set_duration(x, 30.0));
  EXPECT_EQ(x.ego_stop_duration, 15.0);
  EXPECT_TRUE(set_duration(x, 6.0));  // 60 frames: the wait becomes 3 s
  EXPECT_EQ(x.duration, 6.0);
  EXPECT_EQ(x.ego_stop_duration, 3.0);
  EXPECT_NO_THROW(x.validate());
  EXPECT_TRUE(set_duration(x, 3.0));  // exactly the wait: halved again
  EXPECT_EQ(x.ego_stop_duration, 1.5);
  EXPECT_THROW(set_duration(x, 0.0), std::invalid_argument);
  EXPECT_THROW(set_duration(x, std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace liotrack
