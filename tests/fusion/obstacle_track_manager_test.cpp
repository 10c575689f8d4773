#include "liotrack/fusion/obstacle_track_manager.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <set>

#include "testing/testing.hpp"

namespace liotrack {
namespace {


ObstacleMeasurement meas_at(const Vec2& p, double heading = 0.0, ObjectClass cls = ObjectClass::Car,
                            double length = 4.0, double width = 1.8) {
  ObstacleMeasurement m;
  m.cls = cls;
  m.visible = {p, heading, length, width};
  m.completed.center = p;
  m.completed.heading = heading;
  m.completed.length = m.completed.visible_length = length;
  m.completed.width = m.completed.visible_width = width;
  return m;
}

const Obstacle* find(const std::vector<Obstacle>& obs, int id) {
  for (const Obstacle& o : obs) {
    if (o.id == id) return &o;
  }
  return nullptr;
}

TEST(ObstacleTrackManager, BirthCoastingDeathAndIdsNeverReused) {
  ObstacleTrackManagerConfig cfg;
  cfg.min_hits = 3;
  cfg.max_misses = 5;
  ObstacleTrackManager mgr(cfg);
  const Vec2 v(2.0, 0.0);
  auto pos = [&](int k) -> Vec2 { return Vec2(10.0, 3.0) + 0.1 * k * v; };
  int k = 0;
  EXPECT_TRUE(mgr.step(0.1 * k, {meas_at(pos(k))}).empty());  // tentative: not reported
  ++k;
  EXPECT_TRUE(mgr.step(0.1 * k, {meas_at(pos(k))}).empty());
  ++k;
  auto out = mgr.step(0.1 * k, {meas_at(pos(k))});
  ASSERT_EQ(out.size(), 1u);
  const int id = out[0].id;
  EXPECT_EQ(id, 1);
  EXPECT_EQ(out[0].state, TrackState::Confirmed);
  for (++k; k < 10; ++k) out = mgr.step(0.1 * k, {meas_at(pos(k))});
  // A 3-frame gap: coasting, same id afterwards.
  for (int gap = 0; gap < 3; ++gap, ++k) {
    out = mgr.step(0.1 * k, {});
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].state, TrackState::Coasting);
    EXPECT_EQ(out[0].detection_index, -1);
  }
  out = mgr.step(0.1 * k, {meas_at(pos(k))});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].id, id);
  EXPECT_EQ(out[0].state, TrackState::Confirmed);
  // Six misses (> max_misses = 5): deleted.
  for (int gap = 0; gap < 6; ++gap) out = mgr.step(0.1 * (++k), {});
  EXPECT_TRUE(out.empty());
  // The object comes back: a new track with a new id.
  for (int j = 0; j < 3; ++j) out = mgr.step(0.1 * (++k), {meas_at(pos(k))});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].id, id + 1);
  // History of the first track: confirmed at its third sample, includes the two tentative ones.
  const auto& h = mgr.histories().at(id);
  EXPECT_EQ(h.samples.front().t, 0.0);
  EXPECT_EQ(h.samples.size(), 10u + 3u + 1u + 5u);  // measured 10, coasted 3, measured 1, coasted 5
}

TEST(ObstacleTrackManager, FalsePositiveNeverReportedAndClassGate) {
  ObstacleTrackManager mgr;
  EXPECT_TRUE(mgr.step(0.0, {meas_at({5, 5})}).empty());
  EXPECT_TRUE(mgr.step(0.1, {}).empty());  // the tentative track dies at its first miss
  EXPECT_TRUE(mgr.tracks().empty());
  // A pedestrian next to a car track is not associated with it.
  for (int k = 2; k < 6; ++k) (void)mgr.step(0.1 * k, {meas_at({20, 0})});
  const auto out = mgr.step(0.6, {meas_at({20.3, 0}, 0.0, ObjectClass::Pedestrian, 0.8, 0.6)});
  ASSERT_EQ(out.size(), 1u);                   // the car coasts; the pedestrian is tentative
  EXPECT_EQ(out[0].cls, ObjectClass::Car);
  EXPECT_EQ(out[0].state, TrackState::Coasting);
  EXPECT_EQ(mgr.tracks().size(), 2u);
}

TEST(ObstacleTrackManager, CrossingTargetsKeepTheirIds) {
  ObstacleTrackManager mgr;
  std::normal_distribution<double> noise(0.0, 0.1);
  std::set<int> ids_a;
  std::set<int> ids_b;
  for (int k = 0; k < 60; ++k) {
    const double t = 0.1 * k;
    const Vec2 a(10.0 + 4.0 * t, 0.0);       // +x at 4 m/s
    const Vec2 b(22.0 - 4.0 * t, 1.0);       // -x at 4 m/s, 1 m beside: they pass at t = 1.5 s
    const auto ma = meas_at(a + Vec2(noise(testing::rng()), noise(testing::rng())));
    const auto mb = meas_at(b + Vec2(noise(testing::rng()), noise(testing::rng())));
    const auto out = mgr.step(t, k % 2 ? std::vector{ma, mb} : std::vector{mb, ma});
    for (const Obstacle& o : out) {
      if (o.state != TrackState::Confirmed) continue;
      ((o.position - a).norm() < (o.position - b).norm() ? ids_a : ids_b).insert(o.id);
    }
  }
  EXPECT_EQ(ids_a.size(), 1u);
  EXPECT_EQ(ids_b.size(), 1u);
  EXPECT_NE(*ids_a.begin(), *ids_b.begin());
}

TEST(ObstacleTrackManager, MotionStateAndHeadingFromCourse) {
  ObstacleTrackManager mgr;
  std::normal_distribution<double> noise(0.0, 0.15);
  int moving_id = -1;
  int static_id = -1;
  std::vector<Obstacle> out;
  for (int k = 0; k < 50; ++k) {
    const double t = 0.1 * k;
    // Moving along -x at 3 m/s; the cluster heading is 0 (mod pi): the track must turn to pi.
    const Vec2 m(40.0 - 3.0 * t, -5.0);
    const Vec2 s(15.0, 6.0);
    out = mgr.step(t, {meas_at(m + Vec2(noise(testing::rng()), noise(testing::rng())), 0.0),
                       meas_at(s + Vec2(noise(testing::rng()), noise(testing::rng())), 0.4)});
    for (const Obstacle& o : out) {
      (o.position.y() < 0 ? moving_id : static_id) = o.id;
      if (o.position.y() > 0) {
        EXPECT_NE(o.motion, MotionState::Moving) << "frame " << k;
      }
    }
  }
  const Obstacle* mo = find(out, moving_id);
  const Obstacle* so = find(out, static_id);
  ASSERT_TRUE(mo && so);
  EXPECT_EQ(mo->motion, MotionState::Moving);
  EXPECT_EQ(so->motion, MotionState::Static);
  EXPECT_NEAR(std::abs(angle_diff(mo->heading, kPi)), 0.0, 0.1);
  EXPECT_NEAR(mo->velocity.x(), -3.0, 0.3);
  EXPECT_NEAR(std::abs(angle_diff_mod_pi(so->heading, 0.4)), 0.0, 0.1);
}

TEST(ObstacleTrackManager, LongClustersAreStructureAndNeverMoving) {
  // A quay wall whose visible slice slides along as the platform passes (2 m/s apparent).
  ObstacleTrackManager mgr;
  std::vector<Obstacle> out;
  for (int k = 0; k < 40; ++k) out = mgr.step(0.1 * k, {meas_at(Vec2(10.0 + 0.2 * k, 12.0), 0.0, ObjectClass::Unknown, 20.0, 1.0)});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0].structure);
  EXPECT_EQ(out[0].motion, MotionState::Static);
  EXPECT_GT(out[0].speed(), 1.0);  // it does appear to move; the flag keeps it static
}

TEST(ObstacleTrackManager, TimeGoingBackRestartsAndBadTimeThrows) {
  ObstacleTrackManager mgr;
  for (int k = 0; k < 4; ++k) (void)mgr.step(0.1 * k, {meas_at({5, 0})});
  EXPECT_EQ(mgr.tracks().size(), 1u);
  (void)mgr.step(0.1, {meas_at({5, 0})});  // back in time: restart, a new tentative track
  ASSERT_EQ(mgr.tracks().size(), 1u);
  EXPECT_EQ(mgr.tracks()[0].id, 2);
  EXPECT_EQ(mgr.tracks()[0].state, TrackState::Tentative);
  EXPECT_THROW((void)mgr.step(std::numeric_limits<double>::quiet_NaN(), {}), std::invalid_argument);
  ObstacleTrackManagerConfig bad;
  bad.static_speed = 2.0;  // above moving_speed
  try {
    ObstacleTrackManager m(bad);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "static_speed");
  }
}

}  // namespace
}  // namespace liotrack

namespace liotrack {
namespace {

// A 14 m boat broadside 20 m ahead of the sensor (its long face seen squarely), tracked whole;
// then only its right 8 m are seen (the rest hidden): the visible centre lies 3 m along the hull
// from the track's. With partial_view_gate the offset within half the unexplained 6 m is
// dropped and the view updates the track (same id, confirmed); without it the 3 m offset fails
// the gate (d^2 = 9 / (P + R + completion_sigma^2) > 13.8) and the track coasts.
TEST(ObstacleTrackManager, PartialViewOfAConfirmedTrackStaysOnIt) {
  for (const bool gate : {true, false}) {
    ObstacleTrackManagerConfig cfg;
    cfg.partial_view_gate = gate;
    ObstacleTrackManager mgr(cfg);
    std::vector<Obstacle> out;
    int k = 0;
    for (; k < 10; ++k) out = mgr.step(0.1 * k, {meas_at(Vec2(0.0, 20.0), 0.0, ObjectClass::Boat, 14.0, 3.0)});
    ASSERT_EQ(out.size(), 1u);
    const int id = out[0].id;
    EXPECT_NEAR(out[0].visible_length, 14.0, 0.05);
    out = mgr.step(0.1 * k, {meas_at(Vec2(3.0, 20.0), 0.0, ObjectClass::Boat, 8.0, 3.0)});
    const Obstacle* o = find(out, id);
    ASSERT_NE(o, nullptr) << gate;
    EXPECT_EQ(o->state, gate ? TrackState::Confirmed : TrackState::Coasting) << gate;
    // A view 3 m beside the hull (across it) is no partial view along it: not associated.
    out = mgr.step(0.1 * (k + 1), {meas_at(Vec2(0.0, 23.5), 0.0, ObjectClass::Boat, 8.0, 3.0)});
    o = find(out, id);
    ASSERT_NE(o, nullptr);
    EXPECT_EQ(o->state, TrackState::Coasting) << gate;
  }
}

}  // namespace
}  // namespace liotrack
