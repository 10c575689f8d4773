// The joint ego-object window: a static landmark object seen with noise-free detections
// corrects a perturbed ego pose when it is tightly coupled (full) and leaves it alone when the
// ego is held fixed (loose), through the real tracker, ObjectWindow and Smoother.

#include <gtest/gtest.h>

#include <optional>
#include <vector>

#include "liotrack/core/errors.hpp"
#include "liotrack/odometry/lio_odometry.hpp"
#include "liotrack/odometry/motion_factors.hpp"
#include "liotrack/odometry/smoother.hpp"
#include "liotrack/pipeline/lio_track.hpp"
#include "liotrack/pipeline/object_window.hpp"
#include "liotrack/tracking/tracker.hpp"

namespace liotrack {
namespace {

struct LandmarkRun {
  double error_before = 0.0;  // m, ego translation error of the last sweep before the solve
  double error_after = 0.0;   // m, after
  double yaw_error_after = 0.0;  // rad
  std::vector<int> tight;     // tightly coupled ids at the last sweep
};

// Ego drives along x at 5 m/s (LiDAR-only states: x<k>/pose is T_world_lidar), a parked car at
// (15, 6, -0.9) with yaw 0.4 is detected exactly at every sweep. Sweeps 0..N-2 have their ego
// poses constant at the truth; sweep N-1's pose starts perturbed by `delta` and only a weak
// between factor (sigma 100 m, 10 rad) from sweep N-2 carries the perturbed odometry. (With
// sigma 5 m / 1 rad only ~40 % of a 0.25 m error is corrected: one NDD landmark with the
// printed box variances is a weak constraint, docs/lio_track.md.)
LandmarkRun run_landmark(CouplingMode mode, const SE3& delta) {
  constexpr int kSweeps = 12;
  constexpr double kDt = 0.1;
  JointConfig jc;
  jc.coupling = mode;
  jc.detection_loss = 0.0;
  TrackerConfig tc;
  Tracker tracker(tc);
  ObjectWindow window(jc, tc.ndd, SE3());
  SmootherConfig sc;
  sc.max_iterations = 50;
  sc.max_solver_time = 10.0;
  sc.function_tolerance = 1e-12;
  sc.parameter_tolerance = 1e-12;
  Smoother smoother(sc);
  const SE3 T_world_obj = SE3::from_xyz_yaw(Vec3(15.0, 6.0, -0.9), 0.4);
  const Vec3 size(4.2, 1.8, 1.5);
  LandmarkRun out;
  for (int k = 0; k < kSweeps; ++k) {
    const double t = kDt * k;
    const SE3 T_true = SE3::from_translation(Vec3(5.0 * t, 0.0, 0.0));
    const bool last = k == kSweeps - 1;
    const std::string x = LioOdometry::state_block(static_cast<std::size_t>(k), "pose");
    const SE3 T_init = last ? T_true * delta : T_true;
    smoother.add_pose_block(x, T_init);
    if (!last) {
      smoother.set_constant(x, true);
    } else {
      const std::string prev = LioOdometry::state_block(static_cast<std::size_t>(k - 1), "pose");
      const SE3 T_prev = smoother.pose(prev);
      smoother.add_factor(std::make_shared<PoseBetweenFactor>(T_prev.inverse() * T_init,
                                                              (Vec6() << 100, 100, 100, 10, 10, 10).finished()),
                          {prev, x});
    }
    Object3D det;
    det.cls = ObjectClass::Car;
    det.score = 2.0;  // above TrackerConfig::high_score (1): starts a track
    det.box = Box3::from_pose(T_true.inverse() * T_world_obj, size);
    const std::vector<Object3D> dets{det};
    const TrackerStep step = tracker.update(t, dets, smoother.pose(x));
    std::vector<int> tight = window.add_sweep(smoother, static_cast<std::size_t>(k), t, tracker.tracks(), step, dets);
    if (last) {
      out.error_before = (smoother.pose(x).translation() - T_true.translation()).norm();
      out.tight = tight;
    }
    const SolveSummary s = smoother.solve();
    EXPECT_TRUE(s.usable) << k;
    window.read_back(smoother);
    if (last) {
      const SE3 T = smoother.pose(x);
      out.error_after = (T.translation() - T_true.translation()).norm();
      out.yaw_error_after = std::abs(angle_diff(heading(T.so3()), heading(T_true.so3())));
    }
  }
  return out;
}

TEST(ObjectWindow, StaticLandmarkCorrectsTheEgoOnlyWhenTightlyCoupled) {
  const SE3 delta = SE3::from_xyz_yaw(Vec3(0.2, -0.15, 0.0), 0.01);
  const double perturbation = delta.translation().norm();
  // The parked car is slow: r_S (NDD) is its factor.
  const LandmarkRun full = run_landmark(CouplingMode::Full, delta);
  ASSERT_EQ(full.tight.size(), 1u);  // confirmed, consistent, >= 6 hits: coupled
  EXPECT_NEAR(full.error_before, perturbation, 1e-9);
  // The weak odometry prior against the chain of exact detections: measured 2.0 mm and 1.6e-4 rad
  // (limits ~3x: 6 mm, 5e-4 rad).
  EXPECT_LT(full.error_after, 0.006);
  EXPECT_LT(full.yaw_error_after, 5e-4);

  const LandmarkRun loose = run_landmark(CouplingMode::Loose, delta);
  EXPECT_TRUE(loose.tight.empty());
  // Ego held fixed in the object factors: only its own prior acts, which it satisfies.
  EXPECT_NEAR(loose.error_after, perturbation, 1e-6);
}

TEST(JointConfig, RejectsBadValues) {
  JointConfig c;
  c.sigma_motion[2] = 0.0;
  EXPECT_THROW(c.validate(), ConfigError);
  c = {};
  c.sigma_fast = {0.3, 0.3, 0.2};  // three values, six needed
  EXPECT_THROW(c.validate(), ConfigError);
  c = {};
  c.ndd_weight = -1.0;
  EXPECT_THROW(c.validate(), ConfigError);
  c = {};
  c.tight_velocity_steps = 1;
  EXPECT_THROW(c.validate(), ConfigError);
  LioTrackConfig l;
  l.corridor.margin = -1.0;
  EXPECT_THROW(l.validate(), ConfigError);
}

}  // namespace
}  // namespace liotrack
