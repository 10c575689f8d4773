// project_box() against a brute-force projection of densely sampled box edges.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "liotrack/io/box_projection.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

// A KITTI-like camera: P2 of sequence 0000 and the LiDAR -> camera axis swap with a small tilt.
Camera kitti_like_camera() {
  Camera c;
  c.P << 721.5377, 0, 609.5593, 44.85728, 0, 721.5377, 172.854, 0.2163791, 0, 0, 1, 0.002745884;
  Mat3 R;
  R << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  c.T_cam_lidar = SE3(SO3::exp(Vec3(0.01, -0.02, 0.005)) * SO3::from_matrix(R), Vec3(0.0, -0.08, -0.27));
  return c;
}

// Bounding rectangle of the projections of points sampled along the 12 edges, keeping the samples
// whose projective depth is at least `near`; nullopt when none is kept or none lands in the image.
std::optional<Box2> brute_force(const Box3& b, const Camera& cam, double near, int samples) {
  const SE3 T = b.pose();
  const Vec3 half = 0.5 * b.size;
  double u0 = 1e300, v0 = 1e300, u1 = -1e300, v1 = -1e300;
  bool any = false;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sa : {-1, 1}) {
      for (int sb : {-1, 1}) {
        for (int k = 0; k <= samples; ++k) {
          Vec3 q;
          const int a1 = (axis + 1) % 3;
          const int a2 = (axis + 2) % 3;
          q[axis] = half[axis] * (2.0 * k / samples - 1.0);
          q[a1] = sa * half[a1];
          q[a2] = sb * half[a2];
          const Vec3 h = cam.P.leftCols<3>() * (cam.T_cam_lidar * (T * q)) + cam.P.col(3);
          if (h.z() < near) continue;
          const double u = h.x() / h.z();
          const double v = h.y() / h.z();
          u0 = std::min(u0, u);
          u1 = std::max(u1, u);
          v0 = std::min(v0, v);
          v1 = std::max(v1, v);
          any = true;
        }
      }
    }
  }
  if (!any) return std::nullopt;
  const Box2 c = Box2{u0, v0, u1, v1}.clipped(cam.width, cam.height);
  if (c.empty()) return std::nullopt;
  return c;
}

TEST(ProjectBox, BoxInFrontMatchesTheCornersByHand) {
  // Ideal camera: P = [K | 0], K = [[500, 0, 600], [0, 500, 200], [0, 0, 1]], camera = LiDAR axes
  // swapped. A 4 x 2 x 2 box at (20, 0, 0) with yaw 0: its nearest face is at x = 18 (depth 18),
  // spanning y in [-1, 1] and z in [-1, 1]: u = 600 -+ 500 / 18, v = 200 -+ 500 / 18.
  Camera cam;
  cam.P << 500, 0, 600, 0, 0, 500, 200, 0, 0, 0, 1, 0;
  Mat3 R;
  R << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  cam.T_cam_lidar = SE3(SO3::from_matrix(R), Vec3::Zero());
  Box3 b;
  b.center = {20, 0, 0};
  b.size = {4, 2, 2};
  const auto r = project_box(b, cam);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->x1, 600 - 500.0 / 18, 1e-9);
  EXPECT_NEAR(r->x2, 600 + 500.0 / 18, 1e-9);
  EXPECT_NEAR(r->y1, 200 - 500.0 / 18, 1e-9);
  EXPECT_NEAR(r->y2, 200 + 500.0 / 18, 1e-9);
  // Entirely behind the camera: no image box.
  b.center = {-20, 0, 0};
  EXPECT_FALSE(project_box(b, cam));
  // In front but far to the side (outside the image): no image box.
  b.center = {5, -40, 0};
  EXPECT_FALSE(project_box(b, cam));
}

TEST(ProjectBox, StraddlingBoxIsClippedAtTheNearPlaneNotDropped) {
  // A long box from 3 m behind to 7 m in front of the camera, 1 m to the left: dropping the
  // corners behind would give only the far face; the clipped edges reach the image border.
  Camera cam = kitti_like_camera();
  Box3 b;
  b.center = {2, 1.0, -0.5};
  b.size = {10, 1.8, 1.5};
  const auto r = project_box(b, cam, 1.0);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->x1, 0.0);  // the box runs out of the left image border
  const auto bf = brute_force(b, cam, 1.0, 200000);
  ASSERT_TRUE(bf);
  EXPECT_NEAR(r->x2, bf->x2, 0.5);
  EXPECT_NEAR(r->y1, bf->y1, 0.5);
  EXPECT_NEAR(r->y2, bf->y2, 0.5);
}

TEST(ProjectBox, RandomBoxesAgreeWithBruteForce) {
  // Near plane at 1 m so that the densely sampled edges converge to within 0.5 px (the error of a
  // sample near the plane grows as f x / depth^2).
  const Camera cam = kitti_like_camera();
  std::uniform_real_distribution<double> ux(-8.0, 40.0), ux_near(-3.0, 5.0), uy(-15.0, 15.0), uy_near(-4.0, 4.0),
      uz(-2.0, 1.0), uyaw(-3.2, 3.2), us(0.5, 6.0);
  int boxes = 0;
  int straddling = 0;
  for (int trial = 0; trial < 120; ++trial) {
    Box3 b;
    const bool near = trial % 2 == 0;  // half of the boxes around the camera, many straddling it
    b.center = {near ? ux_near(testing::rng()) : ux(testing::rng()),
                near ? uy_near(testing::rng()) : uy(testing::rng()), uz(testing::rng())};
    b.size = {us(testing::rng()), 0.5 * us(testing::rng()), 0.4 * us(testing::rng())};
    b.yaw = uyaw(testing::rng());
    const auto r = project_box(b, cam, 1.0);
    const auto bf = brute_force(b, cam, 1.0, 20000);
    if (!r || !bf) {
      // Both empty, or the sampled box misses a sliver of the image that the exact one has.
      if (r) {
        EXPECT_LT(r->width() * r->height(), 2.0) << trial;
      }
      if (bf) {
        EXPECT_LT(bf->width() * bf->height(), 2.0) << trial;
      }
      continue;
    }
    ++boxes;
    bool behind = false;
    for (const Vec3& c : b.corners()) behind |= (cam.T_cam_lidar * c).z() < 1.0;
    straddling += behind ? 1 : 0;
    // The samples lie inside the exact box; they reach it to within 0.5 px.
    EXPECT_LE(r->x1, bf->x1 + 1e-9);
    EXPECT_GE(r->x2, bf->x2 - 1e-9);
    EXPECT_LE(r->y1, bf->y1 + 1e-9);
    EXPECT_GE(r->y2, bf->y2 - 1e-9);
    EXPECT_NEAR(r->x1, bf->x1, 0.5) << trial;
    EXPECT_NEAR(r->x2, bf->x2, 0.5) << trial;
    EXPECT_NEAR(r->y1, bf->y1, 0.5) << trial;
    EXPECT_NEAR(r->y2, bf->y2, 0.5) << trial;
  }
  EXPECT_GT(boxes, 40);
  EXPECT_GT(straddling, 10);
}

}  // namespace
}  // namespace liotrack
