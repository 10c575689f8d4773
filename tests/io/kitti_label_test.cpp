// KITTI label_02 files: parsing, bad input, the camera-rect <-> LiDAR conversion (by hand with
// an ideal calibration and there-and-back on every shared label), and the file round trip.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <numbers>

#include "liotrack/core/errors.hpp"
#include "liotrack/io/kitti_calib.hpp"
#include "liotrack/io/kitti_label.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

namespace fs = std::filesystem;

const char* kLabels =
    "0 -1 DontCare -1 -1 -10.000000 219.310000 188.490000 245.500000 218.560000 -1000.000000 -1000.000000 "
    "-1000.000000 -10.000000 -1.000000 -1.000000 -1.000000\n"
    "0 0 Van 0 0 -1.793451 296.744956 161.752147 455.226042 292.372804 2.000000 1.823255 4.433886 -4.552284 "
    "1.858523 13.410495 -2.115488\n"
    "\n"
    "3 7 Person_sitting 1 2 0.5 1 2 3 4 1.2 0.6 0.8 1 1.7 8 0.25 0.93\n"
    "4 8 Person 0 1 0.5 1 2 3 4 1.2 0.6 0.8 1 1.7 8 0.25\n"
    "5 2 Car 0 0 -10 10 20 30 40 -1 -1 -1 -1000 -1000 -1000 -10 0.7\n";  // a 2D-only tracker's line

// Ideal calibration: rectified camera x = -LiDAR y, y = -LiDAR z, z = LiDAR x.
Camera label_ideal_camera() {
  Camera c;
  c.P << 700, 0, 600, 0, 0, 700, 180, 0, 0, 0, 1, 0;
  Mat3 R;
  R << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  c.T_cam_lidar = SE3(SO3::from_matrix(R), Vec3::Zero());
  return c;
}

TEST(KittiLabel, ParsesEveryColumn) {
  const auto labels = read_kitti_labels(testing::write_file(testing::temp_dir() / "l.txt", kLabels));
  ASSERT_EQ(labels.size(), 5u);
  EXPECT_EQ(labels[0].type, ObjectClass::DontCare);
  EXPECT_EQ(labels[0].track_id, -1);
  EXPECT_EQ(labels[0].bbox.x2, 245.5);
  const KittiLabel& v = labels[1];
  EXPECT_EQ(v.type, ObjectClass::Van);
  EXPECT_EQ(v.track_id, 0);
  EXPECT_EQ(v.alpha, -1.793451);
  EXPECT_EQ(v.h, 2.0);
  EXPECT_EQ(v.w, 1.823255);
  EXPECT_EQ(v.l, 4.433886);
  EXPECT_EQ(v.location, Vec3(-4.552284, 1.858523, 13.410495));
  EXPECT_EQ(v.rotation_y, -2.115488);
  EXPECT_FALSE(v.score);
  const KittiLabel& p = labels[2];
  EXPECT_EQ(p.frame, 3);
  EXPECT_EQ(p.type, ObjectClass::PersonSitting);
  EXPECT_EQ(p.truncated, 1.0);
  EXPECT_EQ(p.occluded, 2);
  ASSERT_TRUE(p.score);
  EXPECT_EQ(*p.score, 0.93);
  // KITTI tracking's own spelling of a sitting person.
  EXPECT_EQ(labels[3].type, ObjectClass::Person);
  EXPECT_FALSE(labels[3].score);
}

void expect_label_error(const std::string& line, const std::string& what) {
  const auto f = testing::write_file(testing::temp_dir() / "bad.txt", std::string(kLabels) + line + "\n");
  try {
    (void)read_kitti_labels(f);
    FAIL() << "no error for " << line;
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 7u) << e.what();
    EXPECT_NE(e.reason().find(what), std::string::npos) << e.what();
  }
}

TEST(KittiLabel, BadLinesNameLineAndField) {
  expect_label_error("4 1 Car 0 0 0 1 2 3 4 1 1 1 1 1 1", "expected 17 or 18 columns");
  expect_label_error("4 1 Car 0 0 0 1 2 3 4 1 1 1 1 1 1 0.1 0.2 0.3", "found 19");
  expect_label_error("4 1 Bus 0 0 0 1 2 3 4 1 1 1 1 1 1 0.1", "unknown object type 'Bus'");
  expect_label_error("4 1 Car 0 0 0 1 2 3 4 1 1 1 1 nan 1 0.1", "field 'y'");
  expect_label_error("4 1 Car 0 0 0 1 2 3 4 1 1 x 1 1 1 0.1", "field 'l': 'x' is not a number");
  expect_label_error("4 1.5 Car 0 0 0 1 2 3 4 1 1 1 1 1 1 0.1", "field 'track_id'");
  expect_label_error("-4 1 Car 0 0 0 1 2 3 4 1 1 1 1 1 1 0.1", "negative frame");
  // A corrupt index would make every per-frame consumer allocate gigabytes.
  expect_label_error("2000000000 1 Car 0 0 0 1 2 3 4 1 1 1 1 1 1 0.1", "beyond the largest frame index 1000000");
  expect_label_error("4 1 Car 0 0 0 1 2 3 4 -1.5 1 1 1 1 1 0.1", "field 'h': '-1.5' is a negative size");
  expect_label_error("4 1 Car 0 0 0 1 2 3 4 1 1 -1 1 1 1 0.1", "field 'l': '-1' is a negative size");
  EXPECT_THROW((void)read_kitti_labels(testing::temp_dir() / "none.txt"), InputError);
}

TEST(KittiLabel, ConversionByHandWithAnIdealCalibration) {
  // Bottom centre (1, 1.5, 10) with h = 1.5: geometric centre (1, 0.75, 10) in camera-rect, i.e.
  // LiDAR (10, -1, -0.75). rotation_y = 0 heads along camera x = LiDAR -y: yaw = -pi/2;
  // rotation_y = pi/2 heads along camera -z = LiDAR -x: yaw = pi. Both are -rotation_y - pi/2.
  const Camera cam = label_ideal_camera();
  KittiLabel L;
  L.type = ObjectClass::Car;
  L.h = 1.5;
  L.w = 1.6;
  L.l = 4.0;
  L.location = {1, 1.5, 10};
  L.rotation_y = 0.0;
  Object3D o = kitti_label_to_object(L, cam);
  EXPECT_NEAR((o.box.center - Vec3(10, -1, -0.75)).norm(), 0.0, 1e-12);
  EXPECT_EQ(o.box.size, Vec3(4.0, 1.6, 1.5));
  EXPECT_NEAR(o.box.yaw, -kPi / 2, 1e-12);
  L.rotation_y = kPi / 2;
  o = kitti_label_to_object(L, cam);
  EXPECT_NEAR(std::abs(angle_diff(o.box.yaw, kPi)), 0.0, 1e-12);
  // Back: alpha = rotation_y - atan2(x, z) = pi/2 - atan2(1, 10).
  const KittiLabel back = object_to_kitti_label(o, cam);
  EXPECT_NEAR(back.rotation_y, kPi / 2, 1e-12);
  EXPECT_NEAR(back.alpha, kPi / 2 - std::atan2(1.0, 10.0), 1e-12);
  EXPECT_NEAR((back.location - L.location).norm(), 0.0, 1e-12);
  // The image box spans the projected corners: the box covers camera x in [0.2, 1.8], y in
  // [0, 1.5] and depth z in [8, 12] (length along the depth). u = 600 + 700 x / z is smallest at
  // (x, z) = (0.2, 12) and largest at (1.8, 8); v = 180 + 700 y / z spans [180, 180 + 700 1.5 / 8].
  EXPECT_NEAR(back.bbox.x1, 600 + 700 * 0.2 / 12, 1e-9);
  EXPECT_NEAR(back.bbox.x2, 600 + 700 * 1.8 / 8, 1e-9);
  EXPECT_NEAR(back.bbox.y1, 180.0, 1e-9);
  EXPECT_NEAR(back.bbox.y2, 180 + 700 * 1.5 / 8, 1e-9);
}

TEST(KittiLabel, BehindTheCameraHasNoImageBox) {
  Object3D o;
  o.cls = ObjectClass::Car;
  o.box.center = {-10, 0, 0};
  o.box.size = {4, 1.8, 1.5};
  const KittiLabel L = object_to_kitti_label(o, label_ideal_camera());
  EXPECT_EQ(L.bbox.x1, -1.0);
  EXPECT_EQ(L.bbox.y2, -1.0);
}

TEST(KittiLabel, DontCareKeepsItsImageBoxAndPlaceholders) {
  const auto labels = read_kitti_labels(testing::write_file(testing::temp_dir() / "l.txt", kLabels));
  const Object3D o = kitti_label_to_object(labels[0], label_ideal_camera());
  EXPECT_EQ(o.cls, ObjectClass::DontCare);
  ASSERT_TRUE(o.image_box);
  EXPECT_EQ(o.image_box->x1, 219.31);
  EXPECT_EQ(o.box.size, Vec3::Zero());
  const KittiLabel back = object_to_kitti_label(o, label_ideal_camera());
  EXPECT_EQ(back.h, -1000.0);
  EXPECT_EQ(back.location, Vec3(-10, -1, -1));
  EXPECT_EQ(back.rotation_y, -1.0);
  EXPECT_EQ(back.alpha, -10.0);
  EXPECT_EQ(back.truncated, -1.0);
  EXPECT_EQ(back.occluded, -1);
  EXPECT_EQ(back.bbox.y2, 218.56);
}

TEST(KittiLabel, FileRoundTripIsExact) {
  const auto dir = testing::temp_dir();
  const auto labels = read_kitti_labels(testing::write_file(dir / "l.txt", kLabels));
  write_kitti_labels(dir / "w.txt", labels);
  const auto again = read_kitti_labels(dir / "w.txt");
  ASSERT_EQ(again.size(), labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    EXPECT_EQ(again[i].frame, labels[i].frame);
    EXPECT_EQ(again[i].track_id, labels[i].track_id);
    EXPECT_EQ(again[i].type, labels[i].type);
    EXPECT_EQ(again[i].alpha, labels[i].alpha);
    EXPECT_EQ(again[i].bbox.x1, labels[i].bbox.x1);
    EXPECT_EQ(again[i].bbox.y2, labels[i].bbox.y2);
    EXPECT_EQ(again[i].location, labels[i].location);
    EXPECT_EQ(again[i].rotation_y, labels[i].rotation_y);
    EXPECT_EQ(again[i].score, labels[i].score);
  }
}

// Every line of the ten shared label files parses; label -> object -> label reproduces
// h w l x y z rotation_y to 1e-6 with the sequence's own calibration; writing and reading a
// file gives the same labels.
TEST(KittiLabelReal, EveryLabelConvertsThereAndBack) {
  LIOTRACK_REQUIRE_KITTI(kitti);
  std::size_t files = 0;
  std::size_t lines = 0;
  double worst = 0.0;
  double worst_yaw_vs_devkit = 0.0;
  for (const auto& e : fs::directory_iterator(kitti / "training" / "label_02")) {
    const std::string seq = e.path().stem().string();
    const Camera cam = *to_calibration(read_kitti_calib(kitti / "training" / "calib" / (seq + ".txt"))).camera;
    const auto labels = read_kitti_labels(e.path());
    const auto text = [&] {
      std::ifstream in(e.path());
      std::size_t n = 0;
      for (std::string l; std::getline(in, l);) n += l.find_first_not_of(" \t\r") != std::string::npos ? 1 : 0;
      return n;
    }();
    EXPECT_EQ(labels.size(), text) << e.path();
    for (const KittiLabel& L : labels) {
      const Object3D o = kitti_label_to_object(L, cam);
      const KittiLabel b = object_to_kitti_label(o, cam);
      const double d = std::max({std::abs(b.h - L.h), std::abs(b.w - L.w), std::abs(b.l - L.l),
                                 (b.location - L.location).cwiseAbs().maxCoeff(),
                                 std::abs(angle_diff(b.rotation_y, L.rotation_y))});
      worst = std::max(worst, d);
      EXPECT_LT(d, 1e-6) << e.path() << " frame " << L.frame << " id " << L.track_id;
      if (L.type != ObjectClass::DontCare) {
        worst_yaw_vs_devkit =
            std::max(worst_yaw_vs_devkit, std::abs(angle_diff(o.box.yaw, -L.rotation_y - kPi / 2)));
      }
    }
    const auto out = testing::temp_dir() / "rt.txt";
    write_kitti_labels(out, labels);
    const auto again = read_kitti_labels(out);
    ASSERT_EQ(again.size(), labels.size());
    for (std::size_t i = 0; i < labels.size(); ++i) {
      ASSERT_EQ(again[i].location, labels[i].location);
      ASSERT_EQ(again[i].rotation_y, labels[i].rotation_y);
      ASSERT_EQ(again[i].bbox.x1, labels[i].bbox.x1);
    }
    ++files;
    lines += labels.size();
  }
  EXPECT_EQ(files, 10u);
  EXPECT_EQ(lines, 31985u);  // wc -l of the ten files
  // yaw = -rotation_y - pi/2 holds up to the calibration rotation about the vertical (measured
  // 0.0016 rad at most).
  EXPECT_LT(worst_yaw_vs_devkit, 0.005);
  std::cout << "[ measured ] " << lines << " labels, worst round-trip error " << worst
            << ", max |yaw - (-rotation_y - pi/2)| = " << worst_yaw_vs_devkit << " rad\n";
}

}  // namespace
}  // namespace liotrack
