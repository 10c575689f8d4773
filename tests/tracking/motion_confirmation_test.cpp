// Motion confirmation (ClassTrackingConfig::motion_*, TrackerConfig::harbour): a Boat track is
// reported only once it has been seen moving, then until it dies; static objects never are.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "liotrack/tracking/tracker.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

using liotrack::testing::rng;

Object3D boat(const Vec3& c, double yaw = 0.0, ObjectClass cls = ObjectClass::Boat) {
  Object3D o;
  o.cls = cls;
  o.box.center = c;
  o.box.size = cls == ObjectClass::Boat ? Vec3(8.0, 3.0, 1.5) : Vec3(4.5, 1.8, 1.5);
  o.box.yaw = yaw;
  o.score = 2.0;  // above every high_score
  return o;
}

// A detection of a box at rest at (20, -10), centre noise sigma_xy (m) and heading noise.
Object3D noisy_static(double sigma_xy, ObjectClass cls = ObjectClass::Boat) {
  std::normal_distribution<double> n(0.0, 1.0);
  return boat(Vec3(20.0 + sigma_xy * n(rng()), -10.0 + sigma_xy * n(rng()), 0.3 + 0.05 * n(rng())),
              0.03 * n(rng()), cls);
}

// The motion test recomputed from the track's public state after the update at t (the corridor
// then ends at this update): left the birth detection, fast enough, and borne out by the
// positions over the last motion_window updates.
bool moving_brute_force(const Track& tr, double t, const ClassTrackingConfig& p) {
  const Vec2 pos = tr.pose().translation().head<2>();
  const Vec2 v = tr.velocity(0.1).head<2>();
  if ((pos - tr.p_birth.head<2>()).norm() <= p.motion_displacement || v.norm() <= p.motion_speed) return false;
  const std::size_t w = static_cast<std::size_t>(p.motion_window);
  if (tr.corridor.size() < w + 1) return false;
  const CorridorPoint& then = tr.corridor[tr.corridor.size() - 1 - w];
  const Vec2 d = pos - then.T_world_obj.translation().head<2>();
  return d.dot(v.normalized()) >= p.motion_consistency * v.norm() * (t - then.t);
}

TEST(MotionConfirmation, StaticBoatWithNoisyDetectionsIsNeverReported) {
  const TrackerConfig cfg = TrackerConfig::harbour(TrackerMethod::LioTrack);
  ASSERT_GT(cfg.other.motion_updates, 0);
  for (const double sigma : {0.1, 0.3}) {
    Tracker tracker(cfg);
    std::size_t reported = 0;
    for (int k = 0; k < 300; ++k) {
      const TrackerStep s = tracker.update(0.1 * k, {noisy_static(sigma)}, SE3::identity());
      reported += s.objects.size();
      ASSERT_EQ(s.detection_track_ids.at(0), 0) << "sigma " << sigma << ", frame " << k;  // one track all along
    }
    EXPECT_EQ(reported, 0u) << "sigma " << sigma;
    EXPECT_EQ(tracker.tracks().front().status, TrackStatus::Confirmed);  // tracked, not reported
  }
}

// A partial first view (centre 2.5 m off along the boat) completed at the next sweep: the
// filter's speed jumps, the positions that follow do not move.
TEST(MotionConfirmation, StaticBoatWhoseFirstDetectionJumpedIsNeverReported) {
  const TrackerConfig cfg = TrackerConfig::harbour(TrackerMethod::LioTrack);
  Tracker tracker(cfg);
  std::size_t reported = 0;
  double max_speed = 0.0;
  for (int k = 0; k < 100; ++k) {
    Object3D d = noisy_static(0.1);
    if (k == 0) d.box.center.x() -= 2.5;
    const TrackerStep s = tracker.update(0.1 * k, {d}, SE3::identity());
    ASSERT_EQ(s.detection_track_ids.at(0), 0) << "frame " << k;
    reported += s.objects.size();
    max_speed = std::max(max_speed, tracker.tracks().front().velocity(0.1).norm());
  }
  EXPECT_GT(max_speed, cfg.other.motion_speed);  // the jump did look like motion to the filter
  EXPECT_EQ(reported, 0u);
}

// At rest 3 s, 3 m/s along x for 3 s, at rest 4 s again (noise-free detections, 10 Hz).
Vec3 start_stop(int k) {
  const double t = 0.1 * k;
  const double x = t < 3.0 ? 0.0 : (t < 6.0 ? 3.0 * (t - 3.0) : 9.0);
  return Vec3(20.0 + x, -10.0, 0.3);
}

TEST(MotionConfirmation, ReportedFromTheUpdateThatPassesAndAfterItStops) {
  const TrackerConfig cfg = TrackerConfig::harbour(TrackerMethod::LioTrack);
  const ClassTrackingConfig& p = cfg.other;
  Tracker tracker(cfg);
  int streak = 0;
  int expected_first = -1;
  int first_report = -1;
  for (int k = 0; k < 100; ++k) {
    const TrackerStep s = tracker.update(0.1 * k, {boat(start_stop(k))}, SE3::identity());
    ASSERT_EQ(tracker.tracks().size(), 1u);
    const Track& tr = tracker.tracks().front();
    if (expected_first < 0) {
      streak = moving_brute_force(tr, 0.1 * k, p) ? streak + 1 : 0;
      if (streak >= p.motion_updates) expected_first = k;
    }
    if (k < 30) {
      EXPECT_TRUE(s.objects.empty()) << "frame " << k;  // at rest
    }
    if (!s.objects.empty() && first_report < 0) first_report = k;
    if (first_report >= 0) {
      ASSERT_EQ(s.objects.size(), 1u) << "frame " << k;  // stays reported, also at rest from frame 60
      EXPECT_EQ(s.objects[0].id, 0);
    }
  }
  EXPECT_EQ(first_report, expected_first);
  // By hand: it moves from frame 30; more than 1 m of travel takes 4 frames at 3 m/s (the
  // filter lags behind), and the 5 passing tests in a row end 4 updates after the first: not
  // before frame 37, and well within 2 s.
  ASSERT_EQ(p.motion_updates, 5);
  ASSERT_EQ(p.motion_displacement, 1.0);
  EXPECT_GE(first_report, 37);
  EXPECT_LE(first_report, 50);
}

TEST(MotionConfirmation, DefaultConfigReportsAsBeforeAndOtherClassesAreUntouched) {
  TrackerConfig off = TrackerConfig::preset(TrackerMethod::LioTrack);
  ASSERT_EQ(off.other.motion_updates, 0);  // off by default, in every class
  ASSERT_EQ(off.car.motion_updates, 0);
  for (const bool moving : {false, true}) {
    Tracker tracker(off);
    for (int k = 0; k < 60; ++k) {
      const Object3D d = moving ? boat(start_stop(k)) : noisy_static(0.2);
      const TrackerStep s = tracker.update(0.1 * k, {d}, SE3::identity());
      EXPECT_EQ(s.objects.size(), k >= 2 ? 1u : 0u) << "frame " << k;  // from the third hit (min_hits 3)
    }
  }
  // The harbour preset confirms by motion only the Boat group: a static car is reported from
  // its third hit.
  Tracker harbour(TrackerConfig::harbour(TrackerMethod::LioTrack));
  for (int k = 0; k < 30; ++k) {
    const TrackerStep s = harbour.update(0.1 * k, {noisy_static(0.1, ObjectClass::Car)}, SE3::identity());
    EXPECT_EQ(s.objects.size(), k >= 2 ? 1u : 0u) << "frame " << k;
  }
  // Start thresholds: a Boat starts tracks from every detection, the other classes keep the
  // preset's (the global 1.0 of preset(lio_track)).
  const TrackerConfig h = TrackerConfig::harbour(TrackerMethod::LioTrack);
  const TrackerConfig base = TrackerConfig::preset(TrackerMethod::LioTrack);
  EXPECT_DOUBLE_EQ(std::max(h.high_score, h.other.high_score), 0.0);
  EXPECT_DOUBLE_EQ(std::max(h.high_score, h.car.high_score), std::max(base.high_score, base.car.high_score));
  EXPECT_DOUBLE_EQ(std::max(h.high_score, h.pedestrian.high_score),
                   std::max(base.high_score, base.pedestrian.high_score));
  EXPECT_DOUBLE_EQ(std::max(h.high_score, h.cyclist.high_score), std::max(base.high_score, base.cyclist.high_score));
  // On another base (the CLI's classical-detector tracker starts tracks from 0.3) the other
  // classes keep that base's threshold.
  TrackerConfig low = base;
  low.high_score = 0.3;
  const TrackerConfig hl = TrackerConfig::with_harbour_boats(low);
  EXPECT_DOUBLE_EQ(std::max(hl.high_score, hl.car.high_score), 0.3);
  EXPECT_DOUBLE_EQ(std::max(hl.high_score, hl.other.high_score), 0.0);
  EXPECT_EQ(hl.other.motion_updates, h.other.motion_updates);
}

TEST(MotionConfirmation, ConfigErrorsNameTheField) {
  const auto field_of = [](const TrackerConfig& c) { return testing::config_error_field(c); };
  TrackerConfig c = TrackerConfig::harbour(TrackerMethod::LioTrack);
  EXPECT_EQ(field_of(c), "");
  c.other.motion_updates = -1;
  EXPECT_EQ(field_of(c), "other.motion_updates");
  c = TrackerConfig::harbour(TrackerMethod::LioTrack);
  c.other.motion_speed = std::nan("");
  EXPECT_EQ(field_of(c), "other.motion_speed");
  c = TrackerConfig::harbour(TrackerMethod::LioTrack);
  c.other.motion_window = 0;
  EXPECT_EQ(field_of(c), "other.motion_window");
  c = TrackerConfig::harbour(TrackerMethod::LioTrack);
  c.max_corridor_length = c.other.motion_window - 1;  // too short to hold the window
  EXPECT_EQ(field_of(c), "max_corridor_length");
  c.other.motion_updates = 0;  // fine without motion confirmation
  EXPECT_EQ(field_of(c), "");
}

}  // namespace
}  // namespace liotrack
