// The tracker: lifecycle (birth after min_hits, death at max_age, ids never reused, coasting
// through gaps), yaw flips and heading consistency, world and sensor frames, two-stage
// association, bad input, configuration, and the AB3DMOT baseline's filter and lifecycle.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <string>

#include "liotrack/tracking/ab3dmot_tracker.hpp"
#include "liotrack/tracking/tracker.hpp"
#include "scene.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

using liotrack::testing::planar;
using liotrack::testing::rng;


Object3D car(const Vec3& c, double yaw, double score = 5.0) {
  Object3D o;
  o.cls = ObjectClass::Car;
  o.box.center = c;
  o.box.size = Vec3(4.5, 1.8, 1.5);
  o.box.yaw = yaw;
  o.score = score;
  return o;
}

// A car moving along x at 5 m/s, seen at 10 Hz from a static sensor.
Object3D moving_car(int k) { return car(Vec3(10.0 + 0.5 * k, 3.0, -0.8), 0.0); }

TEST(Tracker, BirthAfterMinHitsDeathAtMaxAgeIdsNeverReused) {
  TrackerConfig cfg;  // car: min_hits 3, max_age 5, tentative_max_age 1
  Tracker tracker(cfg);
  int k = 0;
  std::vector<int> reported;
  for (; k < 6; ++k) {
    const TrackerStep s = tracker.update(0.1 * k, {moving_car(k)}, std::nullopt);
    reported.push_back(static_cast<int>(s.objects.size()));
    ASSERT_EQ(s.detection_track_ids.size(), 1u);
    EXPECT_EQ(s.detection_track_ids[0], 0);  // the first track gets id 0, and keeps it
  }
  // Reported from the third hit on.
  EXPECT_EQ(reported, (std::vector<int>{0, 0, 1, 1, 1, 1}));
  EXPECT_EQ(tracker.tracks().front().status, TrackStatus::Confirmed);
  // Missing: lost (not reported by default), alive for misses 1..4, deleted at the 5th.
  for (int miss = 1; miss <= 5; ++miss, ++k) {
    const TrackerStep s = tracker.update(0.1 * k, {}, std::nullopt);
    EXPECT_TRUE(s.objects.empty());
    if (miss < 5) {
      ASSERT_EQ(tracker.tracks().size(), 1u) << "miss " << miss;
      EXPECT_EQ(tracker.tracks().front().status, TrackStatus::Lost);
      EXPECT_EQ(tracker.tracks().front().misses, miss);
    } else {
      EXPECT_TRUE(tracker.tracks().empty());
    }
  }
  // The object comes back at its predicted place: a new id, never 0 again.
  std::set<int> ids;
  for (int j = 0; j < 5; ++j, ++k) {
    const TrackerStep s = tracker.update(0.1 * k, {moving_car(k)}, std::nullopt);
    for (const int id : s.detection_track_ids) ids.insert(id);
  }
  EXPECT_EQ(ids, (std::set<int>{1}));
  EXPECT_EQ(tracker.next_id(), 2);
}

TEST(Tracker, TentativeTrackDiesAtItsFirstMiss) {
  Tracker tracker(TrackerConfig{});
  tracker.update(0.0, {moving_car(0)}, std::nullopt);
  tracker.update(0.1, {moving_car(1)}, std::nullopt);
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(tracker.tracks().front().status, TrackStatus::Tentative);
  tracker.update(0.2, {}, std::nullopt);
  EXPECT_TRUE(tracker.tracks().empty());
}

TEST(Tracker, CoastingThroughAThreeFrameGapKeepsTheId) {
  for (const TrackerMethod m : {TrackerMethod::LioTrack, TrackerMethod::NoEskf, TrackerMethod::NoNdd,
                                TrackerMethod::NoEskfNoNdd}) {
    Tracker tracker(TrackerConfig::preset(m));
    std::set<int> ids;
    for (int k = 0; k < 30; ++k) {
      const bool occluded = k >= 12 && k < 15;  // frames 12, 13, 14 without a detection
      const TrackerStep s =
          tracker.update(0.1 * k, occluded ? std::vector<Object3D>{} : std::vector<Object3D>{moving_car(k)},
                         std::nullopt);
      for (const Object3D& o : s.objects) ids.insert(o.id);
      if (k >= 2 && !occluded) {
        ASSERT_EQ(s.objects.size(), 1u) << "frame " << k << " method " << static_cast<int>(m);
        EXPECT_LT((s.objects[0].box.center - moving_car(k).box.center).norm(), 0.1);
      }
    }
    EXPECT_EQ(ids, (std::set<int>{0})) << "method " << static_cast<int>(m);
  }
}

TEST(Tracker, MissingFramesInTheStampsCountAsMisses) {
  std::vector<std::string> warnings;
  Tracker tracker(TrackerConfig{}, [&](const std::string& w) { warnings.push_back(w); });
  for (int k = 0; k < 5; ++k) tracker.update(0.1 * k, {moving_car(k)}, std::nullopt);
  // Next frame at k = 8: frames 5, 6, 7 are missing (3 misses), the track coasts and matches.
  TrackerStep s = tracker.update(0.8, {moving_car(8)}, std::nullopt);
  EXPECT_EQ(s.num_missed_frames, 3);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("3 frames missing"), std::string::npos) << warnings[0];
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0].id, 0);
  // A gap of 10 frames is longer than max_age: the track is gone, a new one starts.
  s = tracker.update(1.9, {moving_car(19)}, std::nullopt);
  EXPECT_EQ(s.num_missed_frames, 10);
  EXPECT_EQ(s.detection_track_ids[0], 1);
}

TEST(Tracker, YawFlipsIn30PercentOfFramesKeepOneIdAndAContinuousHeading) {
  for (const TrackerMethod m : {TrackerMethod::LioTrack, TrackerMethod::NoNdd}) {
    Tracker tracker(TrackerConfig::preset(m));
    std::bernoulli_distribution flip(0.3);
    std::normal_distribution<double> n(0.0, 1.0);
    std::set<int> ids;
    std::optional<double> last_yaw;
    int flips = 0;
    const double heading = 0.4;
    for (int k = 0; k < 80; ++k) {
      // 6 m/s along the heading.
      const double yaw_true = heading;
      const Vec3 c(5.0 + 0.6 * k * std::cos(heading), -2.0 + 0.6 * k * std::sin(heading), -0.8);
      const bool f = k > 0 && flip(rng());  // the first detection is right (see next test)
      flips += f;
      Object3D d = car(c + Vec3(0.1 * n(rng()), 0.1 * n(rng()), 0.0),
                       wrap_angle(yaw_true + 0.03 * n(rng()) + (f ? kPi : 0.0)));
      const TrackerStep s = tracker.update(0.1 * k, {d}, std::nullopt);
      for (const Object3D& o : s.objects) {
        ids.insert(o.id);
        if (last_yaw) {
          EXPECT_LT(std::abs(angle_diff(o.box.yaw, *last_yaw)), 0.15) << "frame " << k;
        }
        last_yaw = o.box.yaw;
        if (k > 10) {
          EXPECT_LT(std::abs(angle_diff(o.box.yaw, yaw_true)), 0.15) << "frame " << k;
        }
      }
    }
    EXPECT_GT(flips, 15);
    EXPECT_EQ(ids, (std::set<int>{0}));
  }
}

TEST(Tracker, HeadingFollowsTheMotionWhenTheFirstDetectionIsFlipped) {
  Tracker tracker(TrackerConfig{});
  double yaw = 0.0;
  for (int k = 0; k < 20; ++k) {
    Object3D d = moving_car(k);  // moving along +x at 5 m/s, heading 0
    if (k == 0) d.box.yaw = kPi;  // born backwards; later detections are right
    const TrackerStep s = tracker.update(0.1 * k, {d}, std::nullopt);
    if (!s.objects.empty()) yaw = s.objects[0].box.yaw;
  }
  EXPECT_LT(std::abs(angle_diff(yaw, 0.0)), 0.1);
  const ObjectEskf* f = tracker.tracks().front().eskf();
  ASSERT_NE(f, nullptr);
  EXPECT_GT(f->velocity()[0], 4.0);  // moving forwards in its own frame
}

TEST(Tracker, WorldFrameWithEgoPosesAndSensorFrameWithout) {
  // A parked car at world (30, 5); the ego drives along x at 10 m/s.
  const SE3 T_world_car = planar(30.0, 5.0, 0.3);
  const auto ego = [](int k) { return SE3(SO3::rot_z(0.01 * k), Vec3(1.0 * k, 0.0, 0.0)); };
  Tracker world(TrackerConfig{});
  Tracker sensor(TrackerConfig{});
  TrackerStep sw;
  TrackerStep ss;
  for (int k = 0; k < 15; ++k) {
    Object3D d = car(Vec3::Zero(), 0.0);
    d.box = testing::box_at(T_world_car, d.box.size).transformed(ego(k).inverse());
    sw = world.update(0.1 * k, {d}, ego(k));
    ss = sensor.update(0.1 * k, {d}, std::nullopt);
  }
  ASSERT_EQ(sw.objects.size(), 1u);
  ASSERT_EQ(ss.objects.size(), 1u);
  EXPECT_TRUE(sw.world_frame);
  EXPECT_FALSE(ss.world_frame);
  // World: the car stands still at its world place; in its LiDAR frame it is where detected.
  EXPECT_LT((sw.objects[0].box.center - T_world_car.translation()).norm(), 0.05);
  EXPECT_LT(sw.objects[0].velocity.norm(), 0.3);
  EXPECT_LT((sw.objects_lidar[0].box.center - (ego(14).inverse() * T_world_car.translation())).norm(), 0.05);
  // Sensor frame: the car moves past at the ego's speed (about -10 m/s along the sensor x).
  EXPECT_LT((ss.objects[0].box.center - (ego(14).inverse() * T_world_car.translation())).norm(), 0.3);
  EXPECT_NEAR(ss.objects[0].velocity.x(), -10.0, 1.5);
  EXPECT_FALSE(world.tracks().front().fast());
  EXPECT_TRUE(sensor.tracks().front().fast());
}

TEST(Tracker, LowScoreDetectionsExtendConfirmedTracksButStartNone) {
  TrackerConfig cfg;
  cfg.high_score = 3.0;
  cfg.low_score = 0.0;
  Tracker tracker(cfg);
  for (int k = 0; k < 4; ++k) tracker.update(0.1 * k, {moving_car(k)}, std::nullopt);
  // A low-score detection of the same car keeps it confirmed and current...
  Object3D weak = moving_car(4);
  weak.score = 1.0;
  // ... while a lone low-score detection elsewhere starts nothing, and one below low_score is
  // not used at all.
  Object3D ghost = car(Vec3(-20, 10, -0.8), 1.0, 1.0);
  Object3D junk = car(Vec3(-20, -10, -0.8), 1.0, -2.0);
  const TrackerStep s = tracker.update(0.4, {ghost, weak, junk}, std::nullopt);
  EXPECT_EQ(s.detection_track_ids, (std::vector<int>{-1, 0, -1}));
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(tracker.tracks().size(), 1u);
  // Without the second stage the weak detection is not used and the track coasts.
  cfg.second_stage = false;
  Tracker single(cfg);
  for (int k = 0; k < 4; ++k) single.update(0.1 * k, {moving_car(k)}, std::nullopt);
  const TrackerStep s1 = single.update(0.4, {weak}, std::nullopt);
  EXPECT_EQ(s1.detection_track_ids, (std::vector<int>{-1}));
  EXPECT_TRUE(s1.objects.empty());
}

TEST(Tracker, BadDetectionsAreSkippedWithAWarning) {
  std::vector<std::string> warnings;
  Tracker tracker(TrackerConfig{}, [&](const std::string& w) { warnings.push_back(w); });
  Object3D nan_box = moving_car(0);
  nan_box.box.center.x() = std::nan("");
  Object3D inf_score = moving_car(0);
  inf_score.score = std::numeric_limits<double>::infinity();
  Object3D negative = moving_car(0);
  negative.box.size.y() = -1.8;
  Object3D zero = moving_car(0);
  zero.box.size.z() = 0.0;
  Object3D unknown = moving_car(0);
  unknown.cls = ObjectClass::Unknown;
  Object3D dontcare = moving_car(0);
  dontcare.cls = ObjectClass::DontCare;
  const TrackerStep s = tracker.update(
      0.0, {nan_box, inf_score, negative, moving_car(0), zero, unknown, dontcare}, std::nullopt);
  EXPECT_EQ(s.num_skipped_detections, 6);
  EXPECT_EQ(s.detection_track_ids, (std::vector<int>{-1, -1, -1, 0, -1, -1, -1}));
  ASSERT_EQ(warnings.size(), 6u);
  EXPECT_NE(warnings[0].find("detection 0 (Car) skipped: a non-finite value"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[2].find("detection 2 (Car) skipped: a size that is not positive"), std::string::npos);
  EXPECT_NE(warnings[4].find("detection 5 (Unknown) skipped: an untracked class"), std::string::npos);
  EXPECT_NE(warnings[5].find("detection 6 (DontCare)"), std::string::npos);
  EXPECT_EQ(tracker.tracks().size(), 1u);
}

TEST(Tracker, StampsOutOfOrderAndNonFinitePosesAreErrors) {
  Tracker tracker(TrackerConfig{});
  tracker.update(1.0, {}, std::nullopt);
  EXPECT_THROW(tracker.update(0.9, {}, std::nullopt), std::invalid_argument);
  EXPECT_THROW(tracker.update(1.0, {}, std::nullopt), std::invalid_argument);
  EXPECT_THROW(tracker.update(std::nan(""), {}, std::nullopt), std::invalid_argument);
  SE3 bad;
  bad.translation().x() = std::nan("");
  EXPECT_THROW(tracker.update(1.1, {}, bad), std::invalid_argument);
  try {
    tracker.update(0.5, {}, std::nullopt);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("frames out of order"), std::string::npos) << e.what();
  }
  // track_sequence checks the whole input first.
  const std::vector<std::vector<Object3D>> dets(3);
  EXPECT_THROW((void)track_sequence(dets, {0.0, 0.1}, {}, TrackerConfig{}), std::invalid_argument);
  EXPECT_THROW((void)track_sequence(dets, {0.0, 0.1, 0.2}, {SE3()}, TrackerConfig{}), std::invalid_argument);
  EXPECT_THROW((void)track_sequence(dets, {0.0, 0.2, 0.1}, {}, TrackerConfig{}), std::invalid_argument);
  EXPECT_EQ(track_sequence(dets, {0.0, 0.1, 0.2}, {}, TrackerConfig{}).size(), 3u);
}

TEST(Tracker, WorldTrackerCoastsThroughAFrameWithoutPose) {
  std::vector<std::string> warnings;
  Tracker tracker(TrackerConfig{}, [&](const std::string& w) { warnings.push_back(w); });
  for (int k = 0; k < 5; ++k) tracker.update(0.1 * k, {moving_car(k)}, SE3());
  const TrackerStep s = tracker.update(0.5, {moving_car(5)}, std::nullopt);
  EXPECT_EQ(s.num_skipped_detections, 1);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("no ego pose"), std::string::npos);
  EXPECT_TRUE(s.objects_lidar.empty());
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(tracker.tracks().front().misses, 1);
  const TrackerStep s2 = tracker.update(0.6, {moving_car(6)}, SE3());
  ASSERT_EQ(s2.objects.size(), 1u);
  EXPECT_EQ(s2.objects[0].id, 0);
}

// Counts the leaf fields a fields() listing visits (nested configs recursively).
struct FieldCounter {
  int n = 0;
  template <class T, class... Rest>
  void operator()(const char*, T& value, const char*, Rest&&...) {
    if constexpr (requires { value.fields(*this); }) {
      value.fields(*this);
    } else {
      ++n;
    }
  }
};

TEST(Tracker, ConfigErrorsNameTheField) {
  const auto field_of = [](const TrackerConfig& c) { return testing::config_error_field(c); };
  TrackerConfig c;
  EXPECT_EQ(field_of(c), "");
  c.car.max_age = 0;
  EXPECT_EQ(field_of(c), "car.max_age");
  c = TrackerConfig{};
  c.pedestrian.eskf.sigma_velocity.x() = -1.0;
  EXPECT_EQ(field_of(c), "pedestrian.eskf.sigma_velocity");
  c = TrackerConfig{};
  c.cyclist.fast_speed_exit = 5.0;  // above enter
  EXPECT_EQ(field_of(c), "cyclist.fast_speed_exit");
  c = TrackerConfig{};
  c.ndd.scale = 0.0;
  EXPECT_EQ(field_of(c), "ndd.scale");
  c = TrackerConfig{};
  c.low_score = 5.0;
  EXPECT_EQ(field_of(c), "low_score");
  ClassTrackingConfig k;
  k.ndd_gate = -1.0;
  try {
    k.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "ndd_gate");  // no prefix when validated on its own
  }
  c = TrackerConfig{};
  c.frame_period = 0.0;
  EXPECT_THROW(Tracker{c}, ConfigError);
  // Every field is listed once (a visitor that counts).
  FieldCounter counter;
  TrackerConfig all;
  all.fields(counter);
  // 9 top-level fields, ndd 2, ab3dmot 5, four class groups of 24 (5 of motion confirmation)
  // plus their ESKF's 9.
  EXPECT_EQ(counter.n, 9 + 2 + 5 + 4 * (24 + 9));
}

TEST(Tracker, ExternalVelocityHookReachesTheEskf) {
  TrackerConfig cfg;
  cfg.car.eskf.velocity = EskfVelocity::External;
  Tracker tracker(cfg);
  for (int k = 0; k < 3; ++k) tracker.update(0.1 * k, {moving_car(k)}, std::nullopt);
  Vec6 xi;
  xi << 7.0, 0, 0, 0, 0, 0;
  EXPECT_TRUE(tracker.set_track_velocity(0, xi));
  EXPECT_FALSE(tracker.set_track_velocity(42, xi));
  EXPECT_EQ(tracker.tracks().front().eskf()->velocity(), xi);
  // The tracker's own stand-in after an update is the finite difference of the posteriors.
  const SE3 before = tracker.tracks().front().eskf()->pose();
  tracker.update(0.3, {moving_car(3)}, std::nullopt);
  const ObjectEskf& f = *tracker.tracks().front().eskf();
  EXPECT_LT((f.velocity() - before.between(f.pose()).log() / 0.1).norm(), 1e-9);
  // The injected 7 m/s was used by the prediction: the posterior lies between the prediction
  // (0.7 m ahead of the previous posterior) and the detection.
  const double predicted = before.translation().x() + 0.7;
  const double observed = moving_car(3).box.center.x();
  EXPECT_GE(f.pose().translation().x(), std::min(predicted, observed) - 1e-9);
  EXPECT_LE(f.pose().translation().x(), std::max(predicted, observed) + 1e-9);
  EXPECT_GT(std::abs(predicted - observed), 0.05);  // the two differ, so the check has teeth
}

TEST(Tracker, CorridorRecordsEveryUpdate) {
  TrackerConfig cfg;
  cfg.max_corridor_length = 4;
  Tracker tracker(cfg);
  for (int k = 0; k < 6; ++k) tracker.update(0.1 * k, {moving_car(k)}, std::nullopt);
  const Track& tr = tracker.tracks().front();
  ASSERT_EQ(tr.corridor.size(), 4u);
  EXPECT_DOUBLE_EQ(tr.corridor.front().t, 0.2);
  EXPECT_DOUBLE_EQ(tr.corridor.back().t, 0.5);
  EXPECT_LT((tr.corridor.back().box.center - moving_car(5).box.center).norm(), 0.05);
  EXPECT_EQ(tr.hits, 6);
}

TEST(Ab3dmotFilter, PredictAndUpdateAreTheLinearKalmanFilter) {
  Box3 b;
  b.center = Vec3(1, 2, 3);
  b.size = Vec3(4, 2, 1.5);
  b.yaw = 0.2;
  Ab3dmotFilter f(Ab3dmotFilterConfig{}, b);
  // Hand values: P0 = 10 on the box, 1e4 on the velocity. After one prediction:
  // P_xx = 10 + 1e4 + 1 (F P F^T + Q), P_xv = 1e4, P_vv = 1e4 + 0.01.
  f.predict(1.0);
  EXPECT_NEAR(f.covariance()(0, 0), 10.0 + 1e4 + 1.0, 1e-9);
  EXPECT_NEAR(f.covariance()(0, 7), 1e4, 1e-9);
  EXPECT_NEAR(f.covariance()(7, 7), 1e4 + 0.01, 1e-9);
  EXPECT_NEAR(f.covariance()(3, 3), 11.0, 1e-12);
  // Update with x observed 1 m further: scalar gains per axis, K_x = P_xx / (P_xx + 1),
  // K_v = P_xv / (P_xx + 1).
  const double pxx = 10.0 + 1e4 + 1.0;
  Box3 o = b;
  o.center.x() += 1.0;
  f.update(o);
  EXPECT_NEAR(f.state()[0], 1.0 + pxx / (pxx + 1.0), 1e-9);
  EXPECT_NEAR(f.state()[7], 1e4 / (pxx + 1.0), 1e-9);
  EXPECT_NEAR(f.state()[4], 4.0, 1e-12);
  // Orientation correction: an observation turned by ~pi turns the state, not the observation.
  Box3 flipped = o;
  flipped.yaw = 0.2 + kPi - 0.1;
  f.predict(1.0);
  f.update(flipped);
  EXPECT_LT(std::abs(angle_diff(f.box().yaw, flipped.yaw)), 0.1);
}

TEST(Ab3dmotTracker, LifecycleIsAb3dmots) {
  // Cars: min_hits 3, max_age 2; reported while coasting one frame, deleted at the second
  // miss; all tracks reported in the first min_hits frames.
  Ab3dmotTracker tracker;
  std::vector<int> reported;
  for (int k = 0; k < 5; ++k) {
    reported.push_back(static_cast<int>(tracker.update(0.1 * k, {moving_car(k)}, std::nullopt).objects.size()));
  }
  EXPECT_EQ(reported, (std::vector<int>{1, 1, 1, 1, 1}));
  TrackerStep s = tracker.update(0.5, {}, std::nullopt);
  ASSERT_EQ(s.objects.size(), 1u);  // coasting, reported with its prediction
  EXPECT_LT((s.objects[0].box.center - moving_car(5).box.center).norm(), 0.3);
  s = tracker.update(0.6, {}, std::nullopt);
  EXPECT_TRUE(s.objects.empty());
  EXPECT_TRUE(tracker.tracks().empty());
  // After the warm-up a new track is reported from its third hit.
  reported.clear();
  for (int k = 7; k < 11; ++k) {
    reported.push_back(static_cast<int>(tracker.update(0.1 * k, {moving_car(k)}, std::nullopt).objects.size()));
  }
  EXPECT_EQ(reported, (std::vector<int>{0, 0, 1, 1}));
  EXPECT_EQ(tracker.tracks().front().id, 1);
  EXPECT_NE(tracker.tracks().front().ab3dmot(), nullptr);
}

}  // namespace
}  // namespace liotrack
