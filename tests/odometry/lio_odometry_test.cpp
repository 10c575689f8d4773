// The pipeline end to end on simulated drives (ray-cast street, exact IMU): LiDAR-only and LIO
// accuracy against ground truth, LIO against the constant-velocity model under aggressive
// motion, the window hook, and every kind of bad input.
#include <gtest/gtest.h>

#include <algorithm>

#include "liotrack/odometry/lio_odometry.hpp"
#include "liotrack/odometry/smoother.hpp"
#include "synthetic.hpp"

namespace liotrack {
namespace {

using testing::frame_errors;
using testing::make_sequence;
using testing::SequenceSpec;

struct RunResult {
  std::vector<SE3> poses;
  std::vector<OdometryStep> steps;
  std::vector<std::string> warnings;
  [[nodiscard]] bool warned(const std::string& what) const {
    return std::any_of(warnings.begin(), warnings.end(),
                       [&](const std::string& w) { return w.find(what) != std::string::npos; });
  }
};

RunResult run(const std::vector<Frame>& frames, const OdometryConfig& cfg, const SE3& T_body_lidar) {
  RunResult r;
  Calibration calib;
  calib.T_lidar_imu = T_body_lidar.inverse();
  LioOdometry odom(cfg, calib, [&](const std::string& w) { r.warnings.push_back(w); });
  for (const Frame& f : frames) {
    r.steps.push_back(odom.process(f));
    r.poses.push_back(r.steps.back().T_world_lidar);
  }
  return r;
}

OdometryConfig lio_config() {
  OdometryConfig cfg;
  cfg.mode = OdometryMode::Lio;
  return cfg;
}
OdometryConfig lidar_only_config() {
  OdometryConfig cfg;
  cfg.mode = OdometryMode::LidarOnly;
  return cfg;
}

// A smooth urban drive, 6 m/s with gentle turns.
const SequenceSpec& smooth_spec() {
  static const SequenceSpec spec = [] {
    SequenceSpec s;
    s.trajectory.v0 = Vec3(6.0, 0.0, 0.0);
    s.trajectory.amp = Vec3(0.5, 1.0, 0.05);
    s.trajectory.rpy_amp = Vec3(0.02, 0.02, 0.2);
    s.frames = 40;
    s.bias = ImuBiasEstimate{Vec3(0.05, -0.03, 0.02), Vec3(0.002, -0.001, 0.0015)};
    return s;
  }();
  return spec;
}
const std::vector<Frame>& smooth_frames() {
  static const std::vector<Frame> frames = make_sequence(smooth_spec());
  return frames;
}

TEST(LioOdometry, LidarOnlyTracksASmoothDrive) {
  const RunResult r = run(smooth_frames(), lidar_only_config(), smooth_spec().T_body_lidar);
  const auto e = frame_errors(smooth_frames(), r.poses);
  // Exact ray-cast surfaces, de-skewed with the constant-velocity model: 1 cm and 0.05 deg.
  EXPECT_LT(e.trans_rmse, 0.01);
  EXPECT_LT(e.rot_rmse, 0.05 * std::numbers::pi / 180);
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  for (const auto& s : r.steps) {
    EXPECT_FALSE(s.lio);
    EXPECT_EQ(s.status, OdometryStatus::Tracking);
  }
}

// Coarse to fine (fine_registration_voxel): the pose from a few more iterations on the sweep
// at a finer voxel. Both ways a sweep can enter the window (its pose with the coarse stage's
// information, or its points with their weights scaled to the coarse stage's total) track the
// drive more closely than the coarse stage alone.
TEST(LioOdometry, CoarseToFineTracksASmoothDrive) {
  for (const LidarFactorKind kind : {LidarFactorKind::Pose, LidarFactorKind::Points}) {
    SCOPED_TRACE(kind == LidarFactorKind::Pose ? "pose" : "points");
    OdometryConfig coarse = lidar_only_config();
    coarse.lidar_factor = kind;
    OdometryConfig fine = coarse;
    fine.fine_registration_voxel = 0.5;
    fine.fine_iterations = 3;
    const RunResult rc = run(smooth_frames(), coarse, smooth_spec().T_body_lidar);
    const RunResult rf = run(smooth_frames(), fine, smooth_spec().T_body_lidar);
    const auto ec = frame_errors(smooth_frames(), rc.poses);
    const auto ef = frame_errors(smooth_frames(), rf.poses);
    const std::string tag = kind == LidarFactorKind::Pose ? "pose_" : "points_";
    RecordProperty(tag + "coarse_trans_m", std::to_string(ec.trans_rmse));
    RecordProperty(tag + "fine_trans_m", std::to_string(ef.trans_rmse));
    // Exact surfaces: the finer sweep fits them better than the 1.5 m voxels.
    EXPECT_LT(ef.trans_rmse, ec.trans_rmse);
    EXPECT_LT(ef.trans_rmse, 0.01);
    EXPECT_LT(ef.rot_rmse, 0.05 * std::numbers::pi / 180);
    EXPECT_TRUE(rf.warnings.empty()) << rf.warnings.front();
    double moved = 0.0;
    for (std::size_t k = 0; k < rf.poses.size(); ++k) {
      EXPECT_EQ(rf.steps[k].status, OdometryStatus::Tracking) << k;
      moved = std::max(moved, (rf.poses[k].translation() - rc.poses[k].translation()).norm());
    }
    EXPECT_GT(moved, 1e-4);
  }
}

TEST(LioOdometry, LioInitialisesAndTracksASmoothDrive) {
  const RunResult r = run(smooth_frames(), lio_config(), smooth_spec().T_body_lidar);
  ASSERT_TRUE(r.warned("IMU initialised"));
  const auto it = std::find_if(r.steps.begin(), r.steps.end(), [](const OdometryStep& s) { return s.lio; });
  ASSERT_NE(it, r.steps.end());
  EXPECT_LE(it - r.steps.begin(), 15);  // after init_duration (1 s = 10 sweeps) and a few more
  const auto e = frame_errors(smooth_frames(), r.poses);
  EXPECT_LT(e.trans_rmse, 0.01);
  EXPECT_LT(e.rot_rmse, 0.05 * std::numbers::pi / 180);
  // The velocity estimate follows the truth (LiDAR velocity in the world frame).
  const auto& spec = smooth_spec();
  const OdometryStep& last = r.steps.back();
  const double t = last.stamp;
  const SO3 R_gt_world = smooth_frames().front().T_world_lidar_gt->so3();
  const Vec3 w = spec.trajectory.omega_body(t);
  const Vec3 v_true = R_gt_world.inverse() * (spec.trajectory.velocity(t) +
                                              spec.trajectory.rotation(t) * w.cross(spec.T_body_lidar.translation()));
  EXPECT_LT((last.velocity - v_true).norm(), 0.05);
}

// A fast, weaving drive: up to 1.25 rad/s yaw rate changing at 2.5 rad/s.
SequenceSpec aggressive_spec() {
  SequenceSpec s;
  s.trajectory.v0 = Vec3(8.0, 0.0, 0.0);
  s.trajectory.amp = Vec3(2.0, 1.5, 0.2);
  s.trajectory.freq = Vec3(1.5, 2.0, 3.0);
  s.trajectory.rpy_amp = Vec3(0.08, 0.08, 0.5);
  s.trajectory.rpy_freq = Vec3(4.0, 3.5, 2.5);
  s.frames = 50;
  return s;
}

TEST(LioOdometry, LioBeatsConstantVelocityUnderAggressiveMotion) {
  const SequenceSpec s = aggressive_spec();
  const std::vector<Frame> frames = make_sequence(s);
  const RunResult lio = run(frames, lio_config(), s.T_body_lidar);
  const RunResult cv = run(frames, lidar_only_config(), s.T_body_lidar);
  ASSERT_TRUE(lio.warned("IMU initialised"));
  // Compare once the IMU is in use.
  std::size_t from = 0;
  while (from < lio.steps.size() && !lio.steps[from].lio) ++from;
  ASSERT_LT(from + 20, frames.size());
  const auto e_lio = frame_errors(frames, lio.poses, from);
  const auto e_cv = frame_errors(frames, cv.poses, from);
  EXPECT_LT(e_lio.trans_rmse, e_cv.trans_rmse);
  EXPECT_LT(e_lio.rot_rmse, e_cv.rot_rmse);
  EXPECT_LT(e_lio.trans_rmse, 0.02);
}

// A start at 20 m/s: the first sweep's velocity comes from a GNSS/INS fix (velocity in ENU and
// attitude, as KITTI's OXTS gives them), v_lidar = R_lidar_imu R_enu_imu^T v_enu. (This street
// has enough structure for a start from zero too, 9 mm RMSE measured; the simulated highway,
// guard rails and traffic moving with the ego, has not: docs/odometry.md.)
TEST(LioOdometry, AStartAtSpeedTakesTheVelocityOfTheInsFix) {
  SequenceSpec s;
  s.trajectory.v0 = Vec3(20.0, 0.0, 0.0);
  s.trajectory.amp = Vec3(0.5, 0.5, 0.05);
  s.trajectory.rpy_amp = Vec3(0.02, 0.02, 0.1);
  s.frames = 30;
  std::vector<Frame> frames = make_sequence(s);
  const SO3 R_enu_world = SO3::rot_z(0.7);  // the simulated world is not ENU-aligned
  for (Frame& f : frames) {
    GnssFix fix;
    fix.t = f.stamp;
    fix.latitude = 49.0;
    fix.longitude = 8.4;
    fix.rpy = (R_enu_world * s.trajectory.rotation(f.stamp)).rpy();
    fix.velocity_enu = R_enu_world * s.trajectory.velocity(f.stamp);
    f.gnss.push_back(fix);
  }
  const RunResult with_fix = run(frames, lio_config(), s.T_body_lidar);
  ASSERT_TRUE(with_fix.warned("the velocity of the GNSS/INS fix"));
  // Sweep 0: the world is the LiDAR frame of sweep 0, so the reported velocity is the fix's
  // body velocity rotated into the LiDAR: hand-computed from the trajectory, to 1e-6 m/s.
  const double t0 = frames[0].stamp;
  const Vec3 v_expected = s.T_body_lidar.so3().inverse() *
                          (s.trajectory.rotation(t0).inverse() * s.trajectory.velocity(t0));
  EXPECT_LT((with_fix.steps[0].velocity - v_expected).norm(), 1e-6);
  // The run then tracks as a start from rest does (1 cm, 0.05 deg per frame).
  const auto e = frame_errors(frames, with_fix.poses);
  EXPECT_LT(e.trans_rmse, 0.01);
  EXPECT_LT(e.rot_rmse, 0.05 * std::numbers::pi / 180);
  // Switched off, or in LiDAR-only mode, the fix is not used: the start is from zero velocity.
  OdometryConfig off = lio_config();
  off.gnss_initial_velocity = false;
  std::vector<Frame> first(frames.begin(), frames.begin() + 1);
  const RunResult without = run(first, off, s.T_body_lidar);
  EXPECT_FALSE(without.warned("GNSS/INS"));
  EXPECT_LT(without.steps[0].velocity.norm(), 1e-9);
  const RunResult lidar_only = run(first, lidar_only_config(), s.T_body_lidar);
  EXPECT_LT(lidar_only.steps[0].velocity.norm(), 1e-9);
}

TEST(LioOdometry, WindowHookAddsStatesToTheSameProblem) {
  OdometryConfig cfg = lidar_only_config();
  Calibration calib;
  LioOdometry odom(cfg, calib);
  std::size_t calls = 0;
  // An "object" block tied to the newest ego pose's x coordinate (a toy detection factor).
  class TieX final : public Factor {
   public:
    [[nodiscard]] int residual_size() const override { return 1; }
    [[nodiscard]] std::vector<int> block_sizes() const override { return {6, 1}; }
    bool evaluate(const double* const* b, double* r, double* const* J) const override {
      r[0] = b[1][0] - (b[0][0] + 10.0);  // object 10 m ahead of the ego x
      if (J && J[0]) {
        std::fill(J[0], J[0] + 6, 0.0);
        J[0][0] = -1.0;
      }
      if (J && J[1]) J[1][0] = 1.0;
      return true;
    }
  };
  odom.set_window_hook([&](Smoother& sm, std::size_t k) {
    ++calls;
    const std::string obj = "obj/x@" + std::to_string(k);
    sm.add_vector_block(obj, Eigen::VectorXd::Zero(1));
    sm.add_factor(std::make_shared<TieX>(), {LioOdometry::state_block(k, "pose"), obj});
  });
  for (std::size_t i = 0; i < 5; ++i) {
    const OdometryStep st = odom.process(smooth_frames()[i]);
    const std::string obj = "obj/x@" + std::to_string(i);
    ASSERT_TRUE(odom.smoother().has_block(obj));
    // Solved in the same problem: from 0 to within 1 cm of ego x + 10 m (the solver stops on
    // its relative cost tolerance, 1e-6).
    EXPECT_NEAR(odom.smoother().vector(obj)[0], st.T_world_lidar.translation().x() + 10.0, 0.01);
  }
  EXPECT_EQ(calls, 5U);
}

TEST(LioOdometry, WindowAndMapStayBounded) {
  OdometryConfig cfg = lio_config();
  cfg.window_size = 5;
  cfg.map.max_distance = 40.0;
  Calibration calib;
  calib.T_lidar_imu = smooth_spec().T_body_lidar.inverse();
  LioOdometry odom(cfg, calib);
  std::size_t max_blocks = 0;
  for (const Frame& f : smooth_frames()) {
    (void)odom.process(f);
    max_blocks = std::max(max_blocks, odom.smoother().num_blocks());
  }
  EXPECT_LE(max_blocks, 3U * 6U);  // 5 keyframes + the newest, 3 blocks each
  for (const Vec3& p : odom.map().points()) {
    EXPECT_LE((p - odom.trajectory().poses().back().T_world_body.translation()).norm(), 40.0 + 1.0);
  }
}

// ---- Bad input --------------------------------------------------------------------------

TEST(LioOdometryBadInput, NanPointsAreDroppedWithAWarning) {
  std::vector<Frame> frames(smooth_frames().begin(), smooth_frames().begin() + 15);
  for (Frame& f : frames) {
    for (std::size_t i = 0; i < f.cloud.size(); i += 7) f.cloud.points[i].x() = std::nan("");
  }
  frames[5].cloud.time[3] = std::numeric_limits<float>::infinity();
  const RunResult r = run(frames, lidar_only_config(), smooth_spec().T_body_lidar);
  EXPECT_TRUE(r.warned("NaN/inf dropped"));
  EXPECT_LT(frame_errors(frames, r.poses).trans_rmse, 0.01);
}

TEST(LioOdometryBadInput, ASweepWithFewPointsIsPredictedWithAWarning) {
  std::vector<Frame> frames(smooth_frames().begin(), smooth_frames().begin() + 20);
  frames[8].cloud = frames[8].cloud.select(std::vector<std::size_t>{0, 1, 2, 3, 4});
  frames[14].cloud.clear();
  for (const auto& cfg : {lidar_only_config(), lio_config()}) {
    const RunResult r = run(frames, cfg, smooth_spec().T_body_lidar);
    EXPECT_TRUE(r.warned("sweep 8: only"));
    EXPECT_TRUE(r.warned("sweep 14: only 0 points"));
    EXPECT_EQ(r.steps[8].status, OdometryStatus::Degraded);
    EXPECT_EQ(r.steps[9].status, r.steps[7].status);  // back to normal
    // The predicted sweep stays close (constant velocity / IMU over 0.1 s) and the run recovers.
    EXPECT_LT(frame_errors(frames, r.poses).trans_max, 0.05);
    EXPECT_LT(frame_errors(frames, r.poses, 15).trans_rmse, 0.01);
  }
}

TEST(LioOdometryBadInput, EmptyFirstSweepsDoNotStopTheMap) {
  std::vector<Frame> frames(smooth_frames().begin(), smooth_frames().begin() + 12);
  frames[0].cloud.clear();
  frames[1].cloud.clear();
  const RunResult r = run(frames, lidar_only_config(), smooth_spec().T_body_lidar);
  EXPECT_TRUE(r.warned("sweep 0: only 0 points"));
  EXPECT_TRUE(r.warned("sweep 1: only 0 points"));
  EXPECT_TRUE(r.warned("the map starts with a later sweep"));
  EXPECT_EQ(r.steps.back().status, OdometryStatus::Tracking);
  // From sweep 2 on (the map starts there) the motion is tracked.
  std::vector<Frame> tail(frames.begin() + 3, frames.end());
  std::vector<SE3> poses(r.poses.begin() + 3, r.poses.end());
  EXPECT_LT(frame_errors(tail, poses).trans_rmse, 0.01);
}

TEST(LioOdometryBadInput, AStampThatGoesBackIsSkipped) {
  std::vector<Frame> frames(smooth_frames().begin(), smooth_frames().begin() + 12);
  Frame bad = frames[6];
  bad.stamp = frames[3].stamp;
  bad.imu.clear();
  frames.insert(frames.begin() + 7, bad);
  const RunResult r = run(frames, lidar_only_config(), smooth_spec().T_body_lidar);
  EXPECT_TRUE(r.warned("is not after the previous sweep"));
  EXPECT_EQ(r.steps[7].status, OdometryStatus::Skipped);
  EXPECT_EQ(r.steps[7].T_world_lidar.matrix(), r.steps[6].T_world_lidar.matrix());
  frames.erase(frames.begin() + 7);
  std::vector<SE3> poses = r.poses;
  poses.erase(poses.begin() + 7);
  EXPECT_LT(frame_errors(frames, poses).trans_rmse, 0.01);
}

TEST(LioOdometryBadInput, AForwardTimeJumpIsWarned) {
  std::vector<Frame> frames;
  for (int i = 0; i < 20; ++i) {
    if (i >= 10 && i < 16) continue;  // 0.7 s without sweeps
    frames.push_back(smooth_frames()[i]);
  }
  const RunResult r = run(frames, lio_config(), smooth_spec().T_body_lidar);
  EXPECT_TRUE(r.warned("s since the previous sweep"));
  // The IMU bridges the gap: the sweep after it is registered from a good prediction, with
  // an error below 1 % of the 4.2 m driven across the gap, and 1 cm elsewhere.
  EXPECT_EQ(r.steps[10].status, OdometryStatus::Tracking);
  const std::vector<SE3> across = {r.poses[9], r.poses[10]};
  const std::vector<Frame> ends = {frames[9], frames[10]};
  const double driven = (frames[10].T_world_lidar_gt->translation() - frames[9].T_world_lidar_gt->translation()).norm();
  EXPECT_GT(driven, 4.0);
  EXPECT_LT(frame_errors(ends, across).trans_max, 0.01 * driven);
  std::vector<SE3> before(r.poses.begin(), r.poses.begin() + 10);
  EXPECT_LT(frame_errors(frames, before).trans_max, 0.01);
}

TEST(LioOdometryBadInput, AnImuGapIsWarnedAndTheRunStaysAccurate) {
  std::vector<Frame> frames(smooth_frames().begin(), smooth_frames().begin() + 30);
  for (int i = 18; i < 22; ++i) frames[i].imu.clear();  // 0.4 s without IMU
  const RunResult r = run(frames, lio_config(), smooth_spec().T_body_lidar);
  EXPECT_TRUE(r.warned("IMU gap of"));
  EXPECT_TRUE(r.steps.back().lio);
  EXPECT_LT(frame_errors(frames, r.poses).trans_rmse, 0.01);
}

// RMS rotation error (rad) of the relative poses between consecutive states of the smoothed
// window, after each sweep from `from` on, leaving out the newest state (its IMU interval may
// still end on a held reading). `truth` gives the ground truth per frame index.
double window_rotation_rmse(const std::vector<Frame>& frames, const std::vector<Frame>& truth, const SE3& T_body_lidar,
                            std::size_t from, const OdometryConfig& cfg) {
  Calibration calib;
  calib.T_lidar_imu = T_body_lidar.inverse();
  LioOdometry odom(cfg, calib);
  double sq = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    (void)odom.process(frames[k]);
    if (k < from) continue;
    std::vector<std::size_t> states;
    for (std::size_t j = k > 30 ? k - 30 : 0; j < k; ++j) {
      if (odom.smoother().has_block(LioOdometry::state_block(j, "pose"))) states.push_back(j);
    }
    for (std::size_t i = 0; i + 1 < states.size(); ++i) {
      const SE3 Ta = odom.smoother().pose(LioOdometry::state_block(states[i], "pose")) * T_body_lidar;
      const SE3 Tb = odom.smoother().pose(LioOdometry::state_block(states[i + 1], "pose")) * T_body_lidar;
      const SE3 dg = truth[states[i]].T_world_lidar_gt->inverse() * *truth[states[i + 1]].T_world_lidar_gt;
      sq += (dg.inverse() * (Ta.inverse() * Tb)).so3().log().squaredNorm();
      ++n;
    }
  }
  return n ? std::sqrt(sq / n) : 1.0;
}

// An IMU that lags the LiDAR: the samples of the last `lag` of each interval arrive with the
// next sweep (KITTI's packets on the scanner's stamps, a bag whose IMU trails the LiDAR), under
// motion whose rate changes fast. The newest state's preintegration is redone once they are
// in, which brings the window's relative rotations back toward those of the IMU on time.
TEST(LioOdometry, ALaggingImuIsRedoneInTheWindow) {
  const SequenceSpec s = aggressive_spec();
  const std::vector<Frame> on_time = make_sequence(s);
  const double lag = 0.045;
  std::vector<Frame> lagging = on_time;
  std::size_t moved = 0;
  for (std::size_t k = 0; k + 1 < lagging.size(); ++k) {
    auto& imu = lagging[k].imu;
    const auto late = std::find_if(imu.begin(), imu.end(), [&](const ImuSample& x) { return x.t > lagging[k].stamp - lag; });
    moved += static_cast<std::size_t>(imu.end() - late);
    lagging[k + 1].imu.insert(lagging[k + 1].imu.begin(), late, imu.end());
    imu.erase(late, imu.end());
  }
  ASSERT_GT(moved, 4 * on_time.size());
  const double a = window_rotation_rmse(on_time, on_time, s.T_body_lidar, 20, lio_config());
  const double b = window_rotation_rmse(lagging, on_time, s.T_body_lidar, 20, lio_config());
  // Measured: 0.00057 rad on time, 0.00107 lagging (0.00154 without the redo, built with it
  // switched off). What is left is the de-skew and the map insertion of each sweep, which use
  // the held reading when the sweep is processed.
  EXPECT_LT(b, 2.2 * a);
}

TEST(LioOdometryBadInput, AnImuThatStartsLateIsWarnedAndInitialisedLater) {
  std::vector<Frame> frames(smooth_frames().begin(), smooth_frames().begin() + 30);
  for (int i = 0; i < 8; ++i) frames[i].imu.clear();
  const RunResult r = run(frames, lio_config(), smooth_spec().T_body_lidar);
  EXPECT_TRUE(r.warned("IMU data starts at"));
  EXPECT_TRUE(r.warned("IMU initialised"));
  EXPECT_EQ(r.steps[3].status, OdometryStatus::Initializing);
  EXPECT_TRUE(r.steps.back().lio);
  EXPECT_LT(frame_errors(frames, r.poses).trans_rmse, 0.01);
}

TEST(LioOdometryBadInput, AnImuThatStopsFallsBackToLidarOnly) {
  std::vector<Frame> frames(smooth_frames().begin(), smooth_frames().begin() + 40);
  for (std::size_t i = 20; i < frames.size(); ++i) frames[i].imu.clear();
  const RunResult r = run(frames, lio_config(), smooth_spec().T_body_lidar);
  EXPECT_TRUE(r.warned("no IMU data since"));
  EXPECT_TRUE(r.steps[18].lio);
  EXPECT_FALSE(r.steps.back().lio);
  EXPECT_LT(frame_errors(frames, r.poses).trans_rmse, 0.01);
}

TEST(LioOdometryBadInput, BadImuSamplesAreDroppedWithAWarning) {
  std::vector<Frame> frames(smooth_frames().begin(), smooth_frames().begin() + 20);
  frames[12].imu[3].acc.x() = std::nan("");
  frames[13].imu.insert(frames[13].imu.begin(), frames[12].imu.back());  // duplicate stamp
  const RunResult r = run(frames, lio_config(), smooth_spec().T_body_lidar);
  EXPECT_TRUE(r.warned("non-finite value; dropped"));
  EXPECT_TRUE(r.warned("is not after the previous one"));
  EXPECT_LT(frame_errors(frames, r.poses).trans_rmse, 0.01);
}

TEST(LioOdometryBadInput, InvalidConfigNamesTheField) {
  OdometryConfig cfg;
  cfg.registration.kernel_scale = -1.0;
  try {
    LioOdometry odom(cfg, Calibration{});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "kernel_scale");
  }
  cfg = {};
  cfg.window_size = 1;
  EXPECT_THROW(LioOdometry(cfg, Calibration{}), ConfigError);
}

TEST(LioOdometryBadInput, InconsistentCloudThrows) {
  Frame f = smooth_frames()[0];
  f.cloud.time.pop_back();
  LioOdometry odom(lidar_only_config(), Calibration{});
  EXPECT_THROW(odom.process(f), std::logic_error);
}

}  // namespace
}  // namespace liotrack
