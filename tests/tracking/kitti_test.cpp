// The tracker on the real PointRCNN detections of KITTI tracking sequence 0000 (154 frames),
// with and without the OXTS ego poses, checked against the labels.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "liotrack/io/kitti_calib.hpp"
#include "liotrack/io/kitti_detections.hpp"
#include "liotrack/io/kitti_label.hpp"
#include "liotrack/io/kitti_oxts.hpp"
#include "liotrack/tracking/tracker.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

struct Sequence {
  std::vector<std::vector<Object3D>> detections;  // LiDAR frame
  std::vector<std::vector<Object3D>> labels;      // LiDAR frame
  std::vector<std::optional<SE3>> T_world_lidar;
  std::vector<double> stamps;
};

Sequence load(const std::filesystem::path& root, const std::string& seq) {
  const Calibration calib = to_calibration(read_kitti_calib(root / "training/calib" / (seq + ".txt")));
  std::vector<Object3D> all;
  for (const char* cls : {"Car", "Pedestrian", "Cyclist"}) {
    const auto d = read_kitti_detections(root / "detections" / (std::string("pointrcnn_") + cls) / (seq + ".txt"),
                                         *calib.camera);
    all.insert(all.end(), d.begin(), d.end());
  }
  const std::vector<SE3> T_world_imu = oxts_to_poses(read_oxts_tracking(root / "training/oxts" / (seq + ".txt")));
  Sequence s;
  const std::size_t n = T_world_imu.size();
  s.detections = group_by_frame(all, n);
  s.labels = kitti_labels_by_frame(read_kitti_labels(root / "training/label_02" / (seq + ".txt")), *calib.camera, n);
  const SE3 T_imu_lidar = calib.T_lidar_imu.inverse();
  for (std::size_t i = 0; i < n; ++i) {
    s.T_world_lidar.emplace_back(T_world_imu[i] * T_imu_lidar);
    s.stamps.push_back(0.1 * static_cast<double>(i));  // the tracking layout has no stamps
  }
  return s;
}

struct Recall {
  int labelled = 0;     // labelled cars within 40 m
  int detected = 0;     // ... with a detection within 1.5 m
  int tracked = 0;      // ... with a reported track within 1.5 m
  int reported = 0;     // reported tracks
  int near_label = 0;   // reported tracks within 1.5 m of any labelled object
  std::set<int> ids;
};

bool near(const Object3D& a, const Object3D& b) {
  return (a.box.center - b.box.center).head<2>().norm() <= 1.5;
}

Recall evaluate(const Sequence& s, const std::vector<std::vector<Object3D>>& tracks) {
  Recall r;
  for (std::size_t i = 0; i < s.labels.size(); ++i) {
    for (const Object3D& gt : s.labels[i]) {
      if (gt.cls != ObjectClass::Car || gt.box.center.head<2>().norm() > 40.0) continue;
      ++r.labelled;
      bool det = false;
      bool trk = false;
      for (const Object3D& d : s.detections[i]) det = det || (d.cls == ObjectClass::Car && near(d, gt));
      for (const Object3D& t : tracks[i]) trk = trk || (t.cls == ObjectClass::Car && near(t, gt));
      r.detected += det;
      r.tracked += trk;
    }
    for (const Object3D& t : tracks[i]) {
      ++r.reported;
      r.ids.insert(t.id);
      bool any = false;
      for (const Object3D& gt : s.labels[i]) any = any || (gt.cls != ObjectClass::DontCare && near(t, gt));
      r.near_label += any;
    }
  }
  return r;
}

TEST(KittiTracking, Sequence0000WithAndWithoutEgoPoses) {
  LIOTRACK_REQUIRE_KITTI(root);
  const Sequence s = load(root, "0000");
  ASSERT_EQ(s.detections.size(), 154u);
  for (const bool with_poses : {true, false}) {
    std::vector<std::string> warnings;
    const auto tracks = track_sequence(s.detections, s.stamps,
                                       with_poses ? s.T_world_lidar : std::vector<std::optional<SE3>>{},
                                       TrackerConfig{}, [&](const std::string& w) { warnings.push_back(w); });
    ASSERT_EQ(tracks.size(), 154u);
    EXPECT_TRUE(warnings.empty()) << warnings.front();
    const Recall r = evaluate(s, tracks);
    const double r_det = static_cast<double>(r.detected) / r.labelled;
    const double r_trk = static_cast<double>(r.tracked) / r.labelled;
    const std::string mode = with_poses ? "world" : "lidar";
    RecordProperty(mode + "_labelled", r.labelled);
    RecordProperty(mode + "_detector_recall", std::to_string(r_det));
    RecordProperty(mode + "_tracker_recall", std::to_string(r_trk));
    RecordProperty(mode + "_reported", r.reported);
    RecordProperty(mode + "_reported_near_label", r.near_label);
    RecordProperty(mode + "_track_ids", static_cast<int>(r.ids.size()));
    EXPECT_EQ(r.labelled, 243);  // labelled Car boxes within 40 m in 0000 (the material of the check)
    EXPECT_GE(r_trk, 0.8) << mode;
    EXPECT_GE(r_trk, r_det - 0.1) << mode;
  }
}

}  // namespace
}  // namespace liotrack
