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

// A hand-built tracking root: 3 OXTS frames but sweeps 000000 and 000002 only (000001 is
// missing), a label file and one truncated sweep later on.
TEST(KittiTrackingDataset, MissingSweepsAreADocumentedSkip) {
  const auto root = testing::temp_dir();
  const auto tr = root / "training";
  testing::write_file(tr / "calib" / "0007.txt",
                      "P0: 1 0 0 0 0 1 0 0 0 0 1 0\nP1: 1 0 0 0 0 1 0 0 0 0 1 0\nP2: 700 0 600 0 0 700 180 0 0 0 1 0\n"
                      "P3: 1 0 0 0 0 1 0 0 0 0 1 0\nR_rect: 1 0 0 0 1 0 0 0 1\n"
                      "Tr_velo_cam: 0 -1 0 0 0 0 -1 0 1 0 0 0\nTr_imu_velo: 1 0 0 -1 0 1 0 0 0 0 1 0\n");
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
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find("1 sweeps for 3 frames"), std::string::npos) << warnings[0];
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

}  // namespace
}  // namespace liotrack
