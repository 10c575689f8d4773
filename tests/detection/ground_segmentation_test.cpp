#include "liotrack/detection/ground_segmentation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "detection/synthetic_scene.hpp"
#include "liotrack/detection/detection_eval.hpp"
#include "liotrack/sim/simulator.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

using testing::SceneBox;
using testing::SyntheticScene;

// Ground precision and recall of a segmentation over the whole sweep (labels from the caster).
GroundCounts counts(const GroundSegmentation& g, const PointCloud& cloud) {
  return evaluate_ground(g.ground, cloud, 1e9, false);
}

// Largest height above the local ground of the points of one box (label k + 1).
double top_height(const GroundSegmentation& g, const PointCloud& cloud, std::int32_t label) {
  double top = -1e9;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (cloud.label[i] == label && std::isfinite(g.height[i])) top = std::max(top, static_cast<double>(g.height[i]));
  }
  return top;
}

// Points of one label that are ground and at least `above` over the true ground (misses).
std::size_t ground_points_above(const GroundSegmentation& g, const PointCloud& cloud, std::int32_t label,
                                const std::function<double(double, double)>& truth, double above) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Vec3& p = cloud.points[i];
    if (cloud.label[i] == label && g.ground[i] && p.z() - truth(p.x(), p.y()) >= above) ++n;
  }
  return n;
}

TEST(GroundSegmentationConfig, ValidateNamesTheField) {
  GroundSegmentationConfig c;
  EXPECT_NO_THROW(c.validate());
  auto field_of = [](GroundSegmentationConfig bad) {
    try {
      bad.validate();
    } catch (const ConfigError& e) {
      return e.field();
    }
    return std::string("none");
  };
  GroundSegmentationConfig b = c;
  b.zone_rings = {2, 4, 4};
  EXPECT_EQ(field_of(b), "zone_rings");
  b = c;
  b.zone_sectors = {16, 32.5, 54, 32};
  EXPECT_EQ(field_of(b), "zone_sectors");
  b = c;
  b.zone_edges = {2.0, 12.0, 11.0, 42.0, 80.0};
  EXPECT_EQ(field_of(b), "zone_edges");
  b = c;
  b.max_tilt = 90.0;
  EXPECT_EQ(field_of(b), "max_tilt");
  b = c;
  b.min_patch_points = 2;
  EXPECT_EQ(field_of(b), "min_patch_points");
  b = c;
  b.sensor_height = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(field_of(b), "sensor_height");
  EXPECT_THROW(GroundSegmenter{b}, ConfigError);
}

TEST(GroundSegmenter, PatchIndexMatchesDirectZoneArithmetic) {
  GroundSegmentationConfig c;
  GroundSegmenter seg(c);
  std::uniform_real_distribution<double> u(-90.0, 90.0);
  std::size_t checked = 0;
  for (int k = 0; k < 20000; ++k) {
    const double x = u(testing::rng());
    const double y = u(testing::rng());
    const double r = std::hypot(x, y);
    // Brute force: walk the zones, rings and sectors with libm's atan2.
    std::optional<std::size_t> expect;
    std::size_t first = 0;
    double az = std::atan2(y, x);
    if (az < 0.0) az += 2.0 * std::numbers::pi;
    bool near_edge = false;
    for (std::size_t z = 0; z + 1 < c.zone_edges.size(); ++z) {
      const int rings = static_cast<int>(c.zone_rings[z]);
      const int sectors = static_cast<int>(c.zone_sectors[z]);
      if (r >= c.zone_edges[z] && r < c.zone_edges[z + 1]) {
        const double w = (c.zone_edges[z + 1] - c.zone_edges[z]) / rings;
        const int ring = std::min(static_cast<int>((r - c.zone_edges[z]) / w), rings - 1);
        const double s = az / (2.0 * std::numbers::pi) * sectors;
        near_edge = std::abs(s - std::round(s)) < 1e-3;
        const int sector = std::min(static_cast<int>(s), sectors - 1);
        expect = first + static_cast<std::size_t>(ring * sectors + sector);
      }
      first += static_cast<std::size_t>(rings * sectors);
    }
    if (near_edge) continue;  // the fast atan2 may fall on the other side of a sector edge
    EXPECT_EQ(seg.patch_index(x, y), expect) << x << " " << y;
    ++checked;
  }
  EXPECT_GT(checked, 19000u);
  EXPECT_EQ(seg.num_patches(), 2u * 16 + 4u * 32 + 4u * 54 + 4u * 32);
  EXPECT_FALSE(seg.patch_index(std::numeric_limits<double>::quiet_NaN(), 1.0));
  EXPECT_FALSE(seg.patch_index(1.0, 0.5));   // inside the minimum range
  EXPECT_FALSE(seg.patch_index(80.0, 0.0));  // the maximum range is exclusive
}

TEST(GroundSegmenter, FlatGroundAndACar) {
  SyntheticScene scene;
  scene.boxes.push_back({Box3{Vec3(10.0, 3.0, -1.73 + 0.75), Vec3(4.2, 1.8, 1.5), 0.3}, Semantic::Vehicle});
  const PointCloud cloud = testing::cast_sweep(scene, testing::hdl64_like(), testing::rng());
  GroundSegmenter seg(GroundSegmentationConfig{});
  const GroundSegmentation g = seg.segment(cloud.points);
  const GroundCounts c = counts(g, cloud);
  // Only the car's lowest returns (within the 0.15 m threshold of the ground) may be ground.
  EXPECT_GE(c.recall(), 0.999);
  EXPECT_GE(c.precision(), 0.998);
  EXPECT_EQ(ground_points_above(g, cloud, 1, scene.ground, 0.2), 0u);
  EXPECT_NEAR(top_height(g, cloud, 1), 1.5, 0.05);
  EXPECT_EQ(g.num_ground, static_cast<std::size_t>(std::count(g.ground.begin(), g.ground.end(), 1)));
  EXPECT_GT(g.num_fitted, 200u);
}

// A road rising at 6 % with a 0.15 m kerb to the sidewalk on both sides, a building wall and a
// pedestrian on the sidewalk (downhill, behind the sensor: uphill the top beam at +2 deg would
// cut its head off): the patches follow the slope and take the kerb as ground. The foot of the
// wall lifts its patches' planes a little, so wall points up to 0.3 m may be ground.
TEST(GroundSegmenter, SlopedRoadWithKerbsWallAndPedestrian) {
  SyntheticScene scene;
  scene.ground = [](double x, double y) { return -1.73 + 0.06 * x + (std::abs(y) > 4.0 ? 0.15 : 0.0); };
  scene.boxes.push_back({Box3{Vec3(20.0, 9.0, -1.73 + 1.2 + 2.0), Vec3(30.0, 0.4, 4.0 + 2.4), 0.0}, Semantic::Building});
  const double ped_ground = scene.ground(-12.0, 5.5);
  scene.boxes.push_back({Box3{Vec3(-12.0, 5.5, ped_ground + 0.85), Vec3(0.6, 0.5, 1.7), 0.0}, Semantic::Pedestrian});
  const PointCloud cloud = testing::cast_sweep(scene, testing::hdl64_like(), testing::rng());
  GroundSegmenter seg(GroundSegmentationConfig{});
  const GroundSegmentation g = seg.segment(cloud.points);
  const GroundCounts c = counts(g, cloud);
  EXPECT_GE(c.recall(), 0.99);
  EXPECT_GE(c.precision(), 0.99);
  EXPECT_EQ(ground_points_above(g, cloud, 1, scene.ground, 0.3), 0u);
  EXPECT_EQ(ground_points_above(g, cloud, 2, scene.ground, 0.2), 0u);
  EXPECT_NEAR(top_height(g, cloud, 2), 1.7, 0.1);
}

// Flat for 15 m, then a 12 % ramp: 3 m of climb by 40 m. One plane through all the ground
// (the least-squares plane, a brute-force stand-in for a global RANSAC plane) misses much of it;
// the patches do not.
TEST(GroundSegmenter, RampThatNoGlobalPlaneFits) {
  SyntheticScene scene;
  scene.ground = [](double x, double) { return -1.73 + (x > 15.0 ? 0.12 * (x - 15.0) : 0.0); };
  const PointCloud cloud = testing::cast_sweep(scene, testing::hdl64_like(), testing::rng());
  // Global least-squares plane z = a x + b y + c through every (ground) point.
  Eigen::MatrixXd A(static_cast<Eigen::Index>(cloud.size()), 3);
  Eigen::VectorXd z(static_cast<Eigen::Index>(cloud.size()));
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    A.row(static_cast<Eigen::Index>(i)) << cloud.points[i].x(), cloud.points[i].y(), 1.0;
    z(static_cast<Eigen::Index>(i)) = cloud.points[i].z();
  }
  const Eigen::Vector3d abc = A.colPivHouseholderQr().solve(z);
  const double global_inliers = static_cast<double>(((A * abc - z).array().abs() < 0.15).count()) / static_cast<double>(cloud.size());
  EXPECT_LT(global_inliers, 0.8);

  GroundSegmenter seg(GroundSegmentationConfig{});
  const GroundSegmentation g = seg.segment(cloud.points);
  EXPECT_GE(counts(g, cloud).recall(), 0.97);
}

// Multipath returns 1.5 to 2.5 m under the road next to a car (as seen on KITTI 0000) leave
// the patch's plane as it is without them; without the band that excludes them from the seeds
// (max_step huge), the seeds are the reflections and the plane is wrong or rejected.
TEST(GroundSegmenter, ReflectionsBelowTheGroundDoNotPullThePlaneDown) {
  SyntheticScene scene;
  scene.boxes.push_back({Box3{Vec3(9.0, -2.5, -1.73 + 0.75), Vec3(4.2, 1.8, 1.5), 0.0}, Semantic::Vehicle});
  PointCloud cloud = testing::cast_sweep(scene, testing::hdl64_like(), testing::rng());
  GroundSegmenter seg(GroundSegmentationConfig{});
  const auto patch = seg.patch_index(9.0, -2.0);
  ASSERT_TRUE(patch);
  const PatchPlane clean = seg.segment(cloud.points).patches[*patch];
  ASSERT_EQ(clean.status, PatchStatus::Fitted);
  // The car's lowest returns lift the plane by a few cm.
  EXPECT_NEAR(clean.z_at(9.0, -2.0), -1.73, 0.07);

  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 30; ++k) {
    cloud.points.emplace_back(7.0 + 3.0 * u(testing::rng()), -1.0 + u(testing::rng()), -3.2 - u(testing::rng()));
    cloud.semantic.push_back(Semantic::Unknown);
    cloud.label.push_back(99);
  }
  const GroundSegmentation g = seg.segment(cloud.points);
  EXPECT_EQ(g.patches[*patch].status, PatchStatus::Fitted);
  EXPECT_NEAR(g.patches[*patch].z_at(9.0, -2.0), clean.z_at(9.0, -2.0), 1e-9);
  EXPECT_EQ(ground_points_above(g, cloud, 1, scene.ground, 0.3), 0u);
  EXPECT_NEAR(top_height(g, cloud, 1), 1.5, 0.1);

  GroundSegmentationConfig no_band;
  no_band.max_step = 1e6;
  const PatchPlane pulled = GroundSegmenter(no_band).segment(cloud.points).patches[*patch];
  EXPECT_TRUE(pulled.status != PatchStatus::Fitted || std::abs(pulled.z_at(9.0, -2.0) - clean.z_at(9.0, -2.0)) > 0.1)
      << "status " << static_cast<int>(pulled.status) << " z " << pulled.z_at(9.0, -2.0);
}

TEST(GroundSegmenter, EmptyAllGroundAndNaNSweeps) {
  GroundSegmenter seg(GroundSegmentationConfig{});
  const GroundSegmentation empty = seg.segment({});
  EXPECT_TRUE(empty.ground.empty());
  EXPECT_TRUE(empty.height.empty());
  EXPECT_EQ(empty.num_fitted, 0u);

  const PointCloud flat = testing::cast_sweep(SyntheticScene{}, testing::hdl64_like(), testing::rng());
  const GroundSegmentation all = seg.segment(flat.points);
  std::size_t inside = 0;
  for (const Vec3& p : flat.points) inside += p.head<2>().norm() >= 2.0 && p.head<2>().norm() < 80.0;
  EXPECT_EQ(all.num_ground, inside);
  for (std::size_t i = 0; i < flat.size(); ++i) {
    if (all.ground[i]) {
      EXPECT_LT(std::abs(all.height[i]), 0.06) << i;
    }
  }

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Vec3> nans(1000, Vec3(nan, 1.0, nan));
  const GroundSegmentation n = seg.segment(nans);
  ASSERT_EQ(n.ground.size(), 1000u);
  EXPECT_EQ(n.num_ground, 0u);
  for (const float h : n.height) EXPECT_TRUE(std::isnan(h));
  const std::vector<Vec3> infs(10, Vec3(std::numeric_limits<double>::infinity(), 0.0, -1.73));
  EXPECT_EQ(seg.segment(infs).num_ground, 0u);
}

TEST(GroundSegmenter, PointsOutsideTheZonesHaveNoHeight) {
  GroundSegmenter seg(GroundSegmentationConfig{});
  const std::vector<Vec3> pts{Vec3(1.0, 0.5, -1.73), Vec3(85.0, 0.0, -1.73), Vec3(0.0, -95.0, -1.73)};
  const GroundSegmentation g = seg.segment(pts);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_EQ(g.ground[i], 0);
    EXPECT_TRUE(std::isnan(g.height[i]));
  }
}

// The simulator's urban scene (HDL-64E, per-point semantic labels), sweeps de-skewed with the
// true ego poses: ground precision and recall within 40 m.
TEST(GroundSegmenter, SimulatedUrbanSweeps) {
  ScenarioConfig sc = scenario_preset(SceneKind::Urban);
  sc.duration = 2.0;
  sc.threads = 2;
  const Simulator sim(sc);
  GroundSegmenter seg(GroundSegmentationConfig{});
  GroundCounts total;
  for (std::size_t f = 0; f < sim.num_frames(); f += 4) {
    Frame frame = sim.frame(f);
    const SE3 T_stamp_world = sim.T_world_lidar(frame.stamp).inverse();
    for (std::size_t i = 0; i < frame.cloud.size(); ++i) {
      frame.cloud.points[i] = T_stamp_world * sim.T_world_lidar(frame.stamp + frame.cloud.time[i]) * frame.cloud.points[i];
    }
    total += evaluate_ground(seg.segment(frame.cloud.points).ground, frame.cloud, 40.0);
  }
  // Measured 0.963 / 0.9997 (docs/detection.md); most false ground is the foot of walls.
  EXPECT_GE(total.precision(), 0.94);
  EXPECT_GE(total.recall(), 0.995);
}

}  // namespace
}  // namespace liotrack
