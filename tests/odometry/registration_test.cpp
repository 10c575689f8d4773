// Scan-to-map registration on ray-cast scenes: a known offset is recovered (also with more
// neighbours and thickness weights), a corridor is reported degenerate and does not slide,
// results do not depend on the thread count; the thickness weight of a hand-made plane.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <string>

#include "liotrack/cloud/voxel_downsample.hpp"
#include "liotrack/odometry/registration.hpp"
#include "synthetic.hpp"

namespace liotrack {
namespace {

using testing::cast_sweep;
using testing::LidarModel;
using testing::Scene;

// A map from sweeps at a few poses along x (frozen sensor: no skew), and a sweep at `truth`.
struct MapAndSweep {
  VoxelHashMap map;
  std::vector<Vec3> source;
};

MapAndSweep make_setup(const Scene& scene, const SE3& truth) {
  MapAndSweep s{VoxelHashMap(VoxelHashMapConfig{0.5, 20, 0.0, 100.0}), {}};
  LidarModel lidar;
  for (double x : {-4.0, -2.0, 0.0, 2.0, 4.0}) {
    const SE3 T(SO3::rot_z(0.02 * x), Vec3(x, 0.3, 0.0));
    const PointCloud c = cast_sweep(scene, lidar, 0.0, [&](double) { return T; }, false);
    std::vector<Vec3> w;
    for (const Vec3& p : voxel_downsample(std::span<const Vec3>(c.points), 0.25)) w.push_back(T * p);
    s.map.insert(w);
  }
  lidar.columns = 1200;  // another angular sampling than the map's
  const PointCloud c = cast_sweep(scene, lidar, 0.0, [&](double) { return truth; }, false);
  s.source = voxel_downsample(std::span<const Vec3>(c.points), 1.0);
  return s;
}

TEST(Registration, RecoversAKnownOffset) {
  const Scene scene = testing::street_scene(200.0);
  const SE3 truth(SO3::from_rpy(0.01, -0.015, 0.05), Vec3(1.0, 0.5, 0.1));
  MapAndSweep s = make_setup(scene, truth);
  ASSERT_GT(s.source.size(), 500U);
  // Guess off by 0.4 m and 2 degrees.
  const SE3 guess = truth * SE3(SO3::from_rpy(0.0, 0.01, 0.035), Vec3(0.3, -0.25, 0.1));
  Registration reg;
  const RegistrationResult r = reg.align(s.source, s.map, guess);
  EXPECT_TRUE(r.converged);
  EXPECT_FALSE(r.degenerate());
  EXPECT_GT(r.num_correspondences, s.source.size() / 2);
  const SE3 E = truth.inverse() * r.T_world_lidar;
  // Exact surfaces; the residual error comes from planes fitted across box edges: 1 cm, 0.05 deg.
  EXPECT_LT(E.translation().norm(), 0.01);
  EXPECT_LT(E.so3().log().norm(), 0.05 * std::numbers::pi / 180.0);
  // The information matrix is symmetric positive definite in a well-constrained scene.
  EXPECT_LT((r.information - r.information.transpose()).norm(), 1e-6 * r.information.norm());
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Mat6>(r.information).eigenvalues().minCoeff(), 0.0);
}

TEST(Registration, SameResultWithTwoThreads) {
  const Scene scene = testing::street_scene(200.0);
  const SE3 truth(SO3::rot_z(0.03), Vec3(0.5, 0.2, 0.0));
  MapAndSweep s = make_setup(scene, truth);
  const SE3 guess = truth * SE3(SO3::rot_z(0.01), Vec3(0.2, 0.1, 0.0));
  RegistrationConfig cfg;
  Registration one(cfg);
  cfg.num_threads = 2;
  Registration two(cfg);
  const RegistrationResult a = one.align(s.source, s.map, guess);
  const RegistrationResult b = two.align(s.source, s.map, guess);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.num_correspondences, b.num_correspondences);
  EXPECT_EQ((a.T_world_lidar.matrix() - b.T_world_lidar.matrix()).norm(), 0.0);
}

TEST(Registration, ReportsACorridorAsDegenerate) {
  const Scene scene = testing::corridor_scene();
  const SE3 truth(SO3(), Vec3(0.0, 0.2, 0.0));
  MapAndSweep s = make_setup(scene, truth);
  // Off by 0.5 m along the corridor (unobservable) and 0.15 m across it (observable).
  const SE3 guess(SO3::rot_z(0.01), Vec3(0.5, 0.35, 0.05));
  Registration reg;
  const RegistrationResult r = reg.align(s.source, s.map, guess);
  EXPECT_TRUE(r.degenerate());
  // Across and vertical are recovered.
  EXPECT_NEAR(r.T_world_lidar.translation().y(), 0.2, 0.01);
  EXPECT_NEAR(r.T_world_lidar.translation().z(), 0.0, 0.01);
  EXPECT_LT(r.T_world_lidar.so3().log().norm(), 2e-3);
  // Along the corridor only planes fitted across the wall-floor edges (one ring crossing an
  // edge) see x: its information is a few percent of the across-corridor one (the window's
  // motion prior holds x; see LioOdometry.CorridorDriveIsHeldByTheImu).
  EXPECT_LT(r.information(0, 0), 0.05 * r.information(1, 1));
}

// Up to max_neighbors > num_neighbors within max_neighbor_distance, and the thickness weight
// s^2 / (s^2 + lambda_min): the preset of the KITTI HDL-64 recovers the same offset.
TEST(Registration, RecoversAKnownOffsetWithMoreNeighboursAndThicknessWeights) {
  const Scene scene = testing::street_scene(200.0);
  const SE3 truth(SO3::from_rpy(0.01, -0.015, 0.05), Vec3(1.0, 0.5, 0.1));
  MapAndSweep s = make_setup(scene, truth);
  const SE3 guess = truth * SE3(SO3::from_rpy(0.0, 0.01, 0.035), Vec3(0.3, -0.25, 0.1));
  RegistrationConfig cfg;
  cfg.max_neighbors = 10;
  cfg.plane_thickness = 0.01;
  Registration reg(cfg);
  const RegistrationResult r = reg.align(s.source, s.map, guess, true);
  EXPECT_TRUE(r.converged);
  EXPECT_GT(r.num_correspondences, s.source.size() / 2);
  const SE3 E = truth.inverse() * r.T_world_lidar;
  EXPECT_LT(E.translation().norm(), 0.01);
  EXPECT_LT(E.so3().log().norm(), 0.05 * std::numbers::pi / 180.0);
  for (const PlaneCorrespondence& c : r.correspondences) {
    EXPECT_GT(c.weight, 0.0);
    EXPECT_LE(c.weight, 1.0);
  }
}

// One plane by hand: five places in the plane z = 0, each with a point at z = +e and one at
// z = -e, so the neighbours' centroid is at z = 0 and their variance along the normal is
// exactly e^2. A sweep point at height r above it has the residual r and the weight
// s^2 / (s^2 + e^2) * c^4 / (c^2 + r^2)^2 (thickness times Geman-McClure).
TEST(Registration, ThicknessWeightOfAHandMadePlane) {
  const double e = 0.01;
  const double r = 0.05;
  VoxelHashMap map(VoxelHashMapConfig{2.0, 20, 0.0, 100.0});
  std::vector<Vec3> pts;
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{{0.3, 0.3}, {-0.3, 0.3}, {-0.3, -0.3}, {0.3, -0.3}, {0.0, 0.1}}) {
    pts.emplace_back(x, y, e);
    pts.emplace_back(x, y, -e);
  }
  map.insert(pts);
  const std::vector<Vec3> source = {Vec3(0.0, 0.0, r)};
  for (const double s : {0.0, 0.01, 0.02}) {
    RegistrationConfig cfg;
    cfg.max_neighbors = 10;
    cfg.plane_thickness = s;
    cfg.kernel_scale = 0.1;
    Registration reg(cfg);
    const RegistrationResult res = reg.align(source, map, SE3(), true);  // too few to solve: stays put
    ASSERT_EQ(res.correspondences.size(), 1U) << s;
    const PlaneCorrespondence& c = res.correspondences.front();
    EXPECT_NEAR(std::abs(c.normal.z()), 1.0, 1e-12);
    EXPECT_NEAR(std::abs(c.normal.dot(source[0]) + c.d), r, 1e-12);
    const double c2 = 0.01;
    const double kernel = c2 * c2 / ((c2 + r * r) * (c2 + r * r));  // 0.64
    const double thickness = s > 0.0 ? s * s / (s * s + e * e) : 1.0;  // 1, 0.5, 0.8
    // lambda_min from the closed-form 3x3 eigen-solver (computeDirect): ~1e-8 relative.
    EXPECT_NEAR(c.weight, thickness * kernel, 1e-7) << s;
  }
  // Ten map points in reach: a plane needs num_neighbors of them and takes up to max_neighbors.
  RegistrationConfig need11;
  need11.num_neighbors = 11;
  need11.max_neighbors = 12;
  EXPECT_TRUE(Registration(need11).align(source, map, SE3(), true).correspondences.empty());
  RegistrationConfig five;  // the five nearest (the pair at (0, 0.1), three upper corners) are a plane too
  five.num_neighbors = 5;
  EXPECT_EQ(Registration(five).align(source, map, SE3(), true).correspondences.size(), 1U);
}

TEST(Registration, EmptyInputsAreNotConverged) {
  VoxelHashMap map;
  Registration reg;
  const std::vector<Vec3> none;
  EXPECT_FALSE(reg.align(none, map, SE3()).converged);
  map.insert(std::vector<Vec3>{Vec3(1, 0, 0)});
  const std::vector<Vec3> few = {Vec3(1, 0, 0), Vec3(0, 1, 0)};
  const RegistrationResult r = reg.align(few, map, SE3());
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.num_correspondences, 0U);
}

// The field a rejected configuration names ("" when it is accepted).
std::string rejected_field(const RegistrationConfig& cfg) {
  try {
    Registration r(cfg);
  } catch (const ConfigError& e) {
    return e.field();
  }
  return "";
}

TEST(Registration, ConfigValidation) {
  RegistrationConfig cfg;
  EXPECT_EQ(rejected_field(cfg), "");
  cfg.num_neighbors = 2;
  EXPECT_EQ(rejected_field(cfg), "num_neighbors");
  RegistrationConfig few_max;
  few_max.max_neighbors = 4;  // below num_neighbors (5)
  EXPECT_EQ(rejected_field(few_max), "max_neighbors");
  few_max.max_neighbors = 5;
  EXPECT_EQ(rejected_field(few_max), "");
  RegistrationConfig negative;
  negative.plane_thickness = -0.01;
  EXPECT_EQ(rejected_field(negative), "plane_thickness");
}

}  // namespace
}  // namespace liotrack
