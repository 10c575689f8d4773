#include "liotrack/fusion/frustum.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "fusion/fusion_testing.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

// Brute force: project the point through P and compare the pixel with the box; the depth is
// the camera z (P's third row is [0 0 1 t] for KITTI, so depth = z + t).
bool brute_force_inside(const Camera& cam, const Box2& b, const Vec3& p_lidar, double near, double far) {
  const Vec3 p_cam = cam.T_cam_lidar * p_lidar;
  const double depth = cam.P.row(2).head<3>().dot(p_cam) + cam.P(2, 3);
  if (depth < near || depth > far) return false;
  const auto px = cam.project(p_cam);
  if (!px) return false;
  return px->x() >= b.x1 && px->x() <= b.x2 && px->y() >= b.y1 && px->y() <= b.y2;
}

std::vector<Vec3> random_cloud(std::size_t n) {
  std::uniform_real_distribution<double> xy(-60.0, 60.0);
  std::uniform_real_distribution<double> z(-3.0, 3.0);
  std::vector<Vec3> pts(n);
  for (Vec3& p : pts) p = Vec3(xy(testing::rng()), xy(testing::rng()), z(testing::rng()));
  return pts;
}

TEST(Frustum, MembershipMatchesBruteForceProjection) {
  const Camera cam = testing::kitti_camera();
  const std::vector<Box2> boxes = {{296.7, 161.8, 455.2, 292.4}, {600, 150, 640, 210},
                                   {0, 0, 1242, 375},           {1100, 170, 1242, 260},
                                   {700.5, 180.25, 702.5, 190.75}};
  const std::vector<Vec3> pts = random_cloud(200000);
  FrustumConfig cfg;
  cfg.near = 1.0;
  cfg.far = 50.0;
  const FrustumSet set(boxes, cam, cfg);
  const auto selected = set.select(pts);
  ASSERT_EQ(selected.size(), boxes.size());
  for (std::size_t b = 0; b < boxes.size(); ++b) {
    ASSERT_TRUE(set.valid(b));
    std::vector<std::uint32_t> expected;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (brute_force_inside(cam, boxes[b], pts[i], cfg.near, cfg.far)) expected.push_back(static_cast<std::uint32_t>(i));
    }
    // Random points do not land on a plane to rounding, so the sets must be identical.
    EXPECT_EQ(selected[b], expected) << "box " << b;
    const Frustum single(boxes[b], cam, cfg);
    std::size_t cam_count = 0;
    for (const Vec3& p : pts) cam_count += single.contains_cam(cam.T_cam_lidar * p) ? 1 : 0;
    EXPECT_EQ(cam_count, expected.size()) << "camera-frame test of box " << b;
  }
  EXPECT_GT(selected[0].size(), 100u);  // the test would be vacuous with empty frustums
  EXPECT_GT(selected[4].size(), 0u);
}

TEST(Frustum, HandComputedPointsOfAnIdealCamera) {
  // f = 100 px, principal point (50, 50), camera = LiDAR frame: u = 50 + 100 x / z.
  Camera cam;
  cam.P << 100, 0, 50, 0, 0, 100, 50, 0, 0, 0, 1, 0;
  cam.width = 100;
  cam.height = 100;
  const Frustum f({40, 40, 60, 60}, cam, {});  // |x/z| <= 0.1, |y/z| <= 0.1
  EXPECT_TRUE(f.contains_cam({0.0, 0.0, 10.0}));
  EXPECT_TRUE(f.contains_cam({0.99, -0.99, 10.0}));
  EXPECT_FALSE(f.contains_cam({1.01, 0.0, 10.0}));
  EXPECT_FALSE(f.contains_cam({0.0, -1.01, 10.0}));
  EXPECT_FALSE(f.contains_cam({0.0, 0.0, -10.0}));   // behind the camera
  EXPECT_FALSE(f.contains_cam({0.0, 0.0, 0.4}));     // nearer than near = 0.5
  EXPECT_FALSE(f.contains_cam({0.0, 0.0, 81.0}));    // beyond far = 80
  EXPECT_FALSE(f.contains_cam({std::numeric_limits<double>::quiet_NaN(), 0.0, 10.0}));
  // Inflation by 10 px on each side doubles the half-angle tangent to 0.2.
  FrustumConfig grow;
  grow.inflate_px = 10.0;
  const Frustum g({40, 40, 60, 60}, cam, grow);
  EXPECT_TRUE(g.contains_cam({1.9, 1.9, 10.0}));
  EXPECT_FALSE(g.contains_cam({2.1, 0.0, 10.0}));
}

TEST(Frustum, PointsBehindAndOutsideTheImageAndBadBoxes) {
  const Camera cam = testing::kitti_camera();
  // Behind the camera (LiDAR -x) a point projects (with negative depth) into the box when the
  // projection's sign is ignored; the frustum must reject it.
  const Vec3 ahead(10.0, 0.0, 0.0);
  const Vec3 behind(-10.0, 0.0, 0.0);
  const auto px = cam.project(cam.T_cam_lidar * ahead);
  ASSERT_TRUE(px);
  const Box2 b{px->x() - 5, px->y() - 5, px->x() + 5, px->y() + 5};
  const Frustum f(b, cam);
  EXPECT_TRUE(f.contains_lidar(ahead));
  EXPECT_FALSE(f.contains_lidar(behind));
  // A box entirely outside the image is empty after clipping: an error for a single frustum,
  // an invalid entry that selects nothing in a set.
  const Box2 outside{1300, 10, 1400, 100};
  EXPECT_THROW(Frustum(outside, cam), std::invalid_argument);
  const Box2 nan_box{std::numeric_limits<double>::quiet_NaN(), 0, 10, 10};
  EXPECT_THROW(Frustum(nan_box, cam), std::invalid_argument);
  const std::vector<Box2> boxes = {outside, b, nan_box};
  const FrustumSet set(boxes, cam);
  EXPECT_FALSE(set.valid(0));
  EXPECT_TRUE(set.valid(1));
  EXPECT_FALSE(set.valid(2));
  const std::vector<Vec3> pts = {ahead, behind};
  const auto sel = set.select(pts);
  EXPECT_TRUE(sel[0].empty());
  EXPECT_EQ(sel[1], std::vector<std::uint32_t>{0});
  EXPECT_TRUE(sel[2].empty());
  // A box partly outside is clipped to the image.
  const Frustum clipped({-50, -20, 100, 400}, cam);
  EXPECT_DOUBLE_EQ(clipped.box().x1, 0.0);
  EXPECT_DOUBLE_EQ(clipped.box().y2, 375.0);
  // Bad configuration names the field.
  FrustumConfig bad;
  bad.far = 0.1;
  try {
    (void)Frustum(b, cam, bad);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "far");
  }
}

TEST(Frustum, EmptySetAndEmptyCloud) {
  const Camera cam = testing::kitti_camera();
  const FrustumSet none(std::span<const Box2>{}, cam);
  EXPECT_EQ(none.size(), 0u);
  EXPECT_TRUE(none.select(random_cloud(10)).empty());
  const std::vector<Box2> boxes = {{100, 100, 200, 200}};
  const FrustumSet one(boxes, cam);
  const auto sel = one.select(std::span<const Vec3>{});
  ASSERT_EQ(sel.size(), 1u);
  EXPECT_TRUE(sel[0].empty());
}

}  // namespace
}  // namespace liotrack
