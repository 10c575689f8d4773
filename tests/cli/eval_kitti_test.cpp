// `liotrack eval kitti`: its helpers against hand-computed values and the command end to end on
// a reduced set (sequence 0000, 30 frames), asserting on its JSON.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_testing.hpp"
#include "eval_kitti.hpp"
#include "testing/testing.hpp"

namespace liotrack::cli {
namespace {

namespace fs = std::filesystem;

Object3D car(int id, const Vec3& centre, ObjectClass cls = ObjectClass::Car) {
  Object3D o;
  o.id = id;
  o.cls = cls;
  o.box.center = centre;
  return o;
}

TEST(EvalKitti, FramesWithoutDropsLeavesOutTheRuns) {
  // n = 20, 2 places of 3: runs start at 20 * 1 / 3 = 6 and 20 * 2 / 3 = 13.
  const auto keep = frames_without_drops(20, 2, 3);
  const std::vector<std::size_t> expected{0, 1, 2, 3, 4, 5, 9, 10, 11, 12, 16, 17, 18, 19};
  EXPECT_EQ(keep, expected);
  EXPECT_EQ(frames_without_drops(5, 0, 3).size(), 5u);
  EXPECT_THROW((void)frames_without_drops(5, -1, 3), std::invalid_argument);
}

/// A data set of `n` frames, one IMU sample and one GNSS fix each, stamped i * 0.1 s.
class CountingDataset : public Dataset {
 public:
  explicit CountingDataset(std::size_t n) { info_.num_frames = n; }
  [[nodiscard]] const DatasetInfo& info() const override { return info_; }
  [[nodiscard]] const Calibration& calibration() const override { return calib_; }
  [[nodiscard]] Frame frame(std::size_t i) const override {
    Frame f;
    f.index = i;
    f.stamp = 0.1 * static_cast<double>(i);
    ImuSample s;
    s.t = f.stamp;
    f.imu.push_back(s);
    GnssFix g;
    g.t = f.stamp;
    f.gnss.push_back(g);
    return f;
  }

 private:
  DatasetInfo info_;
  Calibration calib_;
};

TEST(EvalKitti, FrameSubsetHandsTheDroppedImuOnToTheNextKeptFrame) {
  const CountingDataset base(6);
  const FrameSubsetDataset sub(base, {0, 1, 4, 5});
  ASSERT_EQ(sub.size(), 4u);
  const Frame f = sub.frame(2);
  EXPECT_EQ(f.index, 4u);
  ASSERT_EQ(f.imu.size(), 3u);  // samples of frames 2, 3 and 4, in time order
  EXPECT_DOUBLE_EQ(f.imu[0].t, 0.2);
  EXPECT_DOUBLE_EQ(f.imu[1].t, 0.3);
  EXPECT_DOUBLE_EQ(f.imu[2].t, 0.4);
  EXPECT_EQ(f.gnss.size(), 3u);
  EXPECT_EQ(sub.frame(1).imu.size(), 1u);
  EXPECT_THROW(FrameSubsetDataset(base, {0, 3, 2}), std::invalid_argument);
  EXPECT_THROW(FrameSubsetDataset(base, {0, 6}), std::invalid_argument);
  EXPECT_THROW((void)sub.frame(4), std::out_of_range);
}

TEST(EvalKitti, ParkedCarConsistencyByHand) {
  // Frame 0 at the origin, frame 1 moved 1 m forward. Car 1 is parked at world x = 10 with a
  // label error of +-0.1 m in y; car 2 drives (world x 20 -> 25: span 5 m, not parked); car 3
  // appears once (not counted); a pedestrian is ignored; Van 4 is parked exactly.
  std::vector<std::vector<Object3D>> labels(2);
  labels[0] = {car(1, {10.0, 0.1, 0.0}), car(2, {20.0, 0.0, 0.0}), car(3, {5.0, 5.0, 0.0}),
               car(5, {1.0, 1.0, 0.0}, ObjectClass::Pedestrian), car(4, {8.0, -3.0, 0.0}, ObjectClass::Van)};
  labels[1] = {car(1, {9.0, -0.1, 0.0}), car(2, {24.0, 0.0, 0.0}), car(5, {1.0, 5.0, 0.0}, ObjectClass::Pedestrian),
               car(4, {7.0, -3.0, 0.0}, ObjectClass::Van)};
  std::vector<std::optional<SE3>> poses{SE3(), SE3(SO3(), Vec3(1.0, 0.0, 0.0))};
  const ParkedCarResult r = parked_car_consistency(labels, poses, 3.0);
  // Car 1: centres (10, 0.1), (10, -0.1): RMS from the mean 0.1. Van 4: 0. Median of {0, 0.1}.
  EXPECT_EQ(r.tracks, 2u);
  EXPECT_NEAR(r.median_rms, 0.05, 1e-12);
  // Without the pose of frame 1, every track has one observation.
  poses[1].reset();
  EXPECT_EQ(parked_car_consistency(labels, poses, 3.0).tracks, 0u);
  EXPECT_TRUE(std::isnan(parked_car_consistency(labels, poses, 3.0).median_rms));
}

TEST(EvalKitti, SpeedConsistencyByHand) {
  Trajectory t;
  t.push_back(0.0, SE3());
  t.push_back(0.1, SE3(SO3(), Vec3(1.0, 0.0, 0.0)));
  t.push_back(0.2, SE3(SO3(), Vec3(3.0, 0.0, 0.0)));
  // Speeds 10, 10, 20 m/s over 0.1 and 0.1 s: reference 1.0 and 1.5 m, travelled 1 and 2 m.
  const double rms = speed_consistency_rms(t, {10.0, 10.0, 20.0}, {0.0, 0.1, 0.2});
  EXPECT_NEAR(rms, std::sqrt((0.0 + 0.25) / 2.0), 1e-12);
  // The stamps given, not the trajectory's: 0.2 s intervals double the reference.
  EXPECT_NEAR(speed_consistency_rms(t, {10.0, 10.0, 20.0}, {0.0, 0.2, 0.4}), std::sqrt((1.0 + 1.0) / 2.0), 1e-12);
}

TEST(EvalKitti, ReducedRunOnKitti0000) {
  LIOTRACK_REQUIRE_KITTI(kitti);
  const fs::path dir = liotrack::testing::temp_dir();
  const fs::path out = dir / "ek";
  const ExeResult r = run_exe("eval kitti --data " + kitti.string() + " --sequences 0000 --frames 30 --out " +
                                  out.string() + " -q",
                              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"eval_kitti.json", "tables.md", "report/index.html"}) EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto j = nlohmann::json::parse(slurp(out / "eval_kitti.json"));
  const auto& odo = j["odometry"];
  for (const char* k : {"lidar_only/tracking_stamps", "lio/tracking_stamps", "lio_gnss/tracking_stamps",
                        "lidar_only/raw_stamps", "lio/raw_stamps", "lio_gnss/raw_stamps", "lidar_only_deskew/primary",
                        "lidar_only/dropped", "lio/dropped", "lio_gnss/dropped"}) {
    ASSERT_TRUE(odo.contains(k)) << k;
  }
  const auto& lo = odo["lidar_only/raw_stamps"];
  const auto& lio = odo["lio/raw_stamps"];
  EXPECT_EQ(lo["sweeps"].get<int>(), 30);
  EXPECT_DOUBLE_EQ(lo["lio_fraction"].get<double>(), 0.0);
  EXPECT_GT(lio["lio_fraction"].get<double>(), 0.5);  // LIO after the 1 s initialisation
  // Against the OXTS poses, whose own frame-to-frame error is ~0.03 m (docs/kitti.md): the
  // bounds are the KISS-ICP reference on this sequence (0.041 m / 0.084 deg per frame, measured
  // over all 154 sweeps; the first 30 rotate more: measured 0.035 m / 0.089 deg here).
  EXPECT_LT(lo["rpe1_m"].get<double>(), 0.041);
  EXPECT_LT(lo["rpe1_deg"].get<double>(), 0.1);
  // The requirement: LIO at least as good as LiDAR-only.
  EXPECT_LE(lio["rpe1_m"].get<double>(), lo["rpe1_m"].get<double>());
  EXPECT_LE(lio["rpe1_deg"].get<double>(), lo["rpe1_deg"].get<double>());
  EXPECT_LT(odo["lio_gnss/raw_stamps"]["ape_m"].get<double>(), 0.5);
  // 5 runs of 3 dropped out of 30 (starts 5, 10, 15, 20, 25).
  EXPECT_EQ(j["dropped_frames"].get<int>(), 15);
  EXPECT_EQ(odo["lio/dropped"]["sweeps"].get<int>(), 15);
  // The reference's own jitter: the OXTS position steps disagree with the OXTS speed x packet
  // period more than the LiDAR estimate does (measured 0.024 m against 0.018 m).
  const auto& sc = j["speed_consistency"];
  EXPECT_GT(sc["oxts_poses"]["packet_stamps_m"].get<double>(), sc["lidar_only/raw_stamps"]["packet_stamps_m"].get<double>());
  // Parked cars with the OXTS poses (README: 0.14-0.19 m).
  EXPECT_GE(j["oxts_reference"]["parked_tracks"].get<int>(), 1);
  EXPECT_LT(j["oxts_reference"]["parked_m"].get<double>(), 0.3);
  // Tracking of 0000 with OXTS, LIO and no poses; the cyclist is followed in every one
  // (measured HOTA 0.80).
  for (const char* k : {"oxts", "none", "lio_0000"}) {
    ASSERT_TRUE(j["tracking"][k].contains("combined")) << k;
    EXPECT_GT(j["tracking"][k]["combined"]["Cyclist"]["hota"].get<double>(), 0.6) << k;
  }
  EXPECT_TRUE(j["checks"].contains("lidar_only_rpe1_m"));
}

TEST(EvalKitti, MissingDataFolderIsAnError) {
  const fs::path dir = liotrack::testing::temp_dir();
  const ExeResult r = run_exe("eval kitti --data " + (dir / "nope").string() + " --out " + (dir / "o").string(), dir);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("nope"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace liotrack::cli
