// `liotrack calib lidar-camera` end to end: correspondences simulated with a known extrinsic
// and 0.5 px pixel noise give that extrinsic back (printed as Tr_velo_to_cam), one residual row
// per point and an RMS near the noise; a malformed CSV line is one error naming file, line
// and field.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include "cli_testing.hpp"
#include "liotrack/geometry/se3.hpp"
#include "testing/testing.hpp"

namespace liotrack::cli {
namespace {

namespace fs = std::filesystem;


// A KITTI-like mount: camera z along LiDAR x, camera x along -LiDAR y, camera y along
// -LiDAR z, turned by a few tenths of a degree and offset by decimetres.
SE3 true_extrinsic() {
  Mat3 axes;
  axes << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  return SE3(SO3::from_rpy(0.4 * kDeg, -0.7 * kDeg, 0.3 * kDeg) * SO3::from_matrix(axes), Vec3(0.05, -0.08, -0.27));
}

// 40 points at 4-25 m over a 1242 x 375 image (fx = fy = 720, cx 620, cy 187), pixel noise sigma.
std::string correspondences_csv(double sigma) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(40.0, 1200.0), v(20.0, 355.0), depth(4.0, 25.0);
  std::normal_distribution<double> noise(0.0, sigma);
  const SE3 T_lidar_cam = true_extrinsic().inverse();
  std::ostringstream s;
  s << "x,y,z,u,v\n";
  s.precision(10);
  for (int i = 0; i < 40; ++i) {
    const double uu = u(rng), vv = v(rng), d = depth(rng);
    const Vec3 p_cam((uu - 620.0) / 720.0 * d, (vv - 187.0) / 720.0 * d, d);
    const Vec3 X = T_lidar_cam * p_cam;
    s << X.x() << "," << X.y() << "," << X.z() << "," << uu + noise(rng) << "," << vv + noise(rng) << "\n";
  }
  return s.str();
}

TEST(FuseCalib, SimulatedCorrespondencesGiveTheExtrinsicBack) {
  const fs::path dir = testing::temp_dir();
  const fs::path csv = testing::write_file(dir / "corr.csv", correspondences_csv(0.5));
  const ExeResult r = run_exe("calib lidar-camera --correspondences " + csv.string() + " --intrinsics 720 720 620 187", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto at = r.out.find("Tr_velo_to_cam:");
  ASSERT_NE(at, std::string::npos) << r.out;
  std::istringstream s(r.out.substr(at + 15));
  Mat4 T = Mat4::Identity();
  for (int i = 0; i < 12; ++i) s >> T(i / 4, i % 4);
  ASSERT_TRUE(s) << r.out;
  const SE3 est(SO3::from_matrix(T.topLeftCorner<3, 3>()), T.topRightCorner<3, 1>());
  const SE3 truth = true_extrinsic();
  // The library's bounds at 1 px noise over 40 points (extrinsic_calibration_test): 0.1 deg, 5 cm.
  EXPECT_LT(est.so3().minus(truth.so3()).norm() / kDeg, 0.1);
  EXPECT_LT((est.translation() - truth.translation()).norm(), 0.05);
  // One residual row per point; the RMS of the 2D residual norms near sigma * sqrt(2 (2n - 6) / (2n))
  // = 0.68 px (about 3 standard errors either side).
  EXPECT_NE(r.out.find("\n     40 "), std::string::npos) << r.out;
  const auto rms_at = r.out.find("RMS ");
  ASSERT_NE(rms_at, std::string::npos);
  const double rms = std::stod(r.out.substr(rms_at + 4));
  EXPECT_GT(rms, 0.5);
  EXPECT_LT(rms, 0.85);
}

TEST(FuseCalib, MalformedLineIsOneErrorNamingFileLineAndField) {
  const fs::path dir = testing::temp_dir();
  std::string text = correspondences_csv(0.0);
  // Line 3 (the second data line): its u becomes "abc".
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  auto& l3 = lines[2];
  std::size_t comma = 0;
  for (int k = 0; k < 3; ++k) comma = l3.find(',', comma) + 1;
  l3 = l3.substr(0, comma) + "abc" + l3.substr(l3.find(',', comma));
  text.clear();
  for (const auto& l : lines) text += l + "\n";
  const fs::path csv = testing::write_file(dir / "corr.csv", text);
  const ExeResult r = run_exe("calib lidar-camera --correspondences " + csv.string() + " --intrinsics 720 720 620 187", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("corr.csv:3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'u'"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace liotrack::cli
