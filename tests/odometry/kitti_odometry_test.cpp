// The odometry on the real KITTI tracking sequence 0000 (HDL-64E sweeps, OXTS at 10 Hz),
// against the OXTS poses the io module provides. Frame-to-frame errors are computed here
// directly (the eval module has the general metrics).
//
// What the reference can show: the OXTS packets are not taken at the sweep times (their stamps
// step by 0.100 or 0.110 s while the scanner turns at a steady ~9.7 Hz), so the OXTS
// frame-to-frame translation is off by up to v * 5 ms; against the OXTS velocities its own
// error is 0.028-0.032 m a frame (docs/odometry.md). The bounds below sit above that floor:
// 0.04 m and 0.10 deg on the first 30 sweeps, the least accurate part of the run (the map is
// built from the first sweeps only; measured 0.034 m and 0.076 deg). The whole sequence is
// measured by `liotrack eval kitti` (docs/kitti.md: 0.0351 m, 0.0646 deg LiDAR-only).
#include <gtest/gtest.h>

#include "liotrack/io/kitti_dataset.hpp"
#include "liotrack/odometry/lio_odometry.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

struct Rpe {
  double trans_rmse = 0.0;  ///< m
  double rot_rmse = 0.0;    ///< deg
};

Rpe frame_rpe(const Dataset& data, const std::vector<OdometryStep>& steps) {
  double st = 0.0;
  double sr = 0.0;
  int n = 0;
  for (std::size_t k = 0; k + 1 < steps.size(); ++k) {
    const SE3 dg = data.frame(k).T_world_lidar_gt->inverse() * *data.frame(k + 1).T_world_lidar_gt;
    const SE3 de = steps[k].T_world_lidar.inverse() * steps[k + 1].T_world_lidar;
    const SE3 E = dg.inverse() * de;
    st += E.translation().squaredNorm();
    sr += E.so3().log().squaredNorm();
    ++n;
  }
  return {std::sqrt(st / n), std::sqrt(sr / n) * 180.0 / std::numbers::pi};
}

// The KITTI preset: no de-skew (the sweeps are already motion-compensated, docs/formats.md).
OdometryConfig kitti_config(OdometryMode mode) {
  OdometryConfig cfg = odometry_preset("kitti");
  cfg.mode = mode;
  return cfg;
}

TEST(KittiOdometry, LidarOnlyOn30SweepsOfSequence0000) {
  LIOTRACK_REQUIRE_KITTI(dir);
  KittiDatasetConfig dc;
  dc.max_frames = 30;
  const KittiTrackingDataset data(dir, "0000", dc);
  ASSERT_EQ(data.size(), 30U);
  std::vector<OdometryStep> steps;
  std::vector<std::string> warnings;
  const Trajectory traj = run_odometry(data, kitti_config(OdometryMode::LidarOnly),
                                       [&](const std::string& w) { warnings.push_back(w); }, &steps);
  ASSERT_EQ(traj.size(), 30U);
  for (const auto& s : steps) {
    EXPECT_EQ(s.status, OdometryStatus::Tracking) << s.index;
    EXPECT_FALSE(s.lio);
  }
  const Rpe e = frame_rpe(data, steps);
  RecordProperty("rpe_trans_m", std::to_string(e.trans_rmse));
  RecordProperty("rpe_rot_deg", std::to_string(e.rot_rmse));
  EXPECT_LT(e.trans_rmse, 0.04);
  EXPECT_LT(e.rot_rmse, 0.10);
}

// LIO needs the true packet times: the tracking layout stamps frames i * 0.1 s while the
// scanner turns at ~9.7 Hz, and a gyro integrated over the wrong interval disagrees with the
// LiDAR by 3.5 % of every rotation. The raw drive (the same sweeps and packets) has them.
KittiRawDataset raw_0000(const std::filesystem::path& dir, std::size_t frames) {
  KittiRawConfig rc;
  rc.calib_file = (dir / "training" / "calib" / "0000.txt").string();
  rc.velodyne_dir = (dir / "training" / "velodyne" / "0000").string();
  rc.max_frames = frames;
  return KittiRawDataset(dir / "raw" / "2011_09_26" / "2011_09_26_drive_0005_sync", rc);
}

// The requirement on the whole sequence (its figures are over all 154 sweeps): LIO
// at least as good as LiDAR-only per frame. Over the first 30 or 60 sweeps only 20 or 50 of
// them are LIO, and with the kitti preset's registration LIO's rotation there is 0.0002 and
// 0.0005 deg behind (0.0763 / 0.0761 and 0.0690 / 0.0683 deg; over all 154 sweeps it is
// 0.0625 / 0.0646 deg).
TEST(KittiOdometry, LioOnSequence0000IsAtLeastAsGoodAsLidarOnly) {
  LIOTRACK_REQUIRE_KITTI(dir);
  const KittiRawDataset data = raw_0000(dir, 154);
  ASSERT_EQ(data.size(), 154U);
  std::vector<OdometryStep> lio;
  std::vector<OdometryStep> lidar;
  std::vector<std::string> warnings;
  (void)run_odometry(data, kitti_config(OdometryMode::Lio), [&](const std::string& w) { warnings.push_back(w); },
                     &lio);
  (void)run_odometry(data, kitti_config(OdometryMode::LidarOnly), {}, &lidar);
  ASSERT_TRUE(std::any_of(warnings.begin(), warnings.end(),
                          [](const std::string& w) { return w.find("IMU initialised") != std::string::npos; }));
  EXPECT_TRUE(lio.back().lio);
  const Rpe a = frame_rpe(data, lio);
  const Rpe b = frame_rpe(data, lidar);
  RecordProperty("lio_rpe_trans_m", std::to_string(a.trans_rmse));
  RecordProperty("lidar_rpe_trans_m", std::to_string(b.trans_rmse));
  RecordProperty("lio_rpe_rot_deg", std::to_string(a.rot_rmse));
  RecordProperty("lidar_rpe_rot_deg", std::to_string(b.rot_rmse));
  EXPECT_LE(a.trans_rmse, b.trans_rmse);
  EXPECT_LE(a.rot_rmse, b.rot_rmse);
}

}  // namespace
}  // namespace liotrack
