// The joint ego-object window: a static landmark object seen with noise-free detections
// corrects a perturbed ego pose when it is tightly coupled (full) and leaves it alone when the
// ego is held fixed (loose), through the real tracker, ObjectWindow and Smoother.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include "liotrack/core/errors.hpp"
#include "liotrack/odometry/lio_odometry.hpp"
#include "liotrack/odometry/motion_factors.hpp"
#include "liotrack/odometry/smoother.hpp"
#include "liotrack/pipeline/lio_track.hpp"
#include "liotrack/pipeline/object_factors.hpp"
#include "liotrack/pipeline/object_window.hpp"
#include "liotrack/tracking/tracker.hpp"
#include "odometry/factor_check.hpp"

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

// A parked car seen for 60 sweeps with noisy detections (0.15 m on x and y, deterministic),
// the ego fixed at the truth, an object window of 5 states. Returns the RMS position error of
// the window's newest state over the last 30 sweeps, and (eskf_rms) that of the ESKF.
struct WindowMemory {
  double window_rms = 0.0;
  double eskf_rms = 0.0;
  double mean_rms = 0.0;  // the running mean of all detections so far (the ideal static estimate)
};
WindowMemory run_parked(bool eskf_prior) {
  constexpr int kSweeps = 60;
  JointConfig jc;
  jc.coupling = CouplingMode::Loose;
  jc.object_window = 5;
  jc.eskf_prior = eskf_prior;
  TrackerConfig tc;
  Tracker tracker(tc);
  ObjectWindow window(jc, tc.ndd, SE3());
  Smoother smoother(SmootherConfig{});
  const SE3 T_world_obj = SE3::from_xyz_yaw(Vec3(12.0, 5.0, -0.9), 0.4);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.15);
  Vec3 sum = Vec3::Zero();
  double sq_window = 0.0, sq_eskf = 0.0, sq_mean = 0.0;
  for (int k = 0; k < kSweeps; ++k) {
    const double t = 0.1 * k;
    const std::string x = LioOdometry::state_block(static_cast<std::size_t>(k), "pose");
    smoother.add_pose_block(x, SE3());
    smoother.set_constant(x, true);
    Object3D det;
    det.cls = ObjectClass::Car;
    det.score = 2.0;
    const Vec3 c = T_world_obj.translation() + Vec3(noise(rng), noise(rng), 0.0);
    det.box = Box3::from_pose(SE3(T_world_obj.so3(), c), Vec3(4.2, 1.8, 1.5));
    sum += c;
    const std::vector<Object3D> dets{det};
    const TrackerStep step = tracker.update(t, dets, SE3());
    window.add_sweep(smoother, static_cast<std::size_t>(k), t, tracker.tracks(), step, dets);
    EXPECT_TRUE(smoother.solve().usable) << k;
    window.read_back(smoother);
    if (k < kSweeps - 30) continue;
    const auto seen = window.observed_at(static_cast<std::size_t>(k));
    EXPECT_EQ(seen.size(), 1u);
    if (seen.empty()) continue;
    const Vec3 truth = T_world_obj.translation();
    sq_window += (seen[0]->states.back().T_world_obj.translation() - truth).head<2>().squaredNorm();
    sq_eskf += (tracker.tracks().front().pose().translation() - truth).head<2>().squaredNorm();
    sq_mean += (sum / (k + 1) - truth).head<2>().squaredNorm();
  }
  return {std::sqrt(sq_window / 30), std::sqrt(sq_eskf / 30), std::sqrt(sq_mean / 30)};
}

TEST(ObjectWindow, TheOldestStatePriorKeepsWhatLeftTheWindow) {
  const WindowMemory with = run_parked(true);
  const WindowMemory without = run_parked(false);
  std::printf("newest-state RMS: window %.4f m with the ESKF prior, %.4f m without; ESKF %.4f m; mean of all %.4f m\n",
              with.window_rms, without.window_rms, with.eskf_rms, with.mean_rms);
  // Without the prior the window knows its last 5 detections only; with it, it keeps the
  // ESKF's whole history and localises as well as the ESKF. Measured: 0.132 m with, 0.160 m
  // without, ESKF 0.130 m (the mean of all detections, 0.028 m, shows how little the ESKF,
  // tuned for accelerating cars, averages a parked one).
  EXPECT_LT(with.window_rms, 0.9 * without.window_rms);
  EXPECT_LT(with.window_rms, 1.1 * with.eskf_rms);
}

// turn_heading: the same motion and the same prior, expressed for the heading turned by pi.
TEST(ObjectWindow, TurningAStateKeepsItsMotionAndItsPrior) {
  using Mat12 = Eigen::Matrix<double, 12, 12>;
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  const auto vec = [&](double scale) {
    Vec6 v;
    for (int i = 0; i < 6; ++i) v[i] = scale * n(rng);
    return v;
  };
  for (int trial = 0; trial < 10; ++trial) {
    ObjectState s;
    s.T_world_obj = SE3::exp(vec(2.0));
    s.xi = vec(3.0);
    s.T_world_obj_eskf = s.T_world_obj * SE3::exp(0.1 * vec(1.0));
    s.xi_eskf = s.xi + 0.2 * vec(1.0);
    Mat12 A;
    for (int c = 0; c < 12; ++c) A.col(c) << vec(0.3), vec(0.3);
    s.P_eskf = A * A.transpose() + 0.01 * Mat12::Identity();
    ObjectState t = s;
    turn_heading(t);
    const SE3 flip(SO3::rot_z(std::numbers::pi), Vec3::Zero());
    // The same motion over 0.7 s (Eq. 1), and the same box centre.
    const SE3 a = s.T_world_obj * SE3::exp(s.xi * 0.7);
    const SE3 b = t.T_world_obj * SE3::exp(t.xi * 0.7);
    EXPECT_LT((a.translation() - b.translation()).norm(), 1e-9) << trial;
    EXPECT_LT((a * flip).so3().minus(b.so3()).norm(), 1e-9) << trial;
    // The prior's Mahalanobis distance at a state and at that state turned.
    const ObjectStatePrior before(s.T_world_obj_eskf, s.xi_eskf, s.P_eskf);
    const ObjectStatePrior after(t.T_world_obj_eskf, t.xi_eskf, t.P_eskf);
    const SE3 T = s.T_world_obj_eskf * SE3::exp(0.3 * vec(1.0));
    const Vec6 xi = s.xi_eskf + vec(0.5);
    const Vec6 sign = (Vec6() << -1, -1, 1, -1, -1, 1).finished();
    const double r0 = testing::factor_residual(before, {testing::pose_block(T), testing::vector_block(xi)}).squaredNorm();
    const double r1 =
        testing::factor_residual(after, {testing::pose_block(T * flip), testing::vector_block(xi.cwiseProduct(sign))}).squaredNorm();
    EXPECT_NEAR(r0, r1, 1e-9 * std::max(1.0, r0)) << trial;
  }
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
