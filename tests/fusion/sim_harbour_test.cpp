// The fusion on the simulator's harbour scene (liotrack::sim, config/sim/harbour.yaml values):
// an integration check through the Dataset interface, with the numbers printed. The
// simulator's 2D boxes carry no ground-truth track id, so obstacles are matched to the nearest
// labelled object within 3 m.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <set>

#include "liotrack/fusion/fusion_run.hpp"
#include "liotrack/sim/sim_dataset.hpp"
#include "liotrack/sim/simulator.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? std::nan("") : v[v.size() / 2];
}

ScenarioConfig harbour(double duration) {
  ScenarioConfig sc;
  sc.scene = SceneKind::Harbour;
  sc.duration = duration;
  sc.ego_speed = 2.5;
  sc.traffic_speed = 4.0;
  sc.mount_height = 2.0;
  sc.lidar.model = "vlp16";
  sc.lidar.beams = 16;
  sc.lidar.elevations = {-15, -13, -11, -9, -7, -5, -3, -1, 1, 3, 5, 7, 9, 11, 13, 15};
  sc.camera.width = 1032;
  sc.camera.height = 778;
  sc.camera.fx = 900;
  sc.camera.fy = 900;
  sc.camera.cx = 516;
  sc.camera.cy = 389;
  sc.gnss.attitude_convention = AttitudeConvention::NedFrd;
  sc.threads = 1;
  return sc;
}

TEST(SimHarbour, RunsAndReportsNoStaticObjectAsMoving) {
  const SimDataset data(simulate(harbour(30.0)));
  FusionRunConfig cfg;
  cfg.poses = PoseSource::GroundTruth;
  cfg.tracker.ground.sensor_height = 2.0;
  cfg.tracker.measurement.vertical_resolution = 2.0;
  const FusionResult r = track_obstacles(data, cfg);
  ASSERT_EQ(r.frames.size(), data.size());
  EXPECT_EQ(r.skipped_frames, 0u);
  std::map<int, std::set<int>> ids;
  std::vector<double> pos_err;
  std::vector<double> yaw_err;
  std::size_t moving_reports = 0;
  for (const ObstacleFrame& of : r.frames) {
    const Frame f = data.frame(of.frame_index);
    for (const Obstacle& o : of.obstacles) {
      ASSERT_TRUE(o.position.allFinite() && o.velocity.allFinite() && std::isfinite(o.heading));
      if (o.motion != MotionState::Moving) continue;
      ++moving_reports;
      // The nearest labelled object within 3 m of a moving obstacle must itself move.
      const Object3D* near = nullptr;
      double best = 3.0;
      for (const Object3D& gt : f.objects_gt) {
        const double d = (o.position - (of.T_inertial_lidar * gt.box.center).head<2>()).norm();
        if (d < best) {
          best = d;
          near = &gt;
        }
      }
      if (near) {
        EXPECT_GT(near->velocity.norm(), 0.3) << "frame " << of.frame_index << ": obstacle " << o.id
                                              << " reported moving on a static " << to_string(near->cls);
      }
    }
    for (const Object3D& gt : f.objects_gt) {
      if (gt.cls != ObjectClass::Boat) continue;
      const Vec2 c = (of.T_inertial_lidar * gt.box.center).head<2>();
      const Obstacle* m = nullptr;
      for (const Obstacle& o : of.obstacles) {
        if (o.state == TrackState::Confirmed && (o.position - c).norm() < 3.0 &&
            (!m || (o.position - c).norm() < (m->position - c).norm())) {
          m = &o;
        }
      }
      if (!m) continue;
      ids[gt.id].insert(m->id);
      if (gt.box.center.head<2>().norm() <= 50.0) {
        pos_err.push_back((m->position - c).norm());
        yaw_err.push_back(std::abs(angle_diff_mod_pi(m->heading, gt.box.transformed(of.T_inertial_lidar).yaw)));
      }
    }
  }
  std::printf("harbour 30 s, ground-truth poses: %zu boat samples within 50 m, median position error %.3f m, "
              "heading error (mod 180) %.2f deg; %zu moving reports\n",
              pos_err.size(), median(pos_err), median(yaw_err) * 180.0 / std::numbers::pi, moving_reports);
  for (const auto& [gid, s] : ids) std::printf("  boat %d: %zu obstacle ids\n", gid, s.size());
}

}  // namespace
}  // namespace liotrack
