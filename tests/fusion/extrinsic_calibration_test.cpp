#include "liotrack/fusion/extrinsic_calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "fusion/fusion_testing.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {


struct Correspondences {
  std::vector<Vec3> X;
  std::vector<Vec2> u;
};

// Board corners at 4-25 m in front of the KITTI camera, spread over the image and in depth,
// projected with the true extrinsic plus Gaussian pixel noise.
Correspondences simulate(const Camera& cam, int n, double sigma_px) {
  std::uniform_real_distribution<double> uu(50.0, cam.width - 50.0);
  std::uniform_real_distribution<double> vv(40.0, cam.height - 40.0);
  std::uniform_real_distribution<double> depth(4.0, 25.0);
  std::normal_distribution<double> noise(0.0, sigma_px);
  const Mat3 M = cam.P.leftCols<3>();
  const Vec3 c = cam.optical_center();
  Correspondences out;
  const SE3 T_lidar_cam = cam.T_cam_lidar.inverse();
  while (static_cast<int>(out.X.size()) < n) {
    const Vec3 ray = M.inverse() * Vec3(uu(testing::rng()), vv(testing::rng()), 1.0);
    const Vec3 p_cam = c + ray / ray.z() * depth(testing::rng());
    const auto px = cam.project(p_cam);
    if (!px) continue;
    out.X.push_back(T_lidar_cam * p_cam);
    out.u.emplace_back(px->x() + noise(testing::rng()), px->y() + noise(testing::rng()));
  }
  return out;
}

double rotation_error_deg(const SE3& a, const SE3& b) { return a.so3().minus(b.so3()).norm() / kDeg; }

TEST(ExtrinsicCalibration, ExactCorrespondencesGiveTheExtrinsic) {
  const Camera cam = testing::kitti_camera();
  const Correspondences c = simulate(cam, 12, 0.0);
  const SE3 dlt = dlt_extrinsic(c.X, c.u, cam.P);
  EXPECT_LT(rotation_error_deg(dlt, cam.T_cam_lidar), 1e-6);
  EXPECT_LT((dlt.translation() - cam.T_cam_lidar.translation()).norm(), 1e-6);
  const auto r = calibrate_extrinsic(c.X, c.u, cam.P);
  EXPECT_LT(r.rms_px, 1e-6);
  EXPECT_EQ(r.residuals.size(), c.X.size());
}

TEST(ExtrinsicCalibration, PixelNoiseOfOnePixelOver40Points) {
  // 40 correspondences, sigma 1 px (the upper end of 0.5-1 px). Bounds: rotation within
  // 0.1 deg, translation within 5 cm, in each of 20 trials; the final RMS residual close to
  // sigma * sqrt((2n - 6) / n) per axis pair, i.e. ~1.37 px for a 2D residual norm.
  const Camera cam = testing::kitti_camera();
  double worst_rot = 0.0;
  double worst_trans = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const Correspondences c = simulate(cam, 40, 1.0);
    const auto r = calibrate_extrinsic(c.X, c.u, cam.P);
    EXPECT_TRUE(r.converged);
    worst_rot = std::max(worst_rot, rotation_error_deg(r.T_cam_lidar, cam.T_cam_lidar));
    worst_trans = std::max(worst_trans, (r.T_cam_lidar.translation() - cam.T_cam_lidar.translation()).norm());
    EXPECT_NEAR(r.rms_px, std::sqrt(2.0 * (80.0 - 6.0) / 80.0), 0.45);  // ~4 sigma of the RMS
    EXPECT_LE(r.rms_px, r.initial_rms_px + 1e-9);  // refinement never worsens the DLT
  }
  EXPECT_LT(worst_rot, 0.1);
  EXPECT_LT(worst_trans, 0.05);
  RecordProperty("worst_rotation_error_deg", std::to_string(worst_rot));
  RecordProperty("worst_translation_error_m", std::to_string(worst_trans));
}

TEST(ExtrinsicCalibration, HalfPixelNoiseAndAnOutlierWithHuber) {
  const Camera cam = testing::kitti_camera();
  Correspondences c = simulate(cam, 40, 0.5);
  c.u[7] += Vec2(40.0, -25.0);  // one mismatched corner
  ExtrinsicCalibrationConfig cfg;
  cfg.huber_px = 2.0;
  const auto r = calibrate_extrinsic(c.X, c.u, cam.P, cfg);
  EXPECT_LT(rotation_error_deg(r.T_cam_lidar, cam.T_cam_lidar), 0.1);
  EXPECT_LT((r.T_cam_lidar.translation() - cam.T_cam_lidar.translation()).norm(), 0.05);
  // The outlier stands out in the reported residuals.
  EXPECT_GT(r.residuals[7].norm(), 40.0);
  EXPECT_NEAR(r.max_px, r.residuals[7].norm(), 1e-9);
}

TEST(ExtrinsicCalibration, BadInputs) {
  const Camera cam = testing::kitti_camera();
  const Correspondences c = simulate(cam, 10, 0.5);
  std::vector<Vec3> X5(c.X.begin(), c.X.begin() + 5);
  std::vector<Vec2> u5(c.u.begin(), c.u.begin() + 5);
  EXPECT_THROW((void)calibrate_extrinsic(X5, u5, cam.P), std::invalid_argument);  // < 6
  std::vector<Vec2> u9(c.u.begin(), c.u.begin() + 9);
  EXPECT_THROW((void)calibrate_extrinsic(c.X, u9, cam.P), std::invalid_argument);  // sizes
  Correspondences nan = c;
  nan.X[3].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)calibrate_extrinsic(nan.X, nan.u, cam.P), std::invalid_argument);
  // All points on one plane (one board pose): the DLT is degenerate.
  Correspondences planar;
  for (int i = 0; i < 12; ++i) {
    const Vec3 p_cam(-2.0 + 0.4 * i, 0.3 * (i % 4) - 0.5, 10.0);
    planar.X.push_back(cam.T_cam_lidar.inverse() * p_cam);
    planar.u.push_back(*cam.project(p_cam));
  }
  EXPECT_THROW((void)dlt_extrinsic(planar.X, planar.u, cam.P), std::invalid_argument);
  // The LiDAR points mirrored through the sensor (the opposite side of the car) with the same
  // pixels: no pose puts them all in front of the camera. It used to return a pose with NaN
  // residuals and "converged".
  // (Intrinsics only, as `calib lidar-camera --intrinsics` builds P.)
  Mat34 K0 = Mat34::Zero();
  K0.leftCols<3>() = cam.P.leftCols<3>();
  Correspondences mirrored;
  for (const Vec3& X : simulate(cam, 40, 0.0).X) {
    const Vec3 uvw = K0.leftCols<3>() * (cam.T_cam_lidar * X);
    mirrored.X.push_back(-X);
    mirrored.u.emplace_back(uvw.x() / uvw.z(), uvw.y() / uvw.z());
  }
  try {
    (void)calibrate_extrinsic(mirrored.X, mirrored.u, K0);
    ADD_FAILURE() << "no error for points behind the camera";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("behind the camera"), std::string::npos) << e.what();
  }
}

TEST(ExtrinsicCalibration, CheckedExtrinsicRejectsNonRotations) {
  const Mat4 good = testing::kitti_camera().T_cam_lidar.matrix();
  EXPECT_TRUE(checked_extrinsic(good).matrix().isApprox(good, 1e-9));
  Mat4 scaled = good;
  scaled.topLeftCorner<3, 3>() *= 1.1;
  EXPECT_THROW((void)checked_extrinsic(scaled, "Tr_velo_to_cam"), std::invalid_argument);
  Mat4 reflection = good;
  reflection.col(0) = -reflection.col(0);
  reflection(3, 0) = 0.0;
  try {
    (void)checked_extrinsic(reflection, "Tr_velo_to_cam");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Tr_velo_to_cam"), std::string::npos);
  }
  Mat4 bad_row = good;
  bad_row(3, 1) = 0.5;
  EXPECT_THROW((void)checked_extrinsic(bad_row), std::invalid_argument);
  Mat4 nan = good;
  nan(0, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)checked_extrinsic(nan), std::invalid_argument);
}

}  // namespace
}  // namespace liotrack
