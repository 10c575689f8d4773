// KITTI calibration files: both key spellings, bad input, round trip, and the Calibration
// built from them, checked by projecting a point by hand.

#include <gtest/gtest.h>

#include "liotrack/core/errors.hpp"
#include "liotrack/io/kitti_calib.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

namespace fs = std::filesystem;

const char* kTrackingSpelling =
    "P0: 700 0 600 0 0 700 170 0 0 0 1 0\n"
    "P1: 700 0 600 -380 0 700 170 0 0 0 1 0\n"
    "P2: 700 0 600 45 0 700 170 0.2 0 0 1 0.003\n"
    "P3: 700 0 600 -340 0 700 170 2.2 0 0 1 0.003\n"
    "R_rect: 1 0 0 0 1 0 0 0 1\n"
    "Tr_velo_cam: 0 -1 0 0.1 0 0 -1 -0.2 1 0 0 -0.3\n"
    "Tr_imu_velo: 1 0 0 -0.8 0 1 0 0.3 0 0 1 -0.8\n";

TEST(KittiCalib, ReadsTheTrackingSpelling) {
  const auto f = testing::write_file(testing::temp_dir() / "c.txt", kTrackingSpelling);
  const KittiCalib c = read_kitti_calib(f);
  EXPECT_EQ(c.P2(0, 3), 45.0);
  EXPECT_EQ(c.P2(1, 3), 0.2);
  EXPECT_EQ(c.P2(2, 3), 0.003);
  EXPECT_EQ(c.P1(0, 3), -380.0);
  EXPECT_EQ(c.R0_rect, Mat3::Identity());
  EXPECT_EQ(c.Tr_velo_to_cam(0, 1), -1.0);
  EXPECT_EQ(c.Tr_velo_to_cam(2, 3), -0.3);
  EXPECT_EQ(c.Tr_imu_to_velo(1, 3), 0.3);
}

TEST(KittiCalib, BothSpellingsGiveTheSameCalibration) {
  std::string object = kTrackingSpelling;
  object.replace(object.find("R_rect"), 6, "R0_rect");
  object.replace(object.find("Tr_velo_cam"), 11, "Tr_velo_to_cam");
  object.replace(object.find("Tr_imu_velo"), 11, "Tr_imu_to_velo");
  const auto dir = testing::temp_dir();
  const KittiCalib a = read_kitti_calib(testing::write_file(dir / "a.txt", kTrackingSpelling));
  const KittiCalib b = read_kitti_calib(testing::write_file(dir / "b.txt", object));
  EXPECT_EQ(a.Tr_velo_to_cam, b.Tr_velo_to_cam);
  EXPECT_EQ(a.Tr_imu_to_velo, b.Tr_imu_to_velo);
  EXPECT_EQ(a.R0_rect, b.R0_rect);
}

TEST(KittiCalib, ProjectionThroughTheCalibrationByHand) {
  const KittiCalib k = read_kitti_calib(testing::write_file(testing::temp_dir() / "c.txt", kTrackingSpelling));
  const Calibration c = to_calibration(k);
  ASSERT_TRUE(c.camera);
  EXPECT_EQ(c.camera->width, 1242);
  EXPECT_EQ(c.camera->height, 375);
  // LiDAR point (10, 2, 1): camera = Tr * p = (-2 + 0.1, -1 - 0.2, 10 - 0.3) = (-1.9, -1.2, 9.7);
  // P2: u = (700 * -1.9 + 600 * 9.7 + 45) / (9.7 + 0.003) = 4535 / 9.703 = 467.3812...,
  //     v = (700 * -1.2 + 170 * 9.7 + 0.2) / 9.703 = 809.2 / 9.703 = 83.3969...
  const Vec3 p_cam = c.camera->T_cam_lidar * Vec3(10, 2, 1);
  EXPECT_NEAR((p_cam - Vec3(-1.9, -1.2, 9.7)).norm(), 0.0, 1e-12);
  const auto uv = c.camera->project(p_cam);
  ASSERT_TRUE(uv);
  EXPECT_NEAR(uv->x(), 4535.0 / 9.703, 1e-9);
  EXPECT_NEAR(uv->y(), 809.2 / 9.703, 1e-9);
  // IMU origin in the LiDAR frame is the translation of Tr_imu_to_velo.
  EXPECT_NEAR((c.T_lidar_imu * Vec3::Zero() - Vec3(-0.8, 0.3, -0.8)).norm(), 0.0, 1e-12);
}

void expect_error(const std::string& text, const std::string& what, std::size_t line) {
  const auto f = testing::write_file(testing::temp_dir() / "bad.txt", text);
  try {
    (void)read_kitti_calib(f);
    FAIL() << "no error for: " << what;
  } catch (const InputError& e) {
    EXPECT_NE(e.reason().find(what), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.path(), f.string());
  }
}

TEST(KittiCalib, BadInput) {
  std::string no_imu = kTrackingSpelling;
  no_imu.erase(no_imu.find("Tr_imu_velo"));
  expect_error(no_imu, "missing key 'Tr_imu_to_velo'", 0);
  std::string short_p2 = kTrackingSpelling;
  short_p2.replace(short_p2.find("0 0 1 0.003\nP3"), 11, "0 0 1\nP3");
  expect_error(short_p2, "expected 12 values, found 11", 3);
  std::string nan = kTrackingSpelling;
  nan.replace(nan.find("R_rect: 1"), 9, "R_rect: nan");
  expect_error(nan, "'nan' is not finite", 5);
  std::string word = kTrackingSpelling;
  word.replace(word.find("P1: 700"), 7, "P1: 7x0");
  expect_error(word, "field 'P1[0]': '7x0' is not a number", 2);
  expect_error(std::string(kTrackingSpelling) + "R0_rect: 1 0 0 0 1 0 0 0 1\n", "given twice", 8);
  // Rotations that are not rotations: zeroed, scaled, mirrored.
  const auto replaced = [](const std::string& from, const std::string& to) {
    std::string s = kTrackingSpelling;
    return s.replace(s.find(from), from.size(), to);
  };
  expect_error(replaced("Tr_imu_velo: 1 0 0 -0.8 0 1 0 0.3 0 0 1", "Tr_imu_velo: 0 0 0 -0.8 0 0 0 0.3 0 0 0"),
               "key 'Tr_imu_velo': its 3x3 rotation is not a rotation (max |R R^T - I| = 1", 7);
  expect_error(replaced("R_rect: 1 0", "R_rect: 1.01 0"),
               "key 'R_rect': its 3x3 rotation is not a rotation (max |R R^T - I| = 0.0201", 5);
  expect_error(replaced("Tr_velo_cam: 0 -1 0", "Tr_velo_cam: 0 1 0"), "det = -1", 6);
  EXPECT_THROW((void)read_kitti_calib(testing::temp_dir() / "missing.txt"), InputError);
}

TEST(KittiCalib, WriteReadRoundTripIsExact) {
  KittiCalib c;
  std::uniform_real_distribution<double> u(-1000.0, 1000.0);
  for (Mat34* m : {&c.P0, &c.P1, &c.P2, &c.P3, &c.Tr_velo_to_cam, &c.Tr_imu_to_velo}) {
    for (int i = 0; i < 12; ++i) (*m)(i / 4, i % 4) = u(testing::rng()) / 7.0;
  }
  // The two extrinsics hold rotations (the reader checks them), here random ones.
  c.Tr_velo_to_cam.leftCols<3>() = SO3::exp(Vec3(u(testing::rng()), u(testing::rng()), u(testing::rng())) / 700.0).matrix();
  c.Tr_imu_to_velo.leftCols<3>() = SO3::exp(Vec3(u(testing::rng()), u(testing::rng()), u(testing::rng())) / 700.0).matrix();
  c.R0_rect = SO3::exp(Vec3(0.01, -0.02, 0.003)).matrix();
  const auto f = testing::temp_dir() / "w.txt";
  write_kitti_calib(f, c);
  const KittiCalib r = read_kitti_calib(f);
  EXPECT_EQ(r.P0, c.P0);
  EXPECT_EQ(r.P3, c.P3);
  EXPECT_EQ(r.R0_rect, c.R0_rect);
  EXPECT_EQ(r.Tr_velo_to_cam, c.Tr_velo_to_cam);
  EXPECT_EQ(r.Tr_imu_to_velo, c.Tr_imu_to_velo);
}

TEST(KittiCalibReal, EveryCalibrationFileParses) {
  LIOTRACK_REQUIRE_KITTI(kitti);
  int n = 0;
  for (const auto& e : fs::directory_iterator(kitti / "training" / "calib")) {
    const KittiCalib k = read_kitti_calib(e.path());
    const Calibration c = to_calibration(k);
    // R0_rect * Tr_velo_to_cam as a rigid transform equals the matrix product to 1e-6 (the
    // files' rounding of a rotation).
    Mat4 T = Mat4::Identity();
    T.topRows<3>() = k.Tr_velo_to_cam;
    Mat4 R = Mat4::Identity();
    R.topLeftCorner<3, 3>() = k.R0_rect;
    EXPECT_LT((c.camera->T_cam_lidar.matrix() - R * T).cwiseAbs().maxCoeff(), 1e-6) << e.path();
    // The LiDAR x axis (forward) is the camera z axis (forward) to within a degree.
    EXPECT_GT((c.camera->T_cam_lidar.so3() * Vec3::UnitX()).z(), std::cos(1.0 * M_PI / 180)) << e.path();
    ++n;
  }
  EXPECT_EQ(n, 10);
}

}  // namespace
}  // namespace liotrack
