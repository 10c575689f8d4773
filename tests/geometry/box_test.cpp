// Box3 and Box2 against hand-computed corners, a half-space brute force built from the
// corners, and independent constructions of the transformed heading.
#include <gtest/gtest.h>

#include <numbers>
#include <stdexcept>

#include "liotrack/geometry/box.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

using liotrack::testing::rng;

Box3 random_test_box() {
  std::uniform_real_distribution<double> pos(-20.0, 20.0);
  std::uniform_real_distribution<double> ext(0.3, 6.0);
  std::uniform_real_distribution<double> ang(-kPi, kPi);
  return {Vec3(pos(rng()), pos(rng()), pos(rng()) * 0.1), Vec3(ext(rng()), ext(rng()), ext(rng())),
          ang(rng())};
}

SE3 random_pose(bool yaw_only) {
  std::uniform_real_distribution<double> pos(-50.0, 50.0);
  std::uniform_real_distribution<double> ang(-kPi, kPi);
  std::uniform_real_distribution<double> tilt(-0.5, 0.5);
  const double roll = yaw_only ? 0.0 : tilt(rng());
  const double pitch = yaw_only ? 0.0 : tilt(rng());
  return {SO3::from_rpy(roll, pitch, ang(rng())), Vec3(pos(rng()), pos(rng()), pos(rng()))};
}

// Each corner of `a` equals exactly one corner of `b` (and vice versa, as both have 8).
bool same_corner_set(const std::array<Vec3, 8>& a, const std::array<Vec3, 8>& b, double tol) {
  std::array<bool, 8> used{};
  for (const Vec3& p : a) {
    bool found = false;
    for (int j = 0; j < 8 && !found; ++j) {
      if (!used[j] && (p - b[j]).norm() < tol) used[j] = found = true;
    }
    if (!found) return false;
  }
  return true;
}

// Brute force: inside iff on the inner side of all six face planes, each plane spanned by
// three corners (indices per the corner order documented in box.hpp).
bool inside_by_faces(const Box3& b, const Vec3& p) {
  const auto c = b.corners();
  // Faces as (origin, u, v) with the outward normal (u - o) x (v - o) for CCW-from-outside.
  const int faces[6][3] = {{0, 3, 1}, {4, 5, 7}, {0, 1, 4}, {1, 2, 5}, {2, 3, 6}, {3, 0, 7}};
  for (const auto& f : faces) {
    const Vec3 n = (c[f[1]] - c[f[0]]).cross(c[f[2]] - c[f[0]]);
    if (n.dot(p - c[f[0]]) > 0.0) return false;
  }
  return true;
}

TEST(Box3, CornersHandComputed) {
  // yaw 90 deg maps box (x, y) to frame (-y, x).
  const Box3 b{Vec3(1.0, 2.0, 3.0), Vec3(4.0, 2.0, 1.0), kPi / 2};
  const auto c = b.corners();
  const Vec3 expected[8] = {{0, 4, 2.5}, {0, 0, 2.5}, {2, 0, 2.5}, {2, 4, 2.5},
                            {0, 4, 3.5}, {0, 0, 3.5}, {2, 0, 3.5}, {2, 4, 3.5}};
  for (int i = 0; i < 8; ++i) EXPECT_LT((c[i] - expected[i]).norm(), 1e-12) << "corner " << i;

  const Box3 a{Vec3::Zero(), Vec3(2.0, 1.0, 3.0), 0.0};
  const auto ca = a.corners();
  EXPECT_LT((ca[0] - Vec3(1.0, 0.5, -1.5)).norm(), 1e-15);
  EXPECT_LT((ca[2] - Vec3(-1.0, -0.5, -1.5)).norm(), 1e-15);
  EXPECT_LT((ca[6] - Vec3(-1.0, -0.5, 1.5)).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(a.volume(), 6.0);
}

TEST(Box3, CornersFollowThePose) {
  for (int i = 0; i < 100; ++i) {
    const Box3 b = random_test_box();
    const auto c = b.corners();
    const SE3 T = b.pose();
    for (int k = 0; k < 8; ++k) {
      const Vec3 local((k == 0 || k == 3 || k == 4 || k == 7) ? 0.5 : -0.5, (k % 4 < 2) ? 0.5 : -0.5,
                       k < 4 ? -0.5 : 0.5);
      EXPECT_LT((c[k] - T * local.cwiseProduct(b.size)).norm(), 1e-12);
    }
  }
}

TEST(Box3, ContainsMatchesFaceBruteForce) {
  // Points uniform in the axis-aligned bounds of the corners, grown by 10%.
  std::uniform_real_distribution<double> u(-0.55, 0.55);
  int inside = 0;
  int total = 0;
  for (int i = 0; i < 50; ++i) {
    const Box3 b = random_test_box();
    Vec3 lo = b.center;
    Vec3 hi = b.center;
    for (const Vec3& c : b.corners()) {
      lo = lo.cwiseMin(c);
      hi = hi.cwiseMax(c);
    }
    for (int k = 0; k < 400; ++k) {
      const Vec3 p = b.center + Vec3(u(rng()), u(rng()), u(rng())).cwiseProduct(hi - lo);
      const bool expected = inside_by_faces(b, p);
      EXPECT_EQ(b.contains(p), expected) << "box " << i << " point " << k;
      inside += expected ? 1 : 0;
      ++total;
    }
  }
  // Both outcomes are exercised.
  EXPECT_GT(inside, total / 20);
  EXPECT_LT(inside, total * 19 / 20);
}

TEST(Box3, ContainsMarginGrowsAndShrinks) {
  const Box3 b{Vec3(5.0, -1.0, 0.5), Vec3(4.0, 2.0, 1.0), 0.3};
  const SE3 T = b.pose();
  // Points just inside / outside each face along the box axes.
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {-1.0, 1.0}) {
      Vec3 in = Vec3::Zero();
      in[axis] = sign * (0.5 * b.size[axis] - 1e-6);
      Vec3 out = Vec3::Zero();
      out[axis] = sign * (0.5 * b.size[axis] + 1e-6);
      EXPECT_TRUE(b.contains(T * in));
      EXPECT_FALSE(b.contains(T * out));
      EXPECT_TRUE(b.contains(T * out, 1e-5));
      EXPECT_FALSE(b.contains(T * in, -1e-5));
    }
  }
  // A margin equals a grown box.
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  Box3 grown = b;
  grown.size += Vec3::Constant(2 * 0.25);
  for (int k = 0; k < 2000; ++k) {
    const Vec3 p = b.center + Vec3(u(rng()), u(rng()), u(rng()));
    EXPECT_EQ(b.contains(p, 0.25), inside_by_faces(grown, p));
  }
  EXPECT_FALSE(b.contains(b.center, -0.6));  // shrunk past the half-height: empty
}

TEST(Box3, TransformedRoundTripForUprightTransforms) {
  for (int i = 0; i < 200; ++i) {
    const Box3 b = random_test_box();
    const SE3 T = random_pose(true);
    const Box3 t = b.transformed(T);
    // The corners move rigidly (same order, since T only turns about z).
    const auto cb = b.corners();
    const auto ct = t.corners();
    for (int k = 0; k < 8; ++k) EXPECT_LT((ct[k] - T * cb[k]).norm(), 1e-9);
    const Box3 back = t.transformed(T.inverse());
    EXPECT_LT((back.center - b.center).norm(), 1e-9);
    EXPECT_EQ(back.size, b.size);
    EXPECT_LT(std::abs(angle_diff(back.yaw, b.yaw)), 1e-12);
  }
}

TEST(Box3, TransformedDropsRollAndPitch) {
  for (int i = 0; i < 200; ++i) {
    const Box3 b = random_test_box();
    const SE3 T = random_pose(false);
    const Box3 t = b.transformed(T);
    EXPECT_LT((t.center - T * b.center).norm(), 1e-9);
    EXPECT_EQ(t.size, b.size);
    // Heading: the azimuth of the transformed direction centre -> front-face centre.
    const Vec3 front = b.pose() * Vec3(0.5 * b.length(), 0.0, 0.0);
    const Vec3 dir = T * front - T * b.center;
    EXPECT_LT(std::abs(angle_diff(t.yaw, std::atan2(dir.y(), dir.x()))), 1e-9);
    // The centre survives the round trip through the full transform.
    EXPECT_LT((t.transformed(T.inverse()).center - b.center).norm(), 1e-9);
  }
}

TEST(Box3, FromPoseInvertsPose) {
  for (int i = 0; i < 50; ++i) {
    const Box3 b = random_test_box();
    const Box3 c = Box3::from_pose(b.pose(), b.size);
    EXPECT_LT((c.center - b.center).norm(), 1e-12);
    EXPECT_LT(std::abs(angle_diff(c.yaw, b.yaw)), 1e-12);
    EXPECT_EQ(c.size, b.size);
  }
  // A tilted pose keeps only the heading of its x axis.
  const SE3 T(SO3::from_rpy(0.2, -0.3, 1.1), Vec3(1, 2, 3));
  EXPECT_NEAR(Box3::from_pose(T, Vec3::Ones()).yaw, 1.1, 1e-12);
}

TEST(Box3, FlippedHasTheSameCorners) {
  for (int i = 0; i < 100; ++i) {
    const Box3 b = random_test_box();
    const Box3 f = b.flipped();
    EXPECT_TRUE(same_corner_set(b.corners(), f.corners(), 1e-9)) << "box " << i;
    EXPECT_NEAR(std::abs(angle_diff(f.yaw, b.yaw)), kPi, 1e-12);
    EXPECT_GT(f.yaw, -kPi);
    EXPECT_LE(f.yaw, kPi);
    EXPECT_LT(std::abs(angle_diff(f.flipped().yaw, b.yaw)), 1e-12);
  }
  // A 90-degree turn of a non-square box does change the corners.
  Box3 b{Vec3::Zero(), Vec3(4, 2, 1), 0.0};
  Box3 r = b;
  r.yaw = kPi / 2;
  EXPECT_FALSE(same_corner_set(b.corners(), r.corners(), 1e-9));
}

TEST(Box2, BasicsAndClipping) {
  const Box2 b = Box2::from_xywh(10, 20, 30, 40);
  EXPECT_DOUBLE_EQ(b.x2, 40.0);
  EXPECT_DOUBLE_EQ(b.y2, 60.0);
  EXPECT_DOUBLE_EQ(b.area(), 1200.0);
  EXPECT_FALSE(b.empty());

  const Box2 c = Box2{-5, -10, 1300, 200}.clipped(1242, 375);
  EXPECT_DOUBLE_EQ(c.x1, 0.0);
  EXPECT_DOUBLE_EQ(c.y1, 0.0);
  EXPECT_DOUBLE_EQ(c.x2, 1242.0);
  EXPECT_DOUBLE_EQ(c.y2, 200.0);
  // Inside boxes are unchanged; boxes outside the image become empty.
  const Box2 in = b.clipped(1242, 375);
  EXPECT_EQ(in.x1, b.x1);
  EXPECT_EQ(in.y2, b.y2);
  EXPECT_TRUE((Box2{1300, 10, 1400, 20}.clipped(1242, 375).empty()));
  EXPECT_TRUE((Box2{-50, 10, -1, 20}.clipped(1242, 375).empty()));
  EXPECT_DOUBLE_EQ((Box2{-50, 10, -1, 20}.clipped(1242, 375).area()), 0.0);
  // An inverted box has no area.
  EXPECT_TRUE((Box2{5, 5, 4, 6}.empty()));
  EXPECT_DOUBLE_EQ((Box2{5, 5, 4, 6}.area()), 0.0);
  EXPECT_THROW((void)b.clipped(0.0, 375), std::invalid_argument);
  EXPECT_THROW((void)b.clipped(1242, std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace liotrack
