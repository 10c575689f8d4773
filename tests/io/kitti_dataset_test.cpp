// KittiTrackingDataset and KittiRawDataset on the shared data, and the parked-car consistency
// of the label + calibration + OXTS conversions.

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <map>

#include "liotrack/core/errors.hpp"
#include "liotrack/io/kitti_dataset.hpp"
#include "liotrack/io/kitti_detections.hpp"
#include "liotrack/io/kitti_label.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

namespace fs = std::filesystem;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

TEST(KittiTrackingDatasetReal, Sequence0000) {
  LIOTRACK_REQUIRE_KITTI(kitti);
  std::vector<std::string> warnings;
  KittiDatasetConfig cfg;
  cfg.detections = KittiDetectionSource::PointRcnn;
  const KittiTrackingDataset ds(kitti, "0000", cfg, [&](const std::string& w) { warnings.push_back(w); });
  const DatasetInfo& info = ds.info();
  EXPECT_EQ(info.num_frames, 154u);
  EXPECT_TRUE(info.has_lidar);
  EXPECT_TRUE(info.has_imu);
  EXPECT_TRUE(info.has_gnss);
  EXPECT_TRUE(info.has_gt_poses);
  EXPECT_TRUE(info.has_gt_objects);
  EXPECT_TRUE(info.has_detections);
  ASSERT_EQ(warnings.size(), 1u);  // the missing timestamps, once
  EXPECT_NE(warnings[0].find("no timestamps"), std::string::npos);

  const Frame f0 = ds.frame(0);
  EXPECT_EQ(f0.stamp, 0.0);
  EXPECT_EQ(f0.cloud.size(), 123397u);  // 123398 records less the all-zero one
  EXPECT_TRUE(f0.cloud.has_intensity());
  EXPECT_FALSE(f0.cloud.has_time());
  ASSERT_EQ(f0.imu.size(), 1u);
  ASSERT_EQ(f0.gnss.size(), 1u);
  EXPECT_NEAR(f0.imu[0].acc.z(), 9.9957015129717, 1e-12);
  // World = first IMU pose, so the LiDAR starts at T_imu_lidar.
  ASSERT_TRUE(f0.T_world_lidar_gt);
  EXPECT_LT((f0.T_world_lidar_gt->matrix() - ds.calibration().T_lidar_imu.inverse().matrix()).norm(), 1e-12);
  // Labels of frame 0: the file's first lines are two DontCare regions and a Van (id 0).
  ASSERT_GE(f0.objects_gt.size(), 3u);
  EXPECT_EQ(f0.objects_gt[0].cls, ObjectClass::DontCare);
  EXPECT_EQ(f0.objects_gt[2].cls, ObjectClass::Van);
  EXPECT_EQ(f0.objects_gt[2].id, 0);
  // Detections: every class file's lines of frame 0.
  const Camera& cam = *ds.calibration().camera;
  std::size_t expected = 0;
  for (const char* c : {"Car", "Pedestrian", "Cyclist"}) {
    for (const Object3D& d : read_kitti_detections(kitti / "detections" / (std::string("pointrcnn_") + c) / "0000.txt", cam)) {
      expected += d.frame == 0 ? 1 : 0;
    }
  }
  EXPECT_EQ(f0.detections.size(), expected);
  const Frame f153 = ds.frame(153);
  EXPECT_NEAR(f153.stamp, 15.3, 1e-12);
  EXPECT_EQ(f153.cloud.size(), 98532u);
  EXPECT_THROW((void)ds.frame(154), std::out_of_range);
}

TEST(KittiTrackingDatasetReal, DerivedTimeAndMaxFrames) {
  LIOTRACK_REQUIRE_KITTI(kitti);
  KittiDatasetConfig cfg;
  cfg.derive_point_time = true;
  cfg.max_frames = 3;
  const KittiTrackingDataset ds(kitti, "0000", cfg);
  EXPECT_EQ(ds.size(), 3u);
  const Frame f = ds.frame(2);
  ASSERT_TRUE(f.cloud.has_time());
  ASSERT_TRUE(f.cloud.has_ring());
  EXPECT_EQ(f.cloud.time.size(), f.cloud.size());
  const auto [tmin, tmax] = std::minmax_element(f.cloud.time.begin(), f.cloud.time.end());
  EXPECT_GE(*tmin, -0.05f);
  EXPECT_LE(*tmax, 0.05f);
  EXPECT_EQ(*std::max_element(f.cloud.ring.begin(), f.cloud.ring.end()), 63);
}

TEST(KittiTrackingDatasetReal, SequenceWithoutSweeps) {
  LIOTRACK_REQUIRE_KITTI(kitti);
  const KittiTrackingDataset ds(kitti, "0002");
  EXPECT_FALSE(ds.info().has_lidar);
  EXPECT_EQ(ds.size(), 233u);
  EXPECT_FALSE(ds.info().has_detections);
  const Frame f = ds.frame(10);
  EXPECT_TRUE(f.cloud.empty());
  EXPECT_TRUE(f.T_world_lidar_gt);
  EXPECT_TRUE(f.detections.empty());
}

TEST(KittiTrackingDataset, BadConfigAndMissingParts) {
  const auto dir = testing::temp_dir();
  KittiDatasetConfig cfg;
  cfg.classes = {"Van"};
  try {
    (void)KittiTrackingDataset(dir, "0000", cfg);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "classes");
  }
  EXPECT_THROW((void)KittiTrackingDataset(dir, "0000"), InputError);  // no training/ folder
  fs::create_directories(dir / "training");
  try {
    (void)KittiTrackingDataset(dir, "0000");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(e.path().find("calib"), std::string::npos) << e.what();
  }
}

// The calibration of the hand-built tracking roots below: P2 700 px, LiDAR x = camera z.
const char* const kHandCalib =
    "P0: 1 0 0 0 0 1 0 0 0 0 1 0\nP1: 1 0 0 0 0 1 0 0 0 0 1 0\nP2: 700 0 600 0 0 700 180 0 0 0 1 0\n"
    "P3: 1 0 0 0 0 1 0 0 0 0 1 0\nR_rect: 1 0 0 0 1 0 0 0 1\n"
    "Tr_velo_cam: 0 -1 0 0 0 0 -1 0 1 0 0 0\nTr_imu_velo: 1 0 0 -1 0 1 0 0 0 0 1 0\n";

// A GPS jump in the OXTS packets (0.01 deg of latitude, 1.1 km, within one frame) and a
// sequence without OXTS are reported (both were silent before).
TEST(KittiTrackingDataset, OxtsJumpsAndMissingOxtsAreReported) {
  const auto root = testing::temp_dir();
  const auto tr = root / "training";
  testing::write_file(tr / "calib" / "0007.txt", kHandCalib);
  testing::write_file(tr / "calib" / "0008.txt", kHandCalib);
  std::string oxts;
  for (const char* lat : {"49", "49.00001", "49.01001", "49.01002"}) {
    oxts += std::string(lat) + " 8.4 100 0 0 0 0 0 0 0 0 0 0 9.81 0 0 9.81 0 0 0 0 0 0 0.5 0.1 4 9 4 4 0\n";
  }
  testing::write_file(tr / "oxts" / "0007.txt", oxts);
  testing::write_file(tr / "label_02" / "0008.txt", "0 3 Car 0 0 0 10 20 30 40 1.5 1.6 4 0 1.5 10 0\n");
  std::vector<std::string> warnings;
  const KittiTrackingDataset ds(root, "0007", {}, [&](const std::string& w) { warnings.push_back(w); });
  ASSERT_EQ(warnings.size(), 2u);  // and the one about the layout's missing timestamps
  // 0.01 deg of latitude: 6378137 m x 0.01 pi / 180 = 1113 m (the Mercator scale cancels).
  EXPECT_NE(warnings[0].find("oxts/0007.txt: packet 2 (0-based) lies 1113 m from the one before it (1 steps"),
            std::string::npos)
      << warnings[0];
  warnings.clear();
  const KittiTrackingDataset none(root, "0008", {}, [&](const std::string& w) { warnings.push_back(w); });
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find("oxts/0008.txt: missing: no IMU, GNSS or ground-truth poses"), std::string::npos)
      << warnings[0];
  EXPECT_EQ(none.size(), 1u);  // the frames of the labels
}

// A detection of the Car file that says Pedestrian (type code 1) is kept as coded, with a warning.
TEST(KittiTrackingDataset, DetectionsOfAnotherClassThanTheirFileAreReported) {
  const auto root = testing::temp_dir();
  testing::write_file(root / "training" / "calib" / "0008.txt", kHandCalib);
  testing::write_file(root / "training" / "label_02" / "0008.txt", "0 3 Car 0 0 0 10 20 30 40 1.5 1.6 4 0 1.5 10 0\n");
  testing::write_file(root / "detections" / "pointrcnn_Car" / "0008.txt",
                      "0,2,100,100,200,200,5.0,1.5,1.6,3.9,1.0,1.7,10.0,0.1,0.0\n"
                      "0,1,300,100,350,200,4.0,1.7,0.6,0.8,3.0,1.7,10.0,0.1,0.0\n");
  KittiDatasetConfig cfg;
  cfg.detections = KittiDetectionSource::PointRcnn;
  cfg.classes = {"Car"};
  std::vector<std::string> warnings;
  const KittiTrackingDataset ds(root, "0008", cfg, [&](const std::string& w) { warnings.push_back(w); });
  const std::string want = "pointrcnn_Car/0008.txt: 1 of 2 detections carry the type code of another class than Car";
  EXPECT_EQ(std::count_if(warnings.begin(), warnings.end(), [&](const std::string& w) { return w.find(want) != std::string::npos; }),
            1);
  const Frame f = ds.frame(0);
  ASSERT_EQ(f.detections.size(), 2u);
  EXPECT_EQ(f.detections[1].cls, ObjectClass::Pedestrian);
}

// A hand-built tracking root: 3 OXTS frames but sweeps 000000 and 000002 only (000001 is
// missing), a label file and one truncated sweep later on.
TEST(KittiTrackingDataset, MissingSweepsAreADocumentedSkip) {
  const auto root = testing::temp_dir();
  const auto tr = root / "training";
  testing::write_file(tr / "calib" / "0007.txt", kHandCalib);
  std::string oxts;
  for (int i = 0; i < 3; ++i) {
    oxts += "49 8.4" + std::string(i == 0 ? "" : "0001") + " 100 0 0 0 0 0 0 0 0 0 0 9.81 0 0 9.81 0 0 0 0 0 0 0.5 0.1 4 9 4 4 0\n";
  }
  testing::write_file(tr / "oxts" / "0007.txt", oxts);
  testing::write_file(tr / "label_02" / "0007.txt",
                      "1 3 Car 0 0 0 10 20 30 40 1.5 1.6 4 0 1.5 10 0\n5 4 Car 0 0 0 10 20 30 40 1.5 1.6 4 0 1.5 10 0\n");
  PointCloud c;
  c.points = {{10, 0, 0}, {0, 0, 0}};
  c.intensity = {0.5f, 0.0f};
  fs::create_directories(tr / "velodyne" / "0007");
  write_kitti_bin(tr / "velodyne" / "0007" / "000000.bin", c);
  write_kitti_bin(tr / "velodyne" / "0007" / "000002.bin", c);
  std::vector<std::string> warnings;
  const KittiTrackingDataset ds(root, "0007", {}, [&](const std::string& w) { warnings.push_back(w); });
  ASSERT_EQ(warnings.size(), 3u);
  EXPECT_NE(warnings[0].find("1 sweeps for 3 frames (" + (tr / "velodyne" / "0007" / "000001.bin").string() + " is missing)"),
            std::string::npos)
      << warnings[0];
  // The label of frame 5 lies beyond the one frame.
  EXPECT_NE(warnings[1].find("label_02/0007.txt: labels up to frame 5, but the sequence has 1 frames"), std::string::npos)
      << warnings[1];
  EXPECT_EQ(ds.size(), 1u);
  const Frame f = ds.frame(0);
  EXPECT_EQ(f.cloud.size(), 1u);  // the origin point dropped
  EXPECT_TRUE(f.objects_gt.empty());
  EXPECT_NEAR((*f.T_world_lidar_gt * Vec3::Zero() - Vec3(1, 0, 0)).norm(), 0.0, 1e-12);  // T_imu_lidar
  // A truncated sweep is an InputError naming the file when the frame is read.
  std::string bytes(40, '\0');
  testing::write_file(tr / "velodyne" / "0007" / "000001.bin", bytes);
  const KittiTrackingDataset ds3(root, "0007");
  EXPECT_EQ(ds3.size(), 3u);
  EXPECT_EQ(ds3.frame(2).cloud.size(), 1u);
  try {
    (void)ds3.frame(1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(e.path().find("000001.bin"), std::string::npos);
    EXPECT_NE(e.reason().find("truncated"), std::string::npos);
  }
}

// Parked cars moved into the world with the OXTS poses stay put: for every Car/Van track seen
// in at least 10 frames whose world centre never leaves a 1 m ball around its mean, the RMS
// about the mean. The data README measured a median of 0.14-0.19 m per parked car. A wrong
// axis, sign or extrinsic in the chain label -> LiDAR -> IMU -> world smears parked cars over
// metres as the car drives, and none would pass the selection.
TEST(KittiTrackingDatasetReal, ParkedCarsStayPutInTheWorld) {
  LIOTRACK_REQUIRE_KITTI(kitti);
  std::size_t sequences_with_parked = 0;
  for (const char* seq : {"0000", "0002", "0003", "0004", "0005", "0007", "0009", "0011", "0017", "0020"}) {
    KittiDatasetConfig cfg;
    const KittiTrackingDataset ds(kitti, seq, cfg);
    const SE3 T_imu_lidar = ds.calibration().T_lidar_imu.inverse();
    // Labels and poses only (no sweeps needed).
    std::map<int, std::vector<Vec3>> tracks;
    const auto labels = read_kitti_labels(kitti / "training" / "label_02" / (std::string(seq) + ".txt"));
    for (const KittiLabel& L : labels) {
      if (L.type != ObjectClass::Car && L.type != ObjectClass::Van) continue;
      if (static_cast<std::size_t>(L.frame) >= ds.imu_poses().size()) continue;
      const Object3D o = kitti_label_to_object(L, ds.calibration());
      tracks[L.track_id].push_back(ds.imu_poses()[static_cast<std::size_t>(L.frame)] * T_imu_lidar * o.box.center);
    }
    std::vector<double> rms;
    for (const auto& [id, c] : tracks) {
      if (c.size() < 10) continue;
      Vec3 mean = Vec3::Zero();
      for (const Vec3& p : c) mean += p;
      mean /= static_cast<double>(c.size());
      double worst = 0.0, ss = 0.0;
      for (const Vec3& p : c) {
        worst = std::max(worst, (p - mean).head<2>().norm());
        ss += (p - mean).head<2>().squaredNorm();
      }
      if (worst < 1.0) rms.push_back(std::sqrt(ss / static_cast<double>(c.size())));
    }
    std::cout << "[ measured ] sequence " << seq << ": " << rms.size() << " parked cars, median BEV RMS "
              << median(rms) << " m\n";
    if (std::string(seq) == "0000") {
      EXPECT_GE(rms.size(), 5u);  // 9 measured
    }
    if (rms.size() < 3) continue;
    ++sequences_with_parked;
    EXPECT_LT(median(rms), 0.25) << seq;
  }
  EXPECT_GE(sequences_with_parked, 5u);
}

TEST(KittiRawDatasetReal, Drive0005WithTheTrackingSweeps) {
  LIOTRACK_REQUIRE_KITTI(kitti);
  KittiRawConfig cfg;
  cfg.calib_file = (kitti / "training" / "calib" / "0000.txt").string();
  cfg.velodyne_dir = (kitti / "training" / "velodyne" / "0000").string();
  cfg.label_file = (kitti / "training" / "label_02" / "0000.txt").string();
  std::vector<std::string> warnings;
  const KittiRawDataset raw(kitti / "raw" / "2011_09_26" / "2011_09_26_drive_0005_sync", cfg,
                            [&](const std::string& w) { warnings.push_back(w); });
  EXPECT_TRUE(warnings.empty()) << warnings.front();  // spacing 0.0998-0.1102 s: no gap
  EXPECT_EQ(raw.size(), 154u);
  EXPECT_TRUE(raw.info().has_lidar);
  EXPECT_NEAR(raw.info().lidar_rate, 10.0, 0.5);
  EXPECT_NEAR(raw.start_time(), 1317042272.349659964, 1e-5);  // 2011-09-26 13:04:32.349659964
  const KittiTrackingDataset tracking(kitti, "0000");
  for (std::size_t i : {std::size_t{0}, std::size_t{1}, std::size_t{77}, std::size_t{153}}) {
    const Frame r = raw.frame(i);
    const Frame t = tracking.frame(i);
    EXPECT_EQ(r.cloud.size(), t.cloud.size());
    EXPECT_LT((r.T_world_lidar_gt->matrix() - t.T_world_lidar_gt->matrix()).norm(), 1e-12);
    EXPECT_EQ(r.objects_gt.size(), t.objects_gt.size());
    EXPECT_EQ(r.imu[0].t, r.stamp);
  }
  EXPECT_NEAR(raw.frame(1).stamp, 0.110132202, 1e-9);  // from timestamps.txt, not 0.1
  KittiRawConfig no_calib;
  EXPECT_THROW((void)KittiRawDataset(kitti / "raw" / "2011_09_26" / "2011_09_26_drive_0005_sync", no_calib), ConfigError);
}

TEST(KittiRawDataset, GapsAreReported) {
  const auto dir = testing::temp_dir();
  const char* line =
      "49.011212804408 8.4228850417969 112.83492279053 0.022447 1e-05 -1.2219096732051 -3.3 1.1 3.5 0.03 -0.03 "
      "-0.29 0.03 9.99 -0.3 -0.19 9.99 -0.01 0.02 0.14 -0.01 0.02 0.14 0.49 0.06 4 10 4 4 0\n";
  testing::write_file(dir / "oxts" / "timestamps.txt",
                      "2011-09-26 13:04:32.0\n2011-09-26 13:04:32.1\n2011-09-26 13:04:32.5\n");
  for (const char* n : {"0000000000.txt", "0000000001.txt", "0000000002.txt"}) testing::write_file(dir / "oxts" / "data" / n, line);
  testing::write_file(dir / "calib.txt",
                      "P0: 1 0 0 0 0 1 0 0 0 0 1 0\nP1: 1 0 0 0 0 1 0 0 0 0 1 0\nP2: 1 0 0 0 0 1 0 0 0 0 1 0\n"
                      "P3: 1 0 0 0 0 1 0 0 0 0 1 0\nR0_rect: 1 0 0 0 1 0 0 0 1\n"
                      "Tr_velo_to_cam: 0 -1 0 0 0 0 -1 0 1 0 0 0\nTr_imu_to_velo: 1 0 0 0 0 1 0 0 0 0 1 0\n");
  KittiRawConfig cfg;
  cfg.calib_file = (dir / "calib.txt").string();
  std::vector<std::string> warnings;
  const KittiRawDataset raw(dir, cfg, [&](const std::string& w) { warnings.push_back(w); });
  EXPECT_EQ(raw.size(), 3u);
  EXPECT_FALSE(raw.info().has_lidar);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("between frames 1 and 2"), std::string::npos) << warnings[0];
  EXPECT_NEAR(raw.frame(2).stamp, 0.5, 1e-12);
  // Sweep stamps from velodyne_points/timestamps.txt, relative to the first OXTS stamp.
  testing::write_file(dir / "velodyne_points" / "timestamps.txt",
                      "2011-09-26 13:04:32.05\n2011-09-26 13:04:32.15\n2011-09-26 13:04:32.25\n");
  const KittiRawDataset velo(dir, cfg);
  EXPECT_NEAR(velo.frame(0).stamp, 0.05, 1e-12);
  EXPECT_NEAR(velo.frame(2).stamp, 0.25, 1e-12);
  // OXTS samples at 0, 0.1, 0.5 s go to the frames whose interval (previous stamp, stamp] holds
  // them: one each for frames 0 and 1, none for frame 2 (0.5 s is after the last sweep).
  ASSERT_EQ(velo.frame(0).imu.size(), 1u);
  ASSERT_EQ(velo.frame(1).imu.size(), 1u);
  EXPECT_NEAR(velo.frame(1).imu[0].t, 0.1, 1e-12);
  EXPECT_NEAR(velo.frame(1).gnss[0].t, 0.1, 1e-12);
  EXPECT_TRUE(velo.frame(2).imu.empty());
  testing::write_file(dir / "velodyne_points" / "timestamps.txt", "2011-09-26 13:04:32.05\n");
  EXPECT_THROW((void)KittiRawDataset(dir, cfg), InputError);  // count mismatch
}

namespace frame_change {

// Tr_imu_to_velo = [Rx(90 deg) | (-1, 0.5, 0.3)]: a rotation that maps a yaw rate in the IMU
// frame (0, 0, w) to (0, -w, 0) in the LiDAR frame, so a missing or inverted change of frame
// shows.
void write_rotating_sequence(const fs::path& root) {
  const auto tr = root / "training";
  testing::write_file(tr / "calib" / "0001.txt",
                      "P0: 1 0 0 0 0 1 0 0 0 0 1 0\nP1: 1 0 0 0 0 1 0 0 0 0 1 0\nP2: 700 0 600 0 0 700 180 0 0 0 1 0\n"
                      "P3: 1 0 0 0 0 1 0 0 0 0 1 0\nR_rect: 1 0 0 0 1 0 0 0 1\n"
                      "Tr_velo_cam: 0 -1 0 0 0 0 -1 0 1 0 0 0\nTr_imu_velo: 1 0 0 -1 0 0 -1 0.5 0 1 0 0.3\n");
  // The car turns in place at 0.5 rad/s (yaw 0.05 rad a frame), level, body rate (0, 0, 0.5).
  std::string oxts;
  for (int i = 0; i < 5; ++i) {
    oxts += "49 8.4 100 0 0 " + std::to_string(0.05 * i) +
            " 0 0 0 0 0 0 0 9.81 0 0 9.81 0 0 0.5 0 0 0.5 0.5 0.1 4 9 4 4 0\n";
  }
  testing::write_file(tr / "oxts" / "0001.txt", oxts);
}

}  // namespace frame_change

TEST(KittiTrackingDataset, ImuSamplesStayInTheImuFrameAndTheCalibrationMovesThemToTheLidar) {
  const auto root = testing::temp_dir();
  frame_change::write_rotating_sequence(root);
  const KittiTrackingDataset ds(root, "0001");
  ASSERT_EQ(ds.size(), 5u);
  const SE3& T_lidar_imu = ds.calibration().T_lidar_imu;
  const Mat3 Rx90 = (Mat3() << 1, 0, 0, 0, 0, -1, 0, 1, 0).finished();
  EXPECT_LT((T_lidar_imu.rotation() - Rx90).norm(), 1e-12);
  EXPECT_LT((T_lidar_imu.translation() - Vec3(-1.0, 0.5, 0.3)).norm(), 1e-12);
  for (std::size_t i = 0; i + 1 < ds.size(); ++i) {
    const Frame a = ds.frame(i);
    const Frame b = ds.frame(i + 1);
    // The sample is the IMU's own measurement (the odometry applies T_lidar_imu itself).
    ASSERT_EQ(a.imu.size(), 1u);
    EXPECT_LT((a.imu[0].gyro - Vec3(0.0, 0.0, 0.5)).norm(), 1e-12);
    EXPECT_LT((a.imu[0].acc - Vec3(0.0, 0.0, 9.81)).norm(), 1e-12);
    // The LiDAR's rotation between the ground-truth poses is the gyro's, moved by R_lidar_imu:
    // by hand Rx(90) (0, 0, 0.05) = (0, -0.05, 0).
    const Vec3 theta_lidar = SO3::from_matrix(a.T_world_lidar_gt->rotation().transpose() * b.T_world_lidar_gt->rotation()).log();
    EXPECT_LT((theta_lidar - Vec3(0.0, -0.05, 0.0)).norm(), 1e-9);
    EXPECT_LT((theta_lidar - T_lidar_imu.rotation() * a.imu[0].gyro * 0.1).norm(), 1e-9);
    // The LiDAR origin seen from the IMU: -R^T t = (1, -0.3, 0.5) by hand, at every pose.
    const Vec3 p = ds.imu_poses()[i].inverse() * a.T_world_lidar_gt->translation();
    EXPECT_LT((p - Vec3(1.0, -0.3, 0.5)).norm(), 1e-9);
  }
}

TEST(KittiRawDatasetReal, GyroMovedToTheLidarFrameMatchesTheLidarPoses) {
  // Real data: the LiDAR rotation between consecutive ground-truth poses (OXTS attitude moved to
  // the LiDAR) against the gyro (trapezoid over the packet stamps) moved with R_lidar_imu, left in
  // the IMU frame, and moved the wrong way (R_imu_lidar). Tr_imu_to_velo of 0000 rotates by
  // 0.85 deg about x: the right change of frame must fit best.
  LIOTRACK_REQUIRE_KITTI(kitti);
  KittiRawConfig cfg;
  cfg.calib_file = (kitti / "training" / "calib" / "0000.txt").string();
  const KittiRawDataset raw(kitti / "raw" / "2011_09_26" / "2011_09_26_drive_0005_sync", cfg);
  const Mat3 R_li = raw.calibration().T_lidar_imu.rotation();
  double sq_right = 0.0, sq_none = 0.0, sq_wrong = 0.0;
  std::size_t n = 0;
  Frame a = raw.frame(0);
  for (std::size_t i = 1; i < raw.size(); ++i) {
    const Frame b = raw.frame(i);
    const Vec3 theta =
        SO3::from_matrix(a.T_world_lidar_gt->rotation().transpose() * b.T_world_lidar_gt->rotation()).log();
    const Vec3 g = 0.5 * (a.imu[0].gyro + b.imu[0].gyro) * (b.stamp - a.stamp);
    sq_right += (theta - R_li * g).squaredNorm();
    sq_none += (theta - g).squaredNorm();
    sq_wrong += (theta - R_li.transpose() * g).squaredNorm();
    ++n;
    a = b;
  }
  const double deg = 180.0 / 3.141592653589793;
  const double right = std::sqrt(sq_right / static_cast<double>(n)) * deg;
  const double none = std::sqrt(sq_none / static_cast<double>(n)) * deg;
  const double wrong = std::sqrt(sq_wrong / static_cast<double>(n)) * deg;
  std::cout << "gyro vs LiDAR poses, RMS deg per frame: R_lidar_imu " << right << ", none " << none
            << ", R_imu_lidar " << wrong << "\n";
  EXPECT_LT(right, none);
  EXPECT_LT(none, wrong);
}

TEST(KittiTrackingDatasetReal, RawTimestampsWhereTheDriveIsPresent) {
  LIOTRACK_REQUIRE_KITTI(kitti);
  KittiDatasetConfig cfg;
  cfg.timestamps = KittiTimestamps::Raw;
  std::vector<std::string> warnings;
  const KittiTrackingDataset ds(kitti, "0000", cfg, [&](const std::string& w) { warnings.push_back(w); });
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_EQ(ds.frame(0).stamp, 0.0);
  EXPECT_NEAR(ds.frame(1).stamp, 0.110132202, 1e-9);  // 13:04:32.459792166 - 13:04:32.349659964
  const Frame f = ds.frame(1);
  ASSERT_EQ(f.imu.size(), 1u);
  EXPECT_EQ(f.imu[0].t, f.stamp);
  // Sequence 0002's drive (0011) is not in the data folder: the period, with a warning.
  warnings.clear();
  const KittiTrackingDataset other(kitti, "0002", cfg, [&](const std::string& w) { warnings.push_back(w); });
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("no raw drive"), std::string::npos) << warnings[0];
  EXPECT_NEAR(other.frame(3).stamp, 0.3, 1e-12);
  EXPECT_EQ(kitti_raw_drive("0017"), "2011_09_28/2011_09_28_drive_0043_sync");
  EXPECT_EQ(kitti_raw_drive("0001"), "");
}

// The least-squares line by hand: stamps 0, 0.11, 0.2, 0.31 (i mean 1.5, t mean 0.155):
// b = sum (i - 1.5)(t - 0.155) / sum (i - 1.5)^2 = 0.51 / 5 = 0.102, a = 0.155 - 1.5 b = 0.002.
TEST(KittiTimestamps, SteadyStampsAreTheLeastSquaresLine) {
  const std::vector<double> t{0.0, 0.11, 0.2, 0.31};
  const std::vector<double> s = steady_stamps(t, 6);
  ASSERT_EQ(s.size(), 6u);
  const double expected[6] = {0.002, 0.104, 0.206, 0.308, 0.410, 0.512};
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(s[i], expected[i], 1e-12) << i;
  // A large offset (Unix seconds) does not cost precision.
  std::vector<double> big = t;
  for (double& x : big) x += 1.3e9;
  EXPECT_NEAR(steady_stamps(big, 1)[0] - 1.3e9, 0.002, 1e-6);
  EXPECT_THROW((void)steady_stamps({1.0}, 1), std::invalid_argument);
}

// Scanner stamps on 0000: the frames on the line through the packet stamps (period 0.10328 s,
// measured from timestamps.txt), every OXTS packet delivered once at its own stamp in the frame
// whose interval holds it, the ground truth still packet i's pose.
TEST(KittiTrackingDatasetReal, ScannerTimestampsKeepThePacketsAtTheirStamps) {
  LIOTRACK_REQUIRE_KITTI(kitti);
  KittiDatasetConfig raw_cfg;
  raw_cfg.timestamps = KittiTimestamps::Raw;
  KittiDatasetConfig cfg;
  cfg.timestamps = KittiTimestamps::Scanner;
  std::vector<std::string> warnings;
  const KittiTrackingDataset raw(kitti, "0000", raw_cfg);
  const KittiTrackingDataset ds(kitti, "0000", cfg, [&](const std::string& w) { warnings.push_back(w); });
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  ASSERT_EQ(ds.size(), raw.size());
  // The frames without their sweeps (the stamps, samples and poses are what is checked).
  std::vector<Frame> f(ds.size());
  std::vector<Frame> r(ds.size());
  for (std::size_t i = 0; i < ds.size(); ++i) {
    f[i] = ds.frame(i);
    r[i] = raw.frame(i);
    f[i].cloud = {};
    r[i].cloud = {};
  }
  const double period = (f.back().stamp - f.front().stamp) / static_cast<double>(f.size() - 1);
  EXPECT_NEAR(period, 0.10328, 5e-5);
  std::size_t packets = 0;
  double max_offset = 0.0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (i > 0) {
      EXPECT_NEAR(f[i].stamp - f[i - 1].stamp, period, 1e-9);
    }
    max_offset = std::max(max_offset, std::abs(f[i].stamp - r[i].stamp));
    ASSERT_TRUE(f[i].T_world_lidar_gt && r[i].T_world_lidar_gt);
    EXPECT_LT((f[i].T_world_lidar_gt->translation() - r[i].T_world_lidar_gt->translation()).norm(), 1e-12);
    ASSERT_EQ(f[i].imu.size(), f[i].gnss.size());
    for (const ImuSample& s : f[i].imu) {
      EXPECT_LE(s.t, f[i].stamp);
      if (i > 0) {
        EXPECT_GT(s.t, f[i - 1].stamp);
      }
      // The sample is one of the raw packets, at its stamp.
      const auto same = [&](const Frame& rj) { return rj.imu[0].t == s.t && rj.imu[0].gyro == s.gyro; };
      EXPECT_TRUE(std::any_of(r.begin(), r.end(), same)) << "frame " << i << " sample at " << s.t;
    }
    packets += f[i].imu.size();
  }
  // The packets after the last frame's stamp are not delivered; at most one is.
  EXPECT_GE(packets + 1, ds.size());
  EXPECT_LE(packets, ds.size());
  // The packets are within 8 ms of the line (measured 7.7 ms).
  EXPECT_GT(max_offset, 0.004);
  EXPECT_LT(max_offset, 0.008);
}

// Scanner stamps on a hand-made drive: packets at 0, 0.11, 0.20, 0.31, 0.40 s. The line by hand:
// i mean 2, t mean 0.204, b = sum (i - 2)(t - 0.204) / 10 = 1.0 / 10 = 0.1, a = 0.204 - 0.2 =
// 0.004, so the frames are at 0.004, 0.104, 0.204, 0.304, 0.404 s and hold the packets
// 0 | - | 0.11, 0.20 | - | 0.31, 0.40 (each at its own stamp); --frames 3 keeps the same line.
TEST(KittiTrackingDataset, ScannerStampsByHand) {
  const auto root = testing::temp_dir();
  frame_change::write_rotating_sequence(root);
  const auto tr = root / "training";
  fs::copy_file(tr / "calib" / "0001.txt", tr / "calib" / "0000.txt");
  fs::copy_file(tr / "oxts" / "0001.txt", tr / "oxts" / "0000.txt");
  const fs::path ts = root / "raw" / "2011_09_26" / "2011_09_26_drive_0005_sync" / "oxts" / "timestamps.txt";
  testing::write_file(ts, "2011-09-26 13:04:32.000000000\n2011-09-26 13:04:32.110000000\n2011-09-26 13:04:32.200000000\n"
                          "2011-09-26 13:04:32.310000000\n2011-09-26 13:04:32.400000000\n");
  KittiDatasetConfig cfg;
  cfg.timestamps = KittiTimestamps::Scanner;
  std::vector<std::string> warnings;
  const KittiTrackingDataset ds(root, "0000", cfg, [&](const std::string& w) { warnings.push_back(w); });
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  ASSERT_EQ(ds.size(), 5u);
  const std::vector<std::vector<double>> packets{{0.0}, {}, {0.11, 0.20}, {}, {0.31, 0.40}};
  for (std::size_t i = 0; i < ds.size(); ++i) {
    const Frame f = ds.frame(i);
    EXPECT_NEAR(f.stamp, 0.004 + 0.1 * static_cast<double>(i), 1e-9) << i;
    ASSERT_EQ(f.imu.size(), packets[i].size()) << i;
    ASSERT_EQ(f.gnss.size(), packets[i].size()) << i;
    for (std::size_t j = 0; j < f.imu.size(); ++j) {
      EXPECT_NEAR(f.imu[j].t, packets[i][j], 1e-9);
      EXPECT_NEAR(f.gnss[j].t, packets[i][j], 1e-9);
    }
    // The ground truth is packet i's pose (yaw 0.05 i).
    EXPECT_NEAR(SO3::from_matrix(ds.imu_poses()[i].rotation()).log().z(), 0.05 * static_cast<double>(i), 1e-9);
  }
  cfg.max_frames = 3;
  const KittiTrackingDataset three(root, "0000", cfg);
  ASSERT_EQ(three.size(), 3u);
  EXPECT_NEAR(three.frame(2).stamp, 0.204, 1e-9);
  EXPECT_EQ(three.frame(2).imu.size(), 2u);
  // Without the raw drive (sequence 0001 has none): the period, with a warning.
  warnings.clear();
  const KittiTrackingDataset none(root, "0001", KittiDatasetConfig{cfg}, [&](const std::string& w) { warnings.push_back(w); });
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("no raw drive"), std::string::npos) << warnings[0];
  EXPECT_NEAR(none.frame(2).stamp, 0.2, 1e-12);
  EXPECT_EQ(none.frame(2).imu.size(), 1u);
  // A drive of one stamp cannot give a line.
  testing::write_file(ts, "2011-09-26 13:04:32.000000000\n");
  cfg.max_frames = 1;
  EXPECT_THROW((void)KittiTrackingDataset(root, "0000", cfg), InputError);
  cfg.timestamps = KittiTimestamps::Raw;  // raw stamps need only the frames' stamps
  EXPECT_NO_THROW((void)KittiTrackingDataset(root, "0000", cfg));
}

TEST(KittiTrackingDataset, RawTimestampsTooFewIsAnError) {
  const auto root = testing::temp_dir();
  frame_change::write_rotating_sequence(root);  // 5 OXTS packets, sequence 0001 (no known drive)
  KittiDatasetConfig cfg;
  cfg.timestamps = KittiTimestamps::Raw;
  std::vector<std::string> warnings;
  const KittiTrackingDataset ds(root, "0001", cfg, [&](const std::string& w) { warnings.push_back(w); });
  EXPECT_EQ(warnings.size(), 1u);
  // 0000 with a raw drive of 2 stamps for its 5 frames.
  const auto tr = root / "training";
  fs::copy_file(tr / "calib" / "0001.txt", tr / "calib" / "0000.txt");
  fs::copy_file(tr / "oxts" / "0001.txt", tr / "oxts" / "0000.txt");
  const fs::path ts = root / "raw" / "2011_09_26" / "2011_09_26_drive_0005_sync" / "oxts" / "timestamps.txt";
  testing::write_file(ts, "2011-09-26 13:04:32.349659964\n2011-09-26 13:04:32.459792166\n");
  try {
    (void)KittiTrackingDataset(root, "0000", cfg);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("timestamps.txt"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("2 stamps for 5 frames"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace liotrack
