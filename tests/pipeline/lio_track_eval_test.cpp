// Evaluation helpers on a hand-made data set: which labelled objects move, point labels from
// their boxes, the static-object consistency (hand-computed), and the Fig. 4 style pictures.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "liotrack/pipeline/lio_track_eval.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

// Ego moves 1 m along x per frame (stamps 0.1 s apart). Car 1 parked at world (10, 4, 0), car 2
// drives 2 m per frame along world x from (0, -4, 0), a pedestrian (id 3) stands at (5, 8, 0).
// Each frame: one point at the centre of every object and one static point at world (3, -10, 0).
class HandDataset final : public Dataset {
 public:
  HandDataset() {
    info_.name = "hand";
    info_.num_frames = 8;
  }
  [[nodiscard]] const DatasetInfo& info() const override { return info_; }
  [[nodiscard]] const Calibration& calibration() const override { return calib_; }
  [[nodiscard]] Frame frame(std::size_t i) const override {
    Frame f;
    f.index = i;
    f.stamp = 0.1 * static_cast<double>(i);
    const SE3 T_wl = SE3::from_translation(Vec3(static_cast<double>(i), 0.0, 0.0));
    f.T_world_lidar_gt = T_wl;
    const SE3 T_lw = T_wl.inverse();
    const auto add = [&](int id, ObjectClass cls, const Vec3& world) {
      Object3D o;
      o.id = id;
      o.cls = cls;
      o.box = Box3{T_lw * world, Vec3(4.0, 2.0, 1.5), 0.0};
      f.objects_gt.push_back(o);
      f.cloud.points.push_back(T_lw * world);
    };
    add(1, ObjectClass::Car, Vec3(10.0, 4.0, 0.0));
    add(2, ObjectClass::Car, Vec3(2.0 * static_cast<double>(i), -4.0, 0.0));
    add(3, ObjectClass::Pedestrian, Vec3(5.0, 8.0, 0.0));
    f.cloud.points.push_back(T_lw * Vec3(3.0, -10.0, 0.0));
    return f;
  }

 private:
  DatasetInfo info_;
  Calibration calib_;
};

TEST(LioTrackEval, MovingObjectsAndTheirPointLabels) {
  const HandDataset data;
  EXPECT_EQ(moving_object_ids(data, 3.0), (std::set<int>{2}));
  EXPECT_EQ(moving_object_ids(data, 20.0), (std::set<int>{}));  // car 2 spans 14 m
  const auto labelled = label_moving_objects(data, 3.0, 0.2);
  EXPECT_TRUE(labelled->info().has_point_labels);
  for (std::size_t i = 0; i < data.size(); ++i) {
    const Frame f = labelled->frame(i);
    ASSERT_EQ(f.cloud.label.size(), 4u);
    EXPECT_EQ(f.cloud.label[0], kStaticLabel);
    EXPECT_EQ(f.cloud.label[1], 3);  // id 2 + 1
    EXPECT_EQ(f.cloud.label[2], kStaticLabel);
    EXPECT_EQ(f.cloud.label[3], kStaticLabel);
  }
}

// With a camera, points outside its image are kUnlabelled: a camera looking along the LiDAR's
// x axis (z forward), 100 x 100 px, focal 50 px, principal point (50, 50): +-45 deg.
class CameraDataset final : public Dataset {
 public:
  CameraDataset() {
    info_.name = "camera";
    info_.num_frames = 1;
    Camera cam;
    cam.P << 50, 0, 50, 0, 0, 50, 50, 0, 0, 0, 1, 0;
    cam.T_cam_lidar = SE3(SO3::from_matrix((Mat3() << 0, -1, 0, 0, 0, -1, 1, 0, 0).finished()), Vec3::Zero());
    cam.width = 100;
    cam.height = 100;
    calib_.camera = cam;
  }
  [[nodiscard]] const DatasetInfo& info() const override { return info_; }
  [[nodiscard]] const Calibration& calibration() const override { return calib_; }
  [[nodiscard]] Frame frame(std::size_t i) const override {
    Frame f;
    f.index = i;
    f.T_world_lidar_gt = SE3();
    // Ahead (pixel (50, 50)), 30 deg left (u = 50 - 50 tan 30 = 21), 60 deg left (outside),
    // behind, and 30 deg up (v = 50 - 50 tan 30 = 21, inside).
    f.cloud.points = {Vec3(10, 0, 0), Vec3(10, 10 * std::tan(M_PI / 6), 0), Vec3(10, 10 * std::tan(M_PI / 3), 0),
                      Vec3(-10, 0, 0), Vec3(10, 0, 10 * std::tan(M_PI / 6))};
    return f;
  }

 private:
  DatasetInfo info_;
  Calibration calib_;
};

TEST(LioTrackEval, PointsOutsideTheCameraImageAreUnlabelled) {
  const CameraDataset data;
  const Frame f = label_moving_objects(data, 3.0, 0.2)->frame(0);
  EXPECT_EQ(f.cloud.label, (std::vector<std::int32_t>{kStaticLabel, kStaticLabel, kUnlabelled, kUnlabelled, kStaticLabel}));
}

TEST(LioTrackEval, StaticObjectConsistencyByHand) {
  const HandDataset data;
  // Estimate = ground truth: the parked car stays put (the pedestrian is not a Car/Van, car 2
  // moves): one track, RMS 0.
  Trajectory exact;
  for (std::size_t i = 0; i < data.size(); ++i) exact.push_back(0.1 * i, *data.frame(i).T_world_lidar_gt);
  StaticConsistency c = static_object_consistency(data, exact, 3.0);
  EXPECT_EQ(c.num_tracks, 1u);
  EXPECT_NEAR(c.median_rms, 0.0, 1e-12);
  // An estimate that alternates +-0.5 m in y: the car's world centre alternates too, RMS 0.5.
  Trajectory wobble;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const double dy = i % 2 ? 0.5 : -0.5;
    wobble.push_back(0.1 * i, SE3::from_translation(Vec3(0.0, dy, 0.0)) * *data.frame(i).T_world_lidar_gt);
  }
  c = static_object_consistency(data, wobble, 3.0);
  EXPECT_EQ(c.num_tracks, 1u);
  EXPECT_NEAR(c.median_rms, 0.5, 1e-9);
  // No estimate: nothing to measure.
  c = static_object_consistency(data, Trajectory{}, 3.0);
  EXPECT_EQ(c.num_tracks, 0u);
  EXPECT_EQ(c.median_rms, -1.0);
}

TEST(LioTrackEval, WritesTheBeforeAndAfterPictures) {
  LioTrackResult r;
  r.trajectory.push_back(0.0, SE3());
  r.trajectory.push_back(1.0, SE3::from_translation(Vec3(5, 0, 0)));
  for (int i = 0; i < 50; ++i) {
    r.map.points.push_back(Vec3(0.4 * i - 10.0, 3.0, 0.0));
    r.map.label.push_back(i < 10 ? 5 : kStaticLabel);
  }
  r.removed_points = r.map.select(std::vector<std::size_t>{0, 1, 2});
  r.static_map = r.map.select(std::vector<std::size_t>{10, 11, 12, 13});
  const auto dir = testing::temp_dir();
  write_map_cleaning_figure(r, dir / "map.png", 20.0);
  EXPECT_GT(std::filesystem::file_size(dir / "map.png"), 1000u);
  EXPECT_GT(std::filesystem::file_size(dir / "map_after.png"), 1000u);
  EXPECT_THROW(write_map_cleaning_figure(r, dir / "missing_dir" / "map.png", 20.0), std::runtime_error);
}

}  // namespace
}  // namespace liotrack
