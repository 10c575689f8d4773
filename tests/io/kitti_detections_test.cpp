// AB3DMOT/PointRCNN detection files: parsing, bad input, round trip and the real files.

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iostream>

#include "liotrack/core/errors.hpp"
#include "liotrack/io/box_projection.hpp"
#include "liotrack/io/kitti_calib.hpp"
#include "liotrack/io/kitti_detections.hpp"
#include "liotrack/io/kitti_label.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

namespace fs = std::filesystem;

const char* kDets =
    "0,2,298.3125,165.1800,458.2292,293.4391,8.2981,1.9605,1.8137,4.7549,-4.5720,1.8435,13.5308,-2.1125,-1.7867\n"
    "0,1,10,20,30,40,-0.5,1.7,0.6,0.8,2,1.6,9,0.1,0.2\n"
    "\n"
    "5,3,1,2,3,4,3.25,1.7,0.6,1.8,-3,1.6,20,1.5,1.6\n";

Camera ideal_camera() {
  Camera c;
  c.P << 700, 0, 600, 0, 0, 700, 180, 0, 0, 0, 1, 0;
  Mat3 R;
  R << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  c.T_cam_lidar = SE3(SO3::from_matrix(R), Vec3::Zero());
  return c;
}

TEST(KittiDetections, ParsesIntoLidarObjects) {
  const auto dets = read_kitti_detections(testing::write_file(testing::temp_dir() / "d.txt", kDets), ideal_camera());
  ASSERT_EQ(dets.size(), 3u);
  EXPECT_EQ(dets[0].cls, ObjectClass::Car);
  EXPECT_EQ(dets[1].cls, ObjectClass::Pedestrian);
  EXPECT_EQ(dets[2].cls, ObjectClass::Cyclist);
  EXPECT_EQ(dets[2].frame, 5);
  EXPECT_EQ(dets[0].id, -1);
  EXPECT_EQ(dets[0].score, 8.2981);
  EXPECT_EQ(dets[1].score, -0.5);
  ASSERT_TRUE(dets[0].image_box);
  EXPECT_EQ(dets[0].image_box->x2, 458.2292);
  EXPECT_EQ(dets[0].alpha, -1.7867);
  // Pedestrian: bottom centre (2, 1.6, 9), h 1.7 -> LiDAR centre (9, -2, -1.6 + 0.85); yaw = -0.1 - pi/2.
  EXPECT_NEAR((dets[1].box.center - Vec3(9, -2, -0.75)).norm(), 0.0, 1e-12);
  EXPECT_EQ(dets[1].box.size, Vec3(0.8, 0.6, 1.7));
  EXPECT_NEAR(angle_diff(dets[1].box.yaw, -0.1 - M_PI / 2), 0.0, 1e-12);
  const auto by_frame = group_by_frame(dets);
  ASSERT_EQ(by_frame.size(), 6u);
  EXPECT_EQ(by_frame[0].size(), 2u);
  EXPECT_TRUE(by_frame[3].empty());
  EXPECT_EQ(by_frame[5].size(), 1u);
}

TEST(KittiDetections, BadLines) {
  const auto dir = testing::temp_dir();
  const auto check = [&](const std::string& line, const std::string& what) {
    const auto f = testing::write_file(dir / "b.txt", std::string(kDets) + line + "\n");
    try {
      (void)read_kitti_detections(f, ideal_camera());
      FAIL() << what;
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), 5u) << e.what();
      EXPECT_NE(e.reason().find(what), std::string::npos) << e.what();
    }
  };
  check("0,2,1,2,3,4,5,1,1,1,1,1,1,1", "expected 15 comma-separated columns");
  check("0,4,1,2,3,4,5,1,1,1,1,1,1,1,1", "field 'type': unknown code 4");
  check("0,2,1,2,3,4,nan,1,1,1,1,1,1,1,1", "field 'score'");
  check("0,2,1,2,3,4,5,1,1,1,1,1,1,1,", "field 'alpha'");
  check("x,2,1,2,3,4,5,1,1,1,1,1,1,1,1", "field 'frame'");
  EXPECT_THROW((void)read_kitti_detections(dir / "none.txt", ideal_camera()), InputError);
}

TEST(KittiDetections, WriteReadRoundTrip) {
  const auto dir = testing::temp_dir();
  const auto dets = read_kitti_detections(testing::write_file(dir / "d.txt", kDets), ideal_camera());
  write_kitti_detections(dir / "w.txt", dets, ideal_camera());
  const auto again = read_kitti_detections(dir / "w.txt", ideal_camera());
  ASSERT_EQ(again.size(), dets.size());
  for (std::size_t i = 0; i < dets.size(); ++i) {
    EXPECT_EQ(again[i].frame, dets[i].frame);
    EXPECT_EQ(again[i].cls, dets[i].cls);
    EXPECT_EQ(again[i].score, dets[i].score);
    EXPECT_EQ(again[i].image_box->x1, dets[i].image_box->x1);
    EXPECT_NEAR((again[i].box.center - dets[i].box.center).norm(), 0.0, 1e-12);
    EXPECT_NEAR(angle_diff(again[i].box.yaw, dets[i].box.yaw), 0.0, 1e-12);
    EXPECT_EQ(again[i].box.size, dets[i].box.size);
  }
  Object3D van;
  van.cls = ObjectClass::Van;
  EXPECT_THROW(write_kitti_detections(dir / "v.txt", {van}, ideal_camera()), std::invalid_argument);
}

// Every detection file parses (as many objects as lines); the file's 2D box is the projection
// of its 3D box (data README), so project_box() of the converted box reproduces it.
TEST(KittiDetectionsReal, EveryFileParsesAndTheImageBoxIsTheProjection) {
  LIOTRACK_REQUIRE_KITTI(kitti);
  std::size_t total = 0;
  std::vector<double> err;
  for (const char* cls : {"Car", "Pedestrian", "Cyclist"}) {
    for (const auto& e : fs::directory_iterator(kitti / "detections" / (std::string("pointrcnn_") + cls))) {
      const std::string seq = e.path().stem().string();
      const Camera cam = *to_calibration(read_kitti_calib(kitti / "training" / "calib" / (seq + ".txt"))).camera;
      const auto dets = read_kitti_detections(e.path(), cam);
      std::ifstream in(e.path());
      std::size_t lines = 0;
      for (std::string l; std::getline(in, l);) lines += l.empty() ? 0 : 1;
      EXPECT_EQ(dets.size(), lines) << e.path();
      for (const Object3D& d : dets) {
        EXPECT_EQ(std::string(to_string(d.cls)), cls);
        if (const auto b = project_box(d.box, cam)) {
          err.push_back(std::max({std::abs(b->x1 - d.image_box->x1), std::abs(b->x2 - d.image_box->x2),
                                  std::abs(b->y1 - d.image_box->y1), std::abs(b->y2 - d.image_box->y2)}));
        }
      }
      total += dets.size();
    }
  }
  EXPECT_EQ(total, 28022u + 6648u + 2467u);
  std::sort(err.begin(), err.end());
  ASSERT_GT(err.size(), total / 2);
  const double median = err[err.size() / 2];
  std::cout << "[ measured ] " << total << " detections; max edge difference |projected - file box|: median "
            << median << " px, p90 " << err[err.size() * 9 / 10] << " px\n";
  EXPECT_LT(median, 1.0);
}

}  // namespace
}  // namespace liotrack
