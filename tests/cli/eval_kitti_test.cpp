// `liotrack eval kitti`: its helpers against hand-computed values and the command end to end on
// a reduced set (sequence 0000, 30 frames), asserting on its JSON.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <map>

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
  ASSERT_EQ(r.per_track.size(), 2u);
  EXPECT_EQ(r.per_track[0].first, 1);
  EXPECT_NEAR(r.per_track[0].second, 0.1, 1e-12);
  EXPECT_EQ(r.per_track[1].first, 4);
  EXPECT_NEAR(r.per_track[1].second, 0.0, 1e-12);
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

/// A data set whose frame `index` carries `stamp` instead of its own (a sweep out of order).
class RestampedDataset : public Dataset {
 public:
  RestampedDataset(const Dataset& base, std::size_t index, double stamp) : base_(base), index_(index), stamp_(stamp) {}
  [[nodiscard]] const DatasetInfo& info() const override { return base_.info(); }
  [[nodiscard]] const Calibration& calibration() const override { return base_.calibration(); }
  [[nodiscard]] Frame frame(std::size_t i) const override {
    Frame f = base_.frame(i);
    if (i == index_) f.stamp = stamp_;
    return f;
  }

 private:
  const Dataset& base_;
  std::size_t index_;
  double stamp_;
};

/// The parked-car measure written out independently of parked_car_consistency: every frame's
/// Car/Van labels moved to the world with the estimated pose whose stamp is the frame's (no
/// pose with that stamp: the frame does not count); per id with >= 2 centres spanning < 3 m the
/// RMS distance from their mean; the median (mean of the two middle values for an even count).
/// Returns the median and the per-track RMS by increasing id.
std::pair<double, std::vector<std::pair<int, double>>> brute_force_parked(const Dataset& data,
                                                                         const Trajectory& estimate) {
  std::map<int, std::vector<Vec3>> centres;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const Frame f = data.frame(i);
    const StampedPose* pose = nullptr;
    for (const StampedPose& p : estimate.poses()) {
      if (p.t == f.stamp) pose = &p;
    }
    if (pose == nullptr) continue;
    for (const Object3D& o : f.objects_gt) {
      if (o.cls == ObjectClass::Car || o.cls == ObjectClass::Van) centres[o.id].push_back(pose->T_world_body * o.box.center);
    }
  }
  std::vector<double> rms;
  std::vector<std::pair<int, double>> per_track;
  for (const auto& [id, c] : centres) {
    bool parked = c.size() >= 2;
    for (const Vec3& a : c)
      for (const Vec3& b : c) parked = parked && (a - b).norm() < 3.0;
    if (!parked) continue;
    Vec3 mean = Vec3::Zero();
    for (const Vec3& p : c) mean += p / static_cast<double>(c.size());
    double sq = 0.0;
    for (const Vec3& p : c) sq += (p - mean).squaredNorm();
    rms.push_back(std::sqrt(sq / static_cast<double>(c.size())));
    per_track.emplace_back(id, rms.back());
  }
  if (rms.empty()) return {std::nan(""), {}};
  std::sort(rms.begin(), rms.end());
  const std::size_t n = rms.size();
  return {n % 2 ? rms[n / 2] : 0.5 * (rms[n / 2 - 1] + rms[n / 2]), per_track};
}

TEST(EvalKitti, ParkedCarsUseThePoseOfEachLabelsSweepOnKitti0000) {
  LIOTRACK_REQUIRE_KITTI(kitti);
  const KittiTrackingDataset seq(kitti, "0000");  // all 154 frames: 11 parked cars
  OdometryConfig cfg = odometry_preset("kitti");
  cfg.mode = OdometryMode::LidarOnly;
  // Dropped sweeps (frames 51-53 and 102-104 left out) and one sweep out of order: kept frame 75
  // (original 78) stamped before kept frame 74, so the odometry skips it.
  const FrameSubsetDataset dropped(seq, frames_without_drops(seq.size(), 2, 3));
  ASSERT_EQ(dropped.size(), 148u);
  ASSERT_EQ(dropped.frame(75).index, 78u);
  const RestampedDataset data(dropped, 75, dropped.frame(74).stamp - 0.05);
  const OdometryEval e = evaluate_odometry("test", data, cfg, {});
  ASSERT_EQ(e.estimate.size(), 147u);  // the out-of-order sweep has no pose
  const auto [median, per_track] = brute_force_parked(data, e.estimate);
  ASSERT_EQ(per_track.size(), 11u);  // as with the OXTS poses over the whole sequence
  EXPECT_EQ(e.parked.tracks, per_track.size());
  EXPECT_NEAR(e.parked.median_rms, median, 1e-12);
  ASSERT_EQ(e.parked.per_track.size(), per_track.size());
  for (std::size_t t = 0; t < per_track.size(); ++t) {
    EXPECT_EQ(e.parked.per_track[t].first, per_track[t].first);
    EXPECT_NEAR(e.parked.per_track[t].second, per_track[t].second, 1e-12) << "car " << per_track[t].first;
  }
  // The measure sees the pose error it is for: the labels with the OXTS poses instead give
  // another value (README: the OXTS positions carry their own ~0.03 m a frame).
  Trajectory oxts;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const Frame f = data.frame(i);
    if (i != 75) oxts.push_back(f.stamp, *f.T_world_lidar_gt);
  }
  EXPECT_GT(std::abs(brute_force_parked(data, oxts).first - median), 1e-4);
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
                        "lidar_only/dropped", "lio/dropped", "lio_gnss/dropped", "lidar_only/scanner_stamps",
                        "lio/scanner_stamps"}) {
    ASSERT_TRUE(odo.contains(k)) << k;
  }
  const auto& lo = odo["lidar_only/raw_stamps"];
  const auto& lio = odo["lio/raw_stamps"];
  EXPECT_EQ(lo["sweeps"].get<int>(), 30);
  EXPECT_DOUBLE_EQ(lo["lio_fraction"].get<double>(), 0.0);
  EXPECT_GT(lio["lio_fraction"].get<double>(), 0.5);  // LIO after the 1 s initialisation
  // Against the OXTS poses, whose own frame-to-frame error is ~0.03 m (docs/kitti.md): the
  // bounds are the KISS-ICP reference on this sequence (0.041 m / 0.084 deg per frame, measured
  // over all 154 sweeps; the first 30 rotate more: measured 0.034 m / 0.076 deg here).
  EXPECT_LT(lo["rpe1_m"].get<double>(), 0.041);
  EXPECT_LT(lo["rpe1_deg"].get<double>(), 0.1);
  // The requirement, LIO at least as good as LiDAR-only, holds for the translation on
  // these 30 sweeps; the rotation is compared on all 154 sweeps (KittiOdometry.
  // LioOnSequence0000IsAtLeastAsGoodAsLidarOnly): here only 20 sweeps are LIO, and it is
  // 0.0002 deg behind (measured 0.0763 against 0.0761 deg).
  EXPECT_LE(lio["rpe1_m"].get<double>(), lo["rpe1_m"].get<double>());
  EXPECT_LT(lio["rpe1_deg"].get<double>(), 0.1);
  EXPECT_LT(odo["lio_gnss/raw_stamps"]["ape_m"].get<double>(), 0.5);
  // The reference's timing (docs/kitti.md): the OXTS packets are up to 8 ms off the sweeps, and
  // against the packet poses interpolated to the scanner's times LiDAR-only is closer than
  // against the packet poses themselves (measured 0.0313 m / 0.0617 deg against 0.0340 m /
  // 0.0761 deg on these 30 sweeps; 0.0290 / 0.0433 against 0.0351 / 0.0646 on all 154). The
  // rows stamped i x 0.1 s are not scored against it.
  const auto& lo_sr = lo["scanner_reference"];
  EXPECT_LT(lo_sr["rpe1_m"].get<double>(), lo["rpe1_m"].get<double>());
  EXPECT_LT(lo_sr["rpe1_deg"].get<double>(), 0.9 * lo["rpe1_deg"].get<double>());
  EXPECT_TRUE(odo["lidar_only/tracking_stamps"]["scanner_reference"]["rpe1_m"].is_null());
  EXPECT_EQ(odo["lidar_only/scanner_stamps"]["sweeps"].get<int>(), 30);
  EXPECT_LT(odo["lidar_only/scanner_stamps"]["scanner_reference"]["rpe1_deg"].get<double>(), 0.9 * lo["rpe1_deg"].get<double>());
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
  // The comparisons of LIO with LiDAR-only are the table's own numbers: at least as good on
  // the full run, better with dropped sweeps.
  struct Comparison {
    const char* check;
    const char* run;  // "raw_stamps" or "dropped"
    const char* field;
  };
  for (const Comparison& c : {Comparison{"lio_rpe10_deg_vs_lidar_only", "raw_stamps", "rpe10_deg"},
                              Comparison{"lio_rpe10_m_vs_lidar_only", "raw_stamps", "rpe10_m"},
                              Comparison{"lio_end_drift_percent_vs_lidar_only", "raw_stamps", "end_drift_percent"},
                              Comparison{"dropped_lio_rpe1_deg_vs_lidar_only", "dropped", "rpe1_deg"},
                              Comparison{"dropped_lio_rpe10_deg_vs_lidar_only", "dropped", "rpe10_deg"},
                              Comparison{"dropped_lio_end_drift_percent_vs_lidar_only", "dropped", "end_drift_percent"}}) {
    SCOPED_TRACE(c.check);
    ASSERT_TRUE(j["checks"].contains(c.check));
    const auto& chk = j["checks"][c.check];
    const double lio_v = odo[std::string("lio/") + c.run][c.field].get<double>();
    const double lo_v = odo[std::string("lidar_only/") + c.run][c.field].get<double>();
    EXPECT_DOUBLE_EQ(chk["value"].get<double>(), lio_v);
    EXPECT_DOUBLE_EQ(chk["floor"].get<double>(), lo_v);
    EXPECT_EQ(chk["pass"].get<bool>(), std::string(c.run) == "dropped" ? lio_v < lo_v : lio_v <= lo_v);
  }
  // Camera-LiDAR fusion with the label_02 boxes (through the COCO JSON the command wrote) and
  // the PointRCNN ones, with the telemetry (UTM -> NED) and the OXTS poses.
  for (const char* k : {"labels/telemetry", "labels/oxts", "pointrcnn/telemetry", "pointrcnn/oxts"}) {
    ASSERT_TRUE(j["fusion"].contains(k)) << k;
    EXPECT_EQ(j["fusion"][k]["frames"].get<int>(), 30) << k;
    EXPECT_GT(j["fusion"][k]["boxes_read"].get<int>(), 0) << k;
  }
  EXPECT_TRUE(fs::exists(out / "fusion" / "boxes_labels.json"));
  const auto& ft = j["fusion"]["labels/telemetry"]["all"];
  // The 4 labelled objects within 40 m are all tracked, the median bird's-eye centre error is
  // within 0.25 m (measured 0.154 m; 0.168 m over all 154 frames, docs/benchmarks.md).
  EXPECT_EQ(ft["objects"].get<int>(), 4);
  EXPECT_EQ(ft["tracked_objects"].get<int>(), 4);
  EXPECT_LT(ft["centre_error_m"]["median"].get<double>(), 0.25);
  EXPECT_LT(ft["length_error_m_median"].get<double>(), 0.5);
  // The same code as `liotrack fuse --kitti` (no second implementation): identical rows.
  const fs::path fuse_out = dir / "fuse";
  const ExeResult fr = run_exe("fuse --kitti " + kitti.string() + " --sequence 0000 --set fusion.max_frames=30 --out " +
                                   fuse_out.string() + " --no-report -q",
                               dir);
  ASSERT_EQ(fr.code, 0) << fr.err;
  const auto fj = nlohmann::json::parse(slurp(fuse_out / "summary.json"));
  EXPECT_EQ(fj["evaluation"]["all"], j["fusion"]["labels/telemetry"]["all"]);
  EXPECT_EQ(fj["evaluation"]["by_class"], j["fusion"]["labels/telemetry"]["by_class"]);
  EXPECT_EQ(fj["evaluation"]["by_range"], j["fusion"]["labels/telemetry"]["by_range"]);
}

TEST(EvalKitti, FusionRejectsUnknownBoxesAndPoses) {
  const fs::path dir = liotrack::testing::temp_dir();
  const FusionRunConfig fc = FusionRunConfig::kitti();
  const ObstacleEvalConfig ec = kitti_obstacle_evaluation();
  EXPECT_THROW((void)evaluate_fusion_kitti(dir, "0000", 0, "yolo", "telemetry", fc, ec, dir, {}), std::invalid_argument);
  EXPECT_THROW((void)evaluate_fusion_kitti(dir, "0000", 0, "labels", "gps", fc, ec, dir, {}), std::invalid_argument);
  // Valid choices on a folder without KITTI data: the data set's InputError naming the file.
  try {
    (void)evaluate_fusion_kitti(dir, "0000", 0, "labels", "oxts", fc, ec, dir, {});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("training"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ec.max_range, 40.0);
  EXPECT_EQ(ec.classes, (std::vector<std::string>{"Car", "Van", "Pedestrian", "Cyclist"}));
}

TEST(EvalKitti, MissingDataFolderIsAnError) {
  const fs::path dir = liotrack::testing::temp_dir();
  const ExeResult r = run_exe("eval kitti --data " + (dir / "nope").string() + " --out " + (dir / "o").string(), dir);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("nope"), std::string::npos) << r.err;
}

TEST(EvalKitti, AMissingTrackingFileIsNamedBeforeTheOdometryRuns) {
  // Only the calibration of 0000: the labels of the tracking sequence are the first missing
  // file (before, the error came after all the odometry runs).
  const fs::path dir = liotrack::testing::temp_dir();
  liotrack::testing::write_file(dir / "kitti" / "training" / "calib" / "0000.txt", "P0: 1\n");
  const ExeResult r = run_exe("eval kitti --data " + (dir / "kitti").string() + " --sequences 0000 --out " + (dir / "o").string(), dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find((dir / "kitti" / "training" / "label_02" / "0000.txt").string() + ": missing (tracking sequence 0000)"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "o"));  // nothing written
}

}  // namespace
}  // namespace liotrack::cli
