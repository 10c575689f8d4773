// A synthetic harbour-like scene rendered in the test: box-shaped boats (two moving, one
// moored), a buoy and a quay wall, seen by a 16-beam LiDAR and a pinhole camera (2D boxes =
// projected 3D boxes with pixel noise) on a platform that moves and rolls/pitches with waves.
// The whole ObstacleTracker runs on it; asserted: one id per moving boat over its visible life,
// static objects flagged static, position and heading errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <optional>
#include <random>
#include <set>

#include <GeographicLib/UTMUPS.hpp>

#include "liotrack/eval/error_stats.hpp"
#include "liotrack/fusion/fusion_run.hpp"
#include "liotrack/fusion/obstacle_tracker.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {


struct SceneObject {
  int id;
  ObjectClass cls;
  Vec3 size;          // l, w, h
  Vec2 p0;            // m, centre at t = 0 (world)
  Vec2 velocity;      // m/s
  double yaw;         // rad, of a static object (moving ones head along their velocity)
  bool detected;      // the camera detector reports it
  [[nodiscard]] Box3 box(double t) const {
    const Vec2 p = p0 + t * velocity;
    const double h = velocity.norm() > 0 ? std::atan2(velocity.y(), velocity.x()) : yaw;
    return {Vec3(p.x(), p.y(), 0.5 * size.z()), size, h};  // bottom at the waterline z = 0
  }
};

// Ray / oriented box intersection (slabs in the box frame); distance or nullopt.
std::optional<double> hit(const Box3& b, const Vec3& o, const Vec3& d) {
  const SE3 T_box_world = b.pose().inverse();
  const Vec3 ob = T_box_world * o;
  const Vec3 db = T_box_world.so3() * d;
  double t0 = 0.0;
  double t1 = 1e9;
  for (int i = 0; i < 3; ++i) {
    const double h = 0.5 * b.size[i];
    if (std::abs(db[i]) < 1e-12) {
      if (std::abs(ob[i]) > h) return std::nullopt;
      continue;
    }
    double a = (-h - ob[i]) / db[i];
    double c = (h - ob[i]) / db[i];
    if (a > c) std::swap(a, c);
    t0 = std::max(t0, a);
    t1 = std::min(t1, c);
    if (t0 > t1) return std::nullopt;
  }
  return t0 > 0.0 ? std::optional<double>(t0) : std::nullopt;
}

struct Scene {
  std::vector<SceneObject> objects;
  Camera camera;
  // Platform: 2 m/s along +x with a slow turn, waves: roll 3 deg at 0.25 Hz, pitch 2 deg at 0.2 Hz.
  [[nodiscard]] SE3 T_world_lidar(double t) const {
    const double yaw = 0.02 * t;
    const Vec3 p(2.0 * t, 0.1 * t * t, 2.0 + 0.1 * std::sin(2 * kPi * 0.3 * t));
    const SO3 R = SO3::from_rpy(3 * kDeg * std::sin(2 * kPi * 0.25 * t), 2 * kDeg * std::sin(2 * kPi * 0.2 * t), yaw);
    return {R, p};
  }
};

Scene make_scene() {
  Scene s;
  // id, class, size (l w h), p0, velocity, yaw, detected. Chosen so that no detected object
  // hides another for long (the buoy briefly covers part of boat 1).
  s.objects = {
      {1, ObjectClass::Boat, {6.0, 2.4, 2.0}, {50.0, 14.0}, {0.0, -3.0}, 0.0, true},    // crossing left to right
      {2, ObjectClass::Boat, {4.5, 2.0, 1.6}, {20.0, -18.0}, {2.0, 2.0}, 0.0, true},    // crossing ahead, right
      {3, ObjectClass::Boat, {8.0, 3.0, 2.5}, {26.0, 16.0}, {0.0, 0.0}, 0.1, true},     // moored at the quay
      {4, ObjectClass::Buoy, {1.0, 1.0, 1.5}, {18.0, 3.0}, {0.0, 0.0}, 0.0, true},      // buoy
      {5, ObjectClass::Unknown, {80.0, 1.5, 2.0}, {45.0, 21.0}, {0.0, 0.0}, 0.0, false},  // quay wall
  };
  s.camera.P << 700, 0, 640, 0, 0, 700, 360, 0, 0, 0, 1, 0;
  s.camera.width = 1280;
  s.camera.height = 720;
  Mat3 R;  // camera x right = -lidar y, y down = -lidar z, z forward = lidar x
  R << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  s.camera.T_cam_lidar = SE3(SO3::from_matrix(R), Vec3(0, -0.1, -0.2));
  return s;
}

struct Sweep {
  std::vector<Vec3> points;  // LiDAR frame
  std::vector<int> object;   // index into Scene::objects, -1 for a water return
};

// A 16-beam sweep (elevations -15..15 deg, 0.2 deg azimuth) at time t; water returns nothing
// except a few spurious points; 2 cm range noise.
Sweep render_sweep(const Scene& s, double t) {
  std::normal_distribution<double> noise(0.0, 0.02);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const SE3 T = s.T_world_lidar(t);
  std::vector<Box3> boxes;
  for (const SceneObject& o : s.objects) boxes.push_back(o.box(t));
  Sweep out;
  for (int beam = 0; beam < 16; ++beam) {
    const double el = (-15.0 + 2.0 * beam) * kDeg;
    for (int a = 0; a < 1800; ++a) {
      const double az = a * 0.2 * kDeg - kPi;
      const Vec3 d_lidar(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const Vec3 d = T.so3() * d_lidar;
      double best = 100.0;
      int which = -1;
      for (std::size_t i = 0; i < boxes.size(); ++i) {
        if (const auto r = hit(boxes[i], T.translation(), d); r && *r < best) {
          best = *r;
          which = static_cast<int>(i);
        }
      }
      if (which >= 0) {
        out.points.push_back((best + noise(testing::rng())) * d_lidar);
        out.object.push_back(which);
      } else if (d.z() < 0.0 && uni(testing::rng()) < 0.002) {
        const double r = -T.translation().z() / d.z();  // a spurious water return
        if (r < 60.0) {
          out.points.push_back(r * d_lidar);
          out.object.push_back(-1);
        }
      }
    }
  }
  return out;
}

// 2D boxes of the detected objects that the LiDAR sees (>= 8 hits, a proxy for visibility):
// the projected 3D box, narrowed to the columns of its visible hits (+-4 px) as a detector
// boxes the visible part; 1.5 px noise on each edge.
std::vector<Detection2D> render_boxes(const Scene& s, const Sweep& sweep, double t, int frame) {
  std::normal_distribution<double> noise(0.0, 1.5);
  const SE3 T_cam_world = s.camera.T_cam_lidar * s.T_world_lidar(t).inverse();
  std::vector<Detection2D> out;
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const SceneObject& o = s.objects[i];
    if (!o.detected) continue;
    Box2 b{1e9, 1e9, -1e9, -1e9};
    bool front = true;
    for (const Vec3& c : o.box(t).corners()) {
      const auto px = s.camera.project(T_cam_world * c);
      if (!px) {
        front = false;
        break;
      }
      b = {std::min(b.x1, px->x()), std::min(b.y1, px->y()), std::max(b.x2, px->x()), std::max(b.y2, px->y())};
    }
    if (!front) continue;
    int hits = 0;
    double u0 = 1e9;
    double u1 = -1e9;
    for (std::size_t k = 0; k < sweep.points.size(); ++k) {
      if (sweep.object[k] != static_cast<int>(i)) continue;
      const auto px = s.camera.project(s.camera.T_cam_lidar * sweep.points[k]);
      if (!px || px->x() < 0 || px->x() > s.camera.width || px->y() < 0 || px->y() > s.camera.height) continue;
      ++hits;
      u0 = std::min(u0, px->x());
      u1 = std::max(u1, px->x());
    }
    if (hits < 8) continue;
    b.x1 = std::max(b.x1, u0 - 4.0);
    b.x2 = std::min(b.x2, u1 + 4.0);
    Detection2D d;
    d.image_id = frame;
    d.bbox = {b.x1 + noise(testing::rng()), b.y1 + noise(testing::rng()), b.x2 + noise(testing::rng()),
              b.y2 + noise(testing::rng())};
    d.category = std::string(to_string(o.cls));
    d.track_id = o.id;
    out.push_back(d);
  }
  return out;
}

TEST(SyntheticScene, EveryBoatTrackedStaticOnesStaticErrorsBounded) {
  const Scene scene = make_scene();
  ObstacleTrackerConfig cfg;
  cfg.inertial_z_up = true;
  cfg.ground.sensor_height = 2.0;
  cfg.ground.margin = 0.3;
  cfg.measurement.vertical_resolution = 2.0;  // the 16-beam scanner below
  ObstacleTracker tracker(scene.camera, cfg);
  std::map<int, std::set<int>> ids_of;          // scene object -> obstacle ids that took its box
  std::map<int, int> frames_tracked;            // scene object -> frames with a confirmed obstacle
  std::map<int, int> frames_visible;            // scene object -> frames with an untruncated box
  std::map<int, std::vector<double>> pos_err;   // within 50 m
  std::map<int, std::vector<double>> yaw_err;
  std::map<int, MotionState> last_motion;
  std::map<int, std::set<int>> boxes_of;       // obstacle id -> scene objects whose boxes it took
  std::set<int> moving_ids;                    // obstacles ever reported as moving
  const int n = 60;
  for (int k = 0; k < n; ++k) {
    const double t = 0.1 * k;
    Frame f;
    f.index = static_cast<std::size_t>(k);
    f.stamp = t;
    const Sweep sweep = render_sweep(scene, t);
    f.cloud.points = sweep.points;
    f.detections_2d = render_boxes(scene, sweep, t, k);
    const SE3 T = scene.T_world_lidar(t);
    const ObstacleFrame of = tracker.process(f, T);
    // Visible = a box not cut by the image border (tracks start from those; see
    // ObstacleTrackManagerConfig::birth_from_truncated).
    for (const Detection2D& d : f.detections_2d) {
      if (d.bbox.x1 > 2.0 && d.bbox.x2 < scene.camera.width - 2.0) ++frames_visible[d.track_id];
    }
    for (const Obstacle& o : of.obstacles) {
      if (o.motion == MotionState::Moving) moving_ids.insert(o.id);
      if (o.label_track_id >= 0) boxes_of[o.id].insert(o.label_track_id);
      if (o.label_track_id < 0 || o.state != TrackState::Confirmed) continue;
      const SceneObject& so = scene.objects[static_cast<std::size_t>(o.label_track_id - 1)];
      ids_of[so.id].insert(o.id);
      ++frames_tracked[so.id];
      last_motion[so.id] = o.motion;
      const Box3 gt = so.box(t);
      if ((gt.center - T.translation()).head<2>().norm() <= 50.0) {
        pos_err[so.id].push_back((o.position - gt.center.head<2>()).norm());
        yaw_err[so.id].push_back(std::abs(so.velocity.norm() > 0 ? angle_diff(o.heading, gt.yaw)
                                                                : angle_diff_mod_pi(o.heading, gt.yaw)));
      }
    }
  }
  for (const int id : {1, 2, 3, 4}) {
    SCOPED_TRACE("object " + std::to_string(id));
    ASSERT_GT(frames_visible[id], 20);
    EXPECT_EQ(ids_of[id].size(), 1u);  // one id over the visible life
    // Tracked (confirmed and updated) in all but the first min_hits - 1 frames and a few misses.
    EXPECT_GE(frames_tracked[id], frames_visible[id] - 2 - 4);
    const double pe = compute_error_stats(pos_err[id]).median;
    const double ye = compute_error_stats(yaw_err[id]).median;
    std::printf("object %d: visible %d frames, tracked %d, median position error %.3f m, heading error %.2f deg\n", id,
                frames_visible[id], frames_tracked[id], pe, ye / kDeg);
    EXPECT_LE(pe, 0.5);
    if (id != 4) {  // the square buoy has no heading
      EXPECT_LE(ye, 10.0 * kDeg);
    }
  }
  EXPECT_EQ(last_motion[1], MotionState::Moving);
  EXPECT_EQ(last_motion[2], MotionState::Moving);
  EXPECT_EQ(last_motion[3], MotionState::Static);
  EXPECT_EQ(last_motion[4], MotionState::Static);
  // Nothing static (moored boat, buoy, wall) is ever reported as moving: every obstacle that
  // was ever Moving took only boxes of the moving boats.
  for (const int id : moving_ids) {
    for (const int object : boxes_of[id]) EXPECT_TRUE(object == 1 || object == 2) << "obstacle " << id;
  }
}


// Frames served from memory.
class VectorDataset : public Dataset {
 public:
  VectorDataset(std::vector<Frame> frames, const Camera& cam) : frames_(std::move(frames)) {
    info_.name = "synthetic harbour";
    info_.num_frames = frames_.size();
    info_.has_gnss = true;
    info_.has_detections_2d = true;
    calib_.camera = cam;
  }
  [[nodiscard]] const DatasetInfo& info() const override { return info_; }
  [[nodiscard]] const Calibration& calibration() const override { return calib_; }
  [[nodiscard]] Frame frame(std::size_t i) const override { return frames_.at(i); }

 private:
  std::vector<Frame> frames_;
  DatasetInfo info_;
  Calibration calib_;
};

TEST(SyntheticScene, TelemetryRouteWithAGapAndABadFix) {
  // The scene's world is taken as the UTM grid of zone 32 (near Genoa): easting = E0 + x,
  // northing = N0 + y. Fixes: latitude/longitude by GeographicLib's inverse UTM, ENU/FLU
  // attitude with the yaw from true north (grid yaw minus the convergence), so that the
  // projector's grid_yaw has something to undo. The LiDAR is FLU on the vessel ("FLU").
  const Scene scene = make_scene();
  const double E0 = 493000.0;
  const double N0 = 4916000.0;
  std::vector<Frame> frames;
  for (int k = 0; k < 60; ++k) {
    const double t = 0.1 * k;
    Frame f;
    f.index = static_cast<std::size_t>(k);
    f.stamp = t;
    const Sweep sweep = render_sweep(scene, t);
    f.cloud.points = sweep.points;
    f.detections_2d = render_boxes(scene, sweep, t, k);
    const SE3 T = scene.T_world_lidar(t);
    if (k < 30 || k >= 40) {  // a 1 s telemetry gap
      GnssFix fix;
      fix.t = t;
      double lat = 0.0, lon = 0.0, gamma = 0.0, scale = 1.0;
      GeographicLib::UTMUPS::Reverse(32, true, E0 + T.translation().x(), N0 + T.translation().y(), lat, lon, gamma, scale);
      fix.latitude = k == 15 ? std::numeric_limits<double>::quiet_NaN() : lat;
      fix.longitude = lon;
      fix.altitude = T.translation().z();
      fix.rpy = (SO3::rot_z(-gamma * kDeg) * T.so3()).rpy();
      fix.attitude_convention = AttitudeConvention::EnuFlu;
      f.gnss.push_back(fix);
    }
    frames.push_back(std::move(f));
  }
  const VectorDataset data(std::move(frames), scene.camera);
  FusionRunConfig cfg;
  cfg.poses = PoseSource::Telemetry;
  cfg.telemetry.lidar_axes = "FLU";
  cfg.tracker.ground.sensor_height = 2.0;
  cfg.tracker.measurement.vertical_resolution = 2.0;
  std::vector<std::string> warnings;
  const FusionResult r = track_obstacles(data, cfg, [&](const std::string& w) { warnings.push_back(w); });
  ASSERT_EQ(r.frames.size(), 60u);
  // Frame 30 holds the fix of frame 29 (0.1 s <= max_extrapolation); 31-39 have no pose.
  EXPECT_EQ(r.skipped_frames, 9u);
  auto has = [&](const std::string& what) {
    return std::any_of(warnings.begin(), warnings.end(), [&](const std::string& w) { return w.find(what) != std::string::npos; });
  };
  EXPECT_TRUE(has("non-finite"));  // the NaN latitude of frame 15
  EXPECT_TRUE(has("gap"));
  EXPECT_TRUE(has("no platform pose"));
  // Positions in NED relative to the first fix: n = y - y(0), e = x - x(0).
  const Vec3 p0 = scene.T_world_lidar(0.0).translation();
  std::map<int, std::vector<double>> err;
  std::map<int, std::vector<double>> yaw_err;
  for (const ObstacleFrame& of : r.frames) {
    const double t = of.stamp;
    for (const Obstacle& o : of.obstacles) {
      if (o.label_track_id < 0 || o.state != TrackState::Confirmed) continue;
      const SceneObject& so = scene.objects[static_cast<std::size_t>(o.label_track_id - 1)];
      const Box3 gt = so.box(t);
      const Vec2 gt_ned(gt.center.y() - p0.y(), gt.center.x() - p0.x());
      err[so.id].push_back((o.position - gt_ned).norm());
      if (so.velocity.norm() > 0) yaw_err[so.id].push_back(std::abs(angle_diff(o.heading, kPi / 2 - gt.yaw)));
    }
  }
  for (const int id : {1, 2, 3, 4}) {
    ASSERT_FALSE(err[id].empty()) << id;
    std::printf("telemetry route, object %d: median position error %.3f m over %zu frames\n", id, compute_error_stats(err[id]).median,
                err[id].size());
    EXPECT_LE(compute_error_stats(err[id]).median, 0.5) << id;
  }
  for (const int id : {1, 2}) EXPECT_LE(compute_error_stats(yaw_err[id]).median, 10.0 * kDeg) << id;
  // The platform trajectory is the NED pose of the LiDAR: it starts at the origin.
  ASSERT_FALSE(r.platform.empty());
  EXPECT_LT(r.platform[0].T_world_body.translation().norm(), 1e-6);
}

}  // namespace
}  // namespace liotrack
