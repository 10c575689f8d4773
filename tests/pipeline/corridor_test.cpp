// The spatial-temporal corridor filter (Eq. 14) on hand-made clouds: points inside a moving box
// at their own capture time are removed, points outside (or inside the box only at another time)
// are kept, the margin is honoured; a stop-and-go object loses its stopped phase offline only.

#include <gtest/gtest.h>

#include <cmath>

#include <limits>

#include <vector>

#include "liotrack/core/errors.hpp"
#include "liotrack/pipeline/corridor_filter.hpp"

namespace liotrack {
namespace {

// Box 4 x 2 x 1.5 m moving along world x at 10 m/s from x = 0 at t = 0 (stamp 0).
constexpr double kSpeed = 10.0;
const Vec3 kSize(4.0, 2.0, 1.5);

MovingObject moving_object() {
  MovingObject o;
  o.id = 1;
  o.T_world_obj = SE3(SO3(), Vec3(0.0, 0.0, 0.75));
  o.xi << kSpeed, 0, 0, 0, 0, 0;
  o.size = kSize;
  o.t = 0.0;
  return o;
}

TEST(CorridorFilter, OnlineRemovesPointsInsideTheBoxAtTheirCaptureTime) {
  CorridorConfig cfg;
  cfg.margin = 0.3;
  cfg.time_margin = 0.0;  // the velocity growth is tested below
  const CorridorFilter filter(cfg);
  const SE3 T_world_lidar(SO3::rot_z(0.3), Vec3(-5.0, 2.0, 0.0));
  const SE3 T_lidar_world = T_world_lidar.inverse();
  // World points and capture times; expected flag by hand (box at t: x in [10t - 2, 10t + 2],
  // y in [-1, 1], z in [0, 1.5], each grown by 0.3 m).
  struct P {
    Vec3 world;
    float t;
    bool keep;
  };
  const std::vector<P> pts = {
      {{0.0, 0.0, 0.75}, 0.0f, false},    // centre at t = 0
      {{1.0, 0.0, 0.75}, 0.1f, false},    // centre at t = 0.1 is x = 1
      {{-1.5, 0.5, 1.0}, 0.1f, true},     // inside the t = 0 box, but at t = 0.1 the box spans [-1.3, 3.3]
      {{-1.5, 0.5, 1.0}, 0.0f, false},    // the same point at t = 0: inside
      {{2.25, 0.0, 0.75}, 0.0f, false},   // 0.25 m beyond the front face: inside the margin
      {{2.35, 0.0, 0.75}, 0.0f, true},    // 0.35 m beyond: outside
      {{0.0, 1.29, 0.75}, 0.0f, false},   // side margin
      {{0.0, 1.31, 0.75}, 0.0f, true},
      {{0.0, 0.0, 1.79}, 0.0f, false},    // top margin
      {{0.0, 0.0, 1.81}, 0.0f, true},
      {{0.5, 0.0, 0.75}, 0.09f, false},   // centre 0.9 at 0.09 s
      {{8.0, 0.0, 0.75}, 0.09f, true},    // far ahead of the box
  };
  PointCloud sweep;
  for (const P& p : pts) {
    sweep.points.push_back(T_lidar_world * p.world);
    sweep.time.push_back(p.t);
  }
  const std::vector<MovingObject> objects{moving_object()};
  const std::vector<std::uint8_t> keep = filter.filter_sweep(sweep, 0.0, T_world_lidar, objects);
  ASSERT_EQ(keep.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) EXPECT_EQ(keep[i] != 0, pts[i].keep) << "point " << i;

  // No objects: all kept; a sweep without times uses the stamp for every point.
  EXPECT_EQ(filter.filter_sweep(sweep, 0.0, T_world_lidar, {}), std::vector<std::uint8_t>(pts.size(), 1));
  PointCloud untimed;
  untimed.points = {T_lidar_world * Vec3(0.0, 0.0, 0.75), T_lidar_world * Vec3(1.0, 0.0, 0.75)};
  // At stamp 0.3 the grown box spans x in [0.7, 5.3]: x = 0 outside, x = 1 inside.
  EXPECT_EQ(filter.filter_sweep(untimed, 0.3, T_world_lidar, objects), (std::vector<std::uint8_t>{1, 0}));

  // time_margin 0.05 s at 10 m/s along the box x axis: 0.5 m more in x only.
  cfg.time_margin = 0.05;
  const CorridorFilter timed(cfg);
  EXPECT_NEAR((timed.motion_margin(objects[0].xi) - Vec3(0.5, 0.0, 0.0)).norm(), 0.0, 1e-12);
  PointCloud front;
  for (const Vec3& w : {Vec3(2.75, 0.0, 0.75), Vec3(2.85, 0.0, 0.75), Vec3(0.0, 1.31, 0.75)}) {
    front.points.push_back(T_lidar_world * w);
  }
  EXPECT_EQ(timed.filter_sweep(front, 0.0, T_world_lidar, objects), (std::vector<std::uint8_t>{0, 1, 1}));
}

// The ground around a vehicle: in the margin ring outside the box's footprint (grown by
// ground_margin) a point is removed only from ground_clearance above the box's bottom; under
// that footprint the box reaches down by the full margin. Box at t = 0: x in [-2, 2], y in [-1, 1], z in [0, 1.5];
// margin 0.3, clearance 0.2. Online and offline (a corridor standing still) alike.
TEST(CorridorFilter, TheGroundAroundTheBoxStays) {
  CorridorConfig cfg;
  cfg.margin = 0.3;
  cfg.time_margin = 0.0;
  cfg.ground_clearance = 0.2;
  cfg.ground_margin = 0.0;
  cfg.k_steps = 2;
  const std::vector<Vec3> pts = {
      {2.25, 0.0, 0.0},    // ring in front, at the bottom: kept
      {2.25, 0.0, 0.19},   // ring, 0.19 m up: kept
      {2.25, 0.0, 0.21},   // ring, 0.21 m up: removed
      {0.0, 1.2, -0.1},    // side ring below the bottom: kept
      {1.0, 0.5, -0.25},   // under the footprint, 0.25 m below the bottom (margin 0.3): removed
      {1.0, 0.5, -0.35},   // 0.35 m below: kept
      {1.0, 0.5, 0.05},    // under the footprint near the bottom (a wheel): removed
  };
  const std::vector<std::uint8_t> keep_expected = {1, 1, 0, 1, 0, 1, 0};
  MovingObject still = moving_object();
  still.xi.setZero();
  PointCloud sweep;
  sweep.points = pts;
  EXPECT_EQ(CorridorFilter(cfg).filter_sweep(sweep, 0.0, SE3(), std::vector<MovingObject>{still}), keep_expected);

  ObjectCorridor c;
  c.id = 4;
  c.moving_updates = 3;
  for (const double t : {0.0, 0.1}) c.points.push_back({still.T_world_obj, Box3::from_pose(still.T_world_obj, kSize), t, false});
  const std::vector<double> times(pts.size(), 0.05);
  std::vector<std::uint8_t> removed_expected;
  for (const std::uint8_t k : keep_expected) removed_expected.push_back(k ? 0 : 1);
  EXPECT_EQ(CorridorFilter(cfg).filter_map(pts, times, std::vector<ObjectCorridor>{c}), removed_expected);

  // ground_margin 0.25: low points within 0.25 m of the footprint go too (the front point at
  // 0.25 m, the side point at 0.2 m), the others as before.
  cfg.ground_margin = 0.25;
  EXPECT_EQ(CorridorFilter(cfg).filter_sweep(sweep, 0.0, SE3(), std::vector<MovingObject>{still}),
            (std::vector<std::uint8_t>{0, 0, 0, 0, 0, 1, 0}));
  // The map's filter (for_map) takes map_ground_margin (default 0.05 m) instead: no low point
  // here is within 0.05 m of the footprint, so the first rule.
  EXPECT_EQ(cfg.map_ground_margin, 0.05);
  EXPECT_EQ(CorridorFilter(cfg).for_map().filter_sweep(sweep, 0.0, SE3(), std::vector<MovingObject>{still}), keep_expected);
  EXPECT_EQ(CorridorFilter(cfg).for_map().filter_map(pts, times, std::vector<ObjectCorridor>{c}), removed_expected);
  EXPECT_EQ(CorridorFilter(cfg).for_map().config().ground_margin, 0.05);
  // A low point 0.03 m in front of the footprint (a wheel under a noisy box): the map's 0.05 m
  // removes it, a map margin of 0 keeps it.
  PointCloud wheel;
  wheel.points = {Vec3(2.03, 0.0, 0.05)};
  EXPECT_EQ(CorridorFilter(cfg).for_map().filter_sweep(wheel, 0.0, SE3(), std::vector<MovingObject>{still}),
            (std::vector<std::uint8_t>{0}));
  CorridorConfig no_margin = cfg;
  no_margin.map_ground_margin = 0.0;
  EXPECT_EQ(CorridorFilter(no_margin).for_map().filter_sweep(wheel, 0.0, SE3(), std::vector<MovingObject>{still}),
            (std::vector<std::uint8_t>{1}));
  cfg.ground_margin = 0.0;

  // Clearance 0: the ring from the box's bottom up (the points at z = 0 go, the side point
  // 0.1 m below the bottom stays).
  cfg.ground_clearance = 0.0;
  EXPECT_EQ(CorridorFilter(cfg).filter_sweep(sweep, 0.0, SE3(), std::vector<MovingObject>{still}),
            (std::vector<std::uint8_t>{0, 0, 0, 1, 0, 1, 0}));
}

TEST(CorridorFilter, OfflineInterpolatesAlongTheCorridor) {
  CorridorConfig cfg;
  cfg.margin = 0.2;
  cfg.k_steps = 2;
  cfg.max_extrapolation = 0.05;
  cfg.time_margin = 0.0;
  const CorridorFilter filter(cfg);
  // Corridor: at t = 0, 0.1, ..., 1.0 the box at x = 10 t.
  ObjectCorridor c;
  c.id = 3;
  c.moving_updates = 3;
  for (int i = 0; i <= 10; ++i) {
    const double t = 0.1 * i;
    const SE3 T(SO3(), Vec3(kSpeed * t, 0.0, 0.75));
    c.points.push_back({T, Box3::from_pose(T, kSize), t, true});
  }
  const std::vector<Vec3> pts = {{5.5, 0, 0.75},  {5.5, 0, 0.75},  {5.5, 0, 0.75}, {0.0, 0, 0.75},
                                 {10.0, 0, 0.75}, {10.0, 1.15, 0.75}, {10.0, 1.25, 0.75}, {12.3, 0, 0.75}};
  const std::vector<double> times = {0.55, 0.2, 0.9, -0.04, 1.04, 1.0, 1.0, 1.0};
  // Box centre at t: 10 t; half length 2 + 0.2. Point at 5.5: inside at 0.55 (centre 5.5), not at
  // 0.2 (centre 2: 3.5 m) nor 0.9 (centre 9). Extrapolation 0.05 s keeps the end boxes.
  const std::vector<std::uint8_t> expected = {1, 0, 0, 1, 1, 1, 0, 0};
  std::vector<ObjectCorridor> corridors{c};
  EXPECT_EQ(filter.filter_map(pts, times, corridors), expected);

  // Not dynamic (moving_updates <= k): nothing removed.
  corridors[0].moving_updates = 2;
  EXPECT_EQ(filter.filter_map(pts, times, corridors), std::vector<std::uint8_t>(pts.size(), 0));
  // Lengths differ.
  EXPECT_THROW((void)filter.filter_map(pts, std::vector<double>(3, 0.0), corridors), std::invalid_argument);
  std::vector<double> nan_times = times;
  nan_times[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)filter.filter_map(pts, nan_times, corridors), std::invalid_argument);
}

// Stop-and-go: the object stands at x = 0 for t in [0, 2), then drives along x at 5 m/s. Points
// are sampled on its surface at every frame (10 Hz). Online, the filter is given the object only
// once it has been fast at more than k updates (the pipeline's rule); offline it has the whole
// corridor. Offline removes every object point, online none of the stopped phase.
TEST(CorridorFilter, StopAndGoOfflineRemovesTheStoppedPhaseOnlineDoesNot) {
  CorridorConfig cfg;
  cfg.k_steps = 3;
  cfg.margin = 0.2;
  cfg.time_margin = 0.0;
  const CorridorFilter filter(cfg);
  const auto pose_at = [](double t) { return SE3(SO3(), Vec3(t < 2.0 ? 0.0 : 5.0 * (t - 2.0), 0.0, 0.75)); };
  const std::vector<Vec3> surface = {{2.0, 0.0, 0.0}, {-2.0, 0.3, 0.2}, {0.5, 1.0, -0.5}, {0.0, -1.0, 0.7}};
  const Vec3 background(0.0, 6.0, 0.5);  // static point beside the road

  ObjectCorridor corridor;
  corridor.id = 7;
  std::vector<Vec3> map_points;
  std::vector<double> map_times;
  std::vector<int> map_label;  // 1 object (stopped), 2 object (moving), 0 static
  std::vector<std::uint8_t> removed_online;
  for (int k = 0; k < 40; ++k) {
    const double t = 0.1 * k;
    const SE3 T = pose_at(t);
    const bool fast = t >= 2.0;
    // Online: objects known to be dynamic before this sweep (moving updates > k).
    std::vector<MovingObject> moving;
    if (filter.dynamic(corridor.moving_updates)) {
      MovingObject m;
      m.T_world_obj = corridor.points.back().T_world_obj;
      m.xi << (corridor.points.back().fast ? 5.0 : 0.0), 0, 0, 0, 0, 0;
      m.size = kSize;
      m.t = corridor.points.back().t;
      moving.push_back(m);
    }
    PointCloud sweep;  // LiDAR = world here
    for (const Vec3& s : surface) sweep.points.push_back(T * s);
    sweep.points.push_back(background);
    const std::vector<std::uint8_t> keep = filter.filter_sweep(sweep, t, SE3(), moving);
    for (std::size_t i = 0; i < sweep.size(); ++i) {
      map_points.push_back(sweep.points[i]);
      map_times.push_back(t);
      map_label.push_back(i == surface.size() ? 0 : (fast ? 2 : 1));
      removed_online.push_back(keep[i] ? 0 : 1);
    }
    // The tracker's update after the sweep.
    corridor.points.push_back({T, Box3::from_pose(T, kSize), t, fast});
    if (fast) ++corridor.moving_updates;
  }
  const std::vector<ObjectCorridor> corridors{corridor};
  const std::vector<std::uint8_t> removed_offline = filter.filter_map(map_points, map_times, corridors);
  int stopped_online = 0, stopped_offline = 0, moving_online = 0, moving_offline = 0, n_stopped = 0, n_moving = 0;
  for (std::size_t i = 0; i < map_points.size(); ++i) {
    if (map_label[i] == 0) {
      EXPECT_EQ(removed_online[i], 0);
      EXPECT_EQ(removed_offline[i], 0);
    } else if (map_label[i] == 1) {
      ++n_stopped;
      stopped_online += removed_online[i];
      stopped_offline += removed_offline[i];
    } else {
      ++n_moving;
      moving_online += removed_online[i];
      moving_offline += removed_offline[i];
    }
  }
  EXPECT_EQ(n_stopped, 80);
  EXPECT_EQ(stopped_offline, n_stopped);
  EXPECT_EQ(moving_offline, n_moving);
  EXPECT_EQ(stopped_online, 0);
  // Online the moving phase is removed once the track has more than k = 3 fast updates: the
  // sweeps at t = 2.0 .. 2.3 (before the fourth fast update) keep their points.
  EXPECT_EQ(moving_online, n_moving - 4 * static_cast<int>(surface.size()));
}

TEST(CorridorConfig, RejectsBadValues) {
  {
    CorridorConfig c;
    c.ground_clearance = -0.1;
    EXPECT_THROW(c.validate(), ConfigError);
    c.ground_clearance = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(c.validate(), ConfigError);
    c.ground_clearance = 0.1;
    c.ground_margin = -0.1;
    EXPECT_THROW(c.validate(), ConfigError);
    c.ground_margin = 0.2;
    c.map_ground_margin = -0.1;
    EXPECT_THROW(c.validate(), ConfigError);
  }
  CorridorConfig c;
  c.margin = -0.1;
  EXPECT_THROW(c.validate(), ConfigError);
  c = {};
  c.k_steps = -1;
  EXPECT_THROW(c.validate(), ConfigError);
  c = {};
  c.max_gap = 0.0;
  EXPECT_THROW(c.validate(), ConfigError);
  c = {};
  c.map_latency = -0.5;
  EXPECT_THROW(c.validate(), ConfigError);
  c.map_latency = std::nan("");
  EXPECT_THROW(c.validate(), ConfigError);
  c.map_latency = 0.0;  // off
  EXPECT_NO_THROW(c.validate());
}

// Tracklet stitching (offline) on hand-made corridors.
ObjectCorridor tracklet(int id, std::vector<std::pair<double, double>> t_x, int moving = 0,
                        ObjectClass cls = ObjectClass::Car, double y = 0.0) {
  ObjectCorridor c;
  c.id = id;
  c.cls = cls;
  c.moving_updates = moving;
  for (const auto& [t, x] : t_x) {
    const SE3 T(SO3(), Vec3(x, y, 0.75));
    c.points.push_back({T, Box3::from_pose(T, kSize), t, false});
  }
  return c;
}

TEST(StitchCorridors, JoinsTheTrackletsOfAnIntermittentlySeenMovingObject) {
  CorridorConfig cfg;  // stitch_gate 2 m, stitch_displacement 3 m, max_gap 1 s, k 3, moving 0.5 m/s
  // A truck at 2 m/s seen now and then: three tracklets, none with moving updates. The second
  // starts 0.5 s after the first ends, 1.0 m further on: the first's end segment (2 m/s)
  // predicts exactly that. The third starts 0.3 s after the second's single point; the chain
  // of the first two heads on at 2 m/s (1.2 m in 0.6 s), which predicts the third's start.
  const std::vector<ObjectCorridor> in = {tracklet(1, {{0.0, 0.0}, {0.1, 0.2}}),
                                          tracklet(2, {{0.6, 1.2}}),
                                          tracklet(3, {{0.9, 1.8}, {1.0, 2.0}, {1.8, 3.6}}, 1)};
  const auto out = stitch_corridors(in, cfg);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].id, 1);
  ASSERT_EQ(out[0].points.size(), 6u);
  for (std::size_t i = 1; i < out[0].points.size(); ++i) EXPECT_LT(out[0].points[i - 1].t, out[0].points[i].t);
  // 3.6 m travelled in 1.8 s (2 m/s > 0.5 m/s, 3.6 m >= 3 m): dynamic, k + 1 = 4 updates.
  EXPECT_EQ(out[0].moving_updates, 4);
  // The same chain with a 4 m travel threshold keeps the summed count (1): not dynamic.
  cfg.stitch_displacement = 4.0;
  EXPECT_EQ(stitch_corridors(in, cfg)[0].moving_updates, 1);
  // Off: the input as it is.
  cfg.stitch_gate = 0.0;
  EXPECT_EQ(stitch_corridors(in, cfg).size(), 3u);
}

TEST(StitchCorridors, ASinglePointHeadsOnAtItsChainsVelocity) {
  CorridorConfig cfg;  // stitch_gate 2 m, max_gap 1 s, stitch_velocity_window 1 s
  // A truck at 5 m/s: a two-point tracklet, then single detections 0.5 s apart. The second
  // single point is 2.5 m beyond the first: standing, the first would miss it by 2.5 m (> the
  // gate); heading on at the chain's 5 m/s (0 -> 3 m in 0.6 s) it is met exactly.
  const std::vector<ObjectCorridor> in = {tracklet(1, {{0.0, 0.0}, {0.1, 0.5}}), tracklet(2, {{0.6, 3.0}}),
                                          tracklet(3, {{1.1, 5.5}}), tracklet(4, {{1.6, 8.0}})};
  auto out = stitch_corridors(in, cfg);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].points.size(), 5u);
  EXPECT_EQ(out[0].moving_updates, cfg.k_steps + 1);  // 8 m in 1.6 s
  // With the window 1 s, the heading at the fourth comes from the chain's point at or before
  // t = 0.1 s (x 0.5): (5.5 - 0.5) / 1.0 = 5 m/s. A 0 s window uses a corridor's own last
  // segment: the first joins the second (its segment is 5 m/s), the single points stand.
  cfg.stitch_velocity_window = 0.0;
  out = stitch_corridors(in, cfg);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].points.size(), 3u);
  // A negative window is a ConfigError.
  cfg.stitch_velocity_window = -0.1;
  EXPECT_THROW(cfg.validate(), ConfigError);
}

TEST(StitchCorridors, KeepsApartWhatCannotBeOneObject) {
  const CorridorConfig cfg;
  // A parked car's tracklets join, but it does not become dynamic (0.1 m of jitter).
  auto out = stitch_corridors(std::vector<ObjectCorridor>{tracklet(1, {{0.0, 5.0}}), tracklet(2, {{0.5, 5.1}}),
                                                          tracklet(3, {{1.2, 5.0}})},
                              cfg);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].moving_updates, 0);
  // Too late (1.1 s > max_gap), too far (2.5 m > gate), another class, overlapping in time.
  for (const auto& second : {tracklet(2, {{1.2, 0.2}}), tracklet(2, {{0.2, 2.5}}),
                             tracklet(2, {{0.2, 0.0}}, 0, ObjectClass::Pedestrian), tracklet(2, {{0.05, 0.0}, {0.3, 0.1}})}) {
    out = stitch_corridors(std::vector<ObjectCorridor>{tracklet(1, {{0.0, 0.0}, {0.1, 0.0}}), second}, cfg);
    EXPECT_EQ(out.size(), 2u) << second.points.front().t << " " << second.points.front().T_world_obj.translation().x();
  }
  // Two candidates after one tracklet: the nearer one to the prediction joins; the other stays
  // alone (a corridor has at most one successor).
  out = stitch_corridors(std::vector<ObjectCorridor>{tracklet(1, {{0.0, 0.0}}), tracklet(2, {{0.3, 1.5}}, 0, ObjectClass::Car, 0.0),
                                                     tracklet(3, {{0.3, 0.3}}, 0, ObjectClass::Car, 0.2)},
                         cfg);
  ASSERT_EQ(out.size(), 2u);
  for (const ObjectCorridor& c : out) {
    if (c.id == 1) {
      ASSERT_EQ(c.points.size(), 2u);
      EXPECT_NEAR(c.points[1].T_world_obj.translation().x(), 0.3, 1e-12);
    } else {
      EXPECT_EQ(c.id, 2);
    }
  }
  // A bad config is a ConfigError.
  CorridorConfig bad;
  bad.stitch_gate = -1.0;
  EXPECT_THROW(stitch_corridors(std::vector<ObjectCorridor>{}, bad), ConfigError);
}

}  // namespace
}  // namespace liotrack
