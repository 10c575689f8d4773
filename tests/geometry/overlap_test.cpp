// Rotated-box IoU/GIoU against hand-derived values and Monte-Carlo estimates; polygon routines
// against hand values and brute force.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "liotrack/geometry/overlap.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

using liotrack::testing::rng;
const double kSqrt2 = std::sqrt(2.0);

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

Box3 unit_box(double x, double y, double z, double yaw = 0.0) {
  return {Vec3(x, y, z), Vec3::Ones(), yaw};
}

// Monte-Carlo overlap: N uniform samples in the axis-aligned bounds of both boxes. Returns the
// intersection estimate and its standard error (binomial).
struct McOverlap {
  double inter = 0.0;
  double se = 0.0;
};

McOverlap mc_intersection(const Box3& a, const Box3& b, int n, bool bev) {
  Vec3 lo = Vec3::Constant(1e300);
  Vec3 hi = Vec3::Constant(-1e300);
  for (const Box3* box : {&a, &b}) {
    for (const Vec3& c : box->corners()) {
      lo = lo.cwiseMin(c);
      hi = hi.cwiseMax(c);
    }
  }
  const Vec3 ext = hi - lo;
  const double volume = bev ? ext.x() * ext.y() : ext.prod();
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int hits = 0;
  for (int k = 0; k < n; ++k) {
    Vec3 p = lo + Vec3(u(rng()), u(rng()), u(rng())).cwiseProduct(ext);
    if (bev) {
      // Test the footprints only: put the point at each box's centre height.
      const bool in_a = a.contains({p.x(), p.y(), a.center.z()});
      const bool in_b = b.contains({p.x(), p.y(), b.center.z()});
      hits += in_a && in_b ? 1 : 0;
    } else {
      hits += a.contains(p) && b.contains(p) ? 1 : 0;
    }
  }
  const double f = static_cast<double>(hits) / n;
  return {volume * f, volume * std::sqrt(f * (1.0 - f) / n)};
}

Box3 random_box(std::uniform_real_distribution<double>& pos) {
  std::uniform_real_distribution<double> ext(0.3, 5.0);
  std::uniform_real_distribution<double> ang(-kPi, kPi);
  return {Vec3(pos(rng()), pos(rng()), 0.3 * pos(rng())), Vec3(ext(rng()), ext(rng()), ext(rng())),
          ang(rng())};
}

TEST(Polygon, AreaHandValues) {
  const std::vector<Vec2> square = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_DOUBLE_EQ(polygon_area(square), 4.0);
  const std::vector<Vec2> cw(square.rbegin(), square.rend());
  EXPECT_DOUBLE_EQ(polygon_area(cw), 4.0);
  EXPECT_DOUBLE_EQ(polygon_area(std::vector<Vec2>{{0, 0}, {4, 0}, {0, 3}}), 6.0);
  EXPECT_DOUBLE_EQ(polygon_area(std::vector<Vec2>{{0, 0}, {4, 0}}), 0.0);
  EXPECT_DOUBLE_EQ(polygon_area(std::vector<Vec2>{}), 0.0);
}

TEST(Polygon, ClipHandValues) {
  const std::vector<Vec2> a = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  const std::vector<Vec2> b = {{1, 1}, {3, 1}, {3, 3}, {1, 3}};
  EXPECT_NEAR(polygon_area(clip_convex_polygon(a, b)), 1.0, 1e-15);
  // Clip polygon in clockwise order: same result.
  const std::vector<Vec2> b_cw(b.rbegin(), b.rend());
  EXPECT_NEAR(polygon_area(clip_convex_polygon(a, b_cw)), 1.0, 1e-15);
  // The triangle x, y >= 0, x + y <= 4 contains [0,2]^2 entirely.
  const std::vector<Vec2> tri = {{0, 0}, {4, 0}, {0, 4}};
  EXPECT_NEAR(polygon_area(clip_convex_polygon(tri, a)), 4.0, 1e-15);
  // [0,3]^2 against the same triangle: 9 minus the corner x + y > 4, a triangle of legs 2.
  const std::vector<Vec2> big = {{0, 0}, {3, 0}, {3, 3}, {0, 3}};
  EXPECT_NEAR(polygon_area(clip_convex_polygon(tri, big)), 9.0 - 2.0, 1e-14);
  // Disjoint: empty; degenerate clip: empty.
  const std::vector<Vec2> far = {{10, 10}, {11, 10}, {11, 11}};
  EXPECT_TRUE(clip_convex_polygon(a, far).empty());
  EXPECT_TRUE(clip_convex_polygon(a, std::vector<Vec2>{{0, 0}, {1, 1}}).empty());
}

TEST(Polygon, ConvexHullIsTheHull) {
  // Hand case: a square with interior and edge points.
  const std::vector<Vec2> pts = {{0, 0}, {1, 0}, {2, 0}, {2, 2}, {1, 1}, {0, 2}, {0, 1}, {0.5, 1.5}};
  const auto hull = convex_hull(pts);
  ASSERT_EQ(hull.size(), 4u);
  EXPECT_DOUBLE_EQ(polygon_area(hull), 4.0);
  // Random sets, checked by the definition: vertices are input points, the polygon turns left
  // at every vertex (convex, CCW), and every input point is inside or on it.
  std::normal_distribution<double> n(0.0, 3.0);
  for (int i = 0; i < 200; ++i) {
    std::vector<Vec2> p(3 + i % 12);
    for (Vec2& q : p) q = Vec2(n(rng()), n(rng()));
    const auto h = convex_hull(p);
    ASSERT_GE(h.size(), 3u);
    for (std::size_t k = 0; k < h.size(); ++k) {
      EXPECT_NE(std::find(p.begin(), p.end(), h[k]), p.end());
      const Vec2& a = h[k];
      const Vec2& b = h[(k + 1) % h.size()];
      const Vec2& c = h[(k + 2) % h.size()];
      EXPECT_GT(cross2(b - a, c - b), 0.0);
      for (const Vec2& q : p) EXPECT_GE(cross2(b - a, q - a), -1e-12);
    }
  }
  EXPECT_EQ(convex_hull(std::vector<Vec2>{{1, 1}, {1, 1}, {1, 1}}).size(), 1u);
  EXPECT_EQ(convex_hull(std::vector<Vec2>{{1, 1}, {2, 1}, {1, 1}}).size(), 2u);
  EXPECT_TRUE(convex_hull(std::vector<Vec2>{}).empty());
}

TEST(Overlap, HandDerivedValues) {
  // Identical.
  const Box3 a = unit_box(0, 0, 0);
  EXPECT_NEAR(iou_bev(a, a), 1.0, 1e-15);
  EXPECT_NEAR(iou_3d(a, a), 1.0, 1e-15);
  EXPECT_NEAR(giou_3d(a, a), 1.0, 1e-15);
  EXPECT_NEAR(iou_3d(a, a.flipped()), 1.0, 1e-12);
  // Unit square and the same turned 45 deg: a regular octagon of inradius 1/2, area
  // 8 r^2 tan(pi/8) = 2 (sqrt2 - 1); IoU = 1/sqrt2. The hull is the regular octagon of
  // circumradius sqrt2/2, area 2 sqrt2 R^2 = sqrt2, so GIoU = 1/sqrt2 - (3 - 2 sqrt2).
  const Box3 r45 = unit_box(0, 0, 0, kPi / 4);
  EXPECT_NEAR(iou_bev(a, r45), 1.0 / kSqrt2, 1e-12);
  EXPECT_NEAR(iou_3d(a, r45), 1.0 / kSqrt2, 1e-12);
  EXPECT_NEAR(giou_bev(a, r45), 1.0 / kSqrt2 - (3.0 - 2.0 * kSqrt2), 1e-12);
  EXPECT_NEAR(giou_3d(a, r45), 1.0 / kSqrt2 - (3.0 - 2.0 * kSqrt2), 1e-12);
  // 4 x 2 and the same turned 90 deg: I = 4, U = 12, hull = 16 - 4 * 1/2 = 14.
  const Box3 l{Vec3::Zero(), Vec3(4, 2, 1), 0.0};
  const Box3 l90{Vec3::Zero(), Vec3(4, 2, 1), kPi / 2};
  EXPECT_NEAR(iou_bev(l, l90), 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(giou_bev(l, l90), 1.0 / 3.0 - 2.0 / 14.0, 1e-12);
  // Disjoint along x, 2 apart: U = 2, hull = 4 x 1.
  const Box3 d = unit_box(3, 0, 0);
  EXPECT_EQ(iou_bev(a, d), 0.0);
  EXPECT_EQ(iou_3d(a, d), 0.0);
  EXPECT_NEAR(giou_bev(a, d), -0.5, 1e-12);
  EXPECT_NEAR(giou_3d(a, d), -0.5, 1e-12);
  // Touching along an edge: IoU 0, hull = union, GIoU 0.
  const Box3 t = unit_box(1, 0, 0);
  EXPECT_NEAR(iou_bev(a, t), 0.0, 1e-12);
  EXPECT_NEAR(giou_bev(a, t), 0.0, 1e-12);
  EXPECT_NEAR(giou_3d(a, t), 0.0, 1e-12);
  // Touching at a corner: hull is the hexagon of area 3, U = 2.
  const Box3 c = unit_box(1, 1, 0);
  EXPECT_NEAR(iou_bev(a, c), 0.0, 1e-12);
  EXPECT_NEAR(giou_bev(a, c), -1.0 / 3.0, 1e-12);
  // Contained: 2 x 2 x 2 inside 4 x 4 x 4 -> IoU 1/8, GIoU = IoU; BEV 1/4.
  const Box3 big{Vec3::Zero(), Vec3(4, 4, 4), 0.3};
  const Box3 small{Vec3(0.2, -0.1, 0.5), Vec3(2, 2, 2), 1.0};
  EXPECT_NEAR(iou_3d(big, small), 1.0 / 8.0, 1e-12);
  EXPECT_NEAR(giou_3d(big, small), 1.0 / 8.0, 1e-12);
  EXPECT_NEAR(iou_bev(big, small), 1.0 / 4.0, 1e-12);
  EXPECT_NEAR(giou_bev(small, big), 1.0 / 4.0, 1e-12);
  // Same footprint, heights 2, offset 1 in z: I = A, U = 3A, enclosing = 3A.
  const Box3 h0{Vec3::Zero(), Vec3(2, 1, 2), 0.2};
  const Box3 h1{Vec3(0, 0, 1), Vec3(2, 1, 2), 0.2};
  EXPECT_NEAR(iou_3d(h0, h1), 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(giou_3d(h0, h1), 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(iou_bev(h0, h1), 1.0, 1e-12);
  // Stacked (touching in z) and separated by a gap of 2: GIoU 0 and -(4A - 2A) / 4A.
  const Box3 s1 = unit_box(0, 0, 1);
  const Box3 s3 = unit_box(0, 0, 3);
  EXPECT_EQ(iou_3d(a, s1), 0.0);
  EXPECT_NEAR(giou_3d(a, s1), 0.0, 1e-12);
  EXPECT_NEAR(giou_3d(a, s3), -0.5, 1e-12);
  EXPECT_NEAR(iou_bev(a, s3), 1.0, 1e-12);
}

TEST(Overlap, MatchesMonteCarlo) {
  // 40 random pairs (centres within a few metres, so that most overlap) and the special
  // cases; 1e6 samples each; tolerance 5 standard errors of the propagated estimate
  // (dIoU/dI = (V_a + V_b) / U^2) plus 1e-12.
  std::uniform_real_distribution<double> pos(-1.5, 1.5);
  std::vector<std::pair<Box3, Box3>> pairs;
  for (int i = 0; i < 40; ++i) pairs.emplace_back(random_box(pos), random_box(pos));
  const Box3 car{Vec3(1, 2, 0.8), Vec3(4.5, 1.8, 1.5), 0.3};
  pairs.emplace_back(car, car);
  pairs.emplace_back(car, Box3{car.center, car.size, car.yaw + kPi / 4});
  pairs.emplace_back(car, Box3{car.center + Vec3(0.5, 0.2, 0.1), car.size, car.yaw + kPi / 2});
  pairs.emplace_back(car, Box3{car.center + Vec3(0.3, -0.1, 0.1), Vec3(2, 1, 1), car.yaw + 1.0});
  pairs.emplace_back(car, Box3{car.center + Vec3(10, 0, 0), car.size, 0.0});
  int overlapping = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const auto& [a, b] = pairs[i];
    for (bool bev : {false, true}) {
      const McOverlap mc = mc_intersection(a, b, 1000000, bev);
      const double va = bev ? a.size.x() * a.size.y() : a.volume();
      const double vb = bev ? b.size.x() * b.size.y() : b.volume();
      const double u_mc = va + vb - mc.inter;
      const double iou_mc = mc.inter / u_mc;
      const double se = (va + vb) / (u_mc * u_mc) * mc.se;
      const double iou = bev ? iou_bev(a, b) : iou_3d(a, b);
      EXPECT_NEAR(iou, iou_mc, 5.0 * se + 1e-12) << "pair " << i << (bev ? " bev" : " 3d");
      overlapping += iou > 0.05 ? 1 : 0;
    }
  }
  EXPECT_GT(overlapping, 30);
}

TEST(Overlap, GiouHullMatchesMonteCarlo) {
  // The enclosing area of giou_bev against a brute-force hull test: a point is in the convex
  // hull of the 8 footprint corners iff it is in one of the 56 triangles they span. 300k
  // samples per pair; tolerance 5 standard errors of the GIoU estimate.
  std::uniform_real_distribution<double> pos(-3.0, 3.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 10; ++i) {
    const Box3 a = random_box(pos);
    const Box3 b = random_box(pos);
    std::vector<Vec2> pts;
    for (const Box3* box : {&a, &b}) {
      for (const Vec2& p : footprint(*box)) pts.push_back(p);
    }
    Vec2 lo = pts[0];
    Vec2 hi = pts[0];
    for (const Vec2& p : pts) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const auto in_triangle = [](const Vec2& p, const Vec2& x, const Vec2& y, const Vec2& z) {
      const double s1 = cross2(y - x, p - x);
      const double s2 = cross2(z - y, p - y);
      const double s3 = cross2(x - z, p - z);
      return (s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0);
    };
    constexpr int kN = 300000;
    int hits = 0;
    for (int k = 0; k < kN; ++k) {
      const Vec2 p = lo + Vec2(u(rng()), u(rng())).cwiseProduct(hi - lo);
      bool in = false;
      for (int x = 0; x < 8 && !in; ++x) {
        for (int y = x + 1; y < 8 && !in; ++y) {
          for (int z = y + 1; z < 8 && !in; ++z) in = in_triangle(p, pts[x], pts[y], pts[z]);
        }
      }
      hits += in ? 1 : 0;
    }
    const double area = (hi - lo).prod();
    const double f = static_cast<double>(hits) / kN;
    const double hull_mc = area * f;
    const double hull_se = area * std::sqrt(f * (1.0 - f) / kN);
    // GIoU = IoU - (C - U) / C = IoU - 1 + U / C; the exact IoU and U isolate the hull term.
    const double iou = iou_bev(a, b);
    const double va = a.size.x() * a.size.y();
    const double vb = b.size.x() * b.size.y();
    const double uni = (va + vb) / (1.0 + iou);  // U = V_a + V_b - I, I = IoU * U
    const double giou_mc = iou - 1.0 + uni / hull_mc;
    const double se = uni / (hull_mc * hull_mc) * hull_se;
    EXPECT_NEAR(giou_bev(a, b), giou_mc, 5.0 * se + 1e-12) << "pair " << i;
    EXPECT_LT(se, 0.01);
  }
}

TEST(Overlap, InvariancesAndRanges) {
  std::uniform_real_distribution<double> pos(-2.0, 2.0);
  std::uniform_real_distribution<double> ang(-kPi, kPi);
  for (int i = 0; i < 500; ++i) {
    const Box3 a = random_box(pos);
    const Box3 b = random_box(pos);
    const double i3 = iou_3d(a, b);
    const double g3 = giou_3d(a, b);
    const double ib = iou_bev(a, b);
    const double gb = giou_bev(a, b);
    EXPECT_GE(i3, 0.0);
    EXPECT_LE(i3, 1.0);
    EXPECT_GT(g3, -1.0);
    EXPECT_LE(g3, i3 + 1e-12);
    EXPECT_GT(gb, -1.0);
    EXPECT_LE(gb, ib + 1e-12);
    EXPECT_LE(i3, ib + 1e-12);  // I3/U3 = A_I / (A_a h_a/h_I + A_b h_b/h_I - A_I), h >= h_I
    EXPECT_NEAR(iou_3d(b, a), i3, 1e-12);
    EXPECT_NEAR(giou_3d(b, a), g3, 1e-12);
    EXPECT_NEAR(iou_3d(a.flipped(), b), i3, 1e-12);
    EXPECT_NEAR(giou_3d(a, b.flipped()), g3, 1e-12);
    // A common rigid motion about z changes nothing.
    const SE3 T = SE3::from_xyz_yaw(Vec3(pos(rng()) * 10, pos(rng()) * 10, pos(rng())), ang(rng()));
    EXPECT_NEAR(iou_3d(a.transformed(T), b.transformed(T)), i3, 1e-9);
    EXPECT_NEAR(giou_3d(a.transformed(T), b.transformed(T)), g3, 1e-9);
  }
}

TEST(Overlap, GiouEqualsIouWhenContained) {
  std::uniform_real_distribution<double> pos(-2.0, 2.0);
  std::uniform_real_distribution<double> shrink(0.1, 0.45);
  std::uniform_real_distribution<double> ang(-kPi, kPi);
  int tested = 0;
  for (int i = 0; i < 200; ++i) {
    const Box3 outer = random_box(pos);
    // An inner box of at most 45% of the outer's smallest horizontal extent, anywhere it fits.
    const double e = shrink(rng()) * std::min(outer.size.x(), outer.size.y());
    const Box3 inner{outer.center + Vec3(0.1 * pos(rng()), 0.1 * pos(rng()), 0.0),
                     Vec3(e, 0.8 * e, 0.5 * outer.size.z()), ang(rng())};
    bool inside = true;
    for (const Vec3& c : inner.corners()) inside = inside && outer.contains(c);
    if (!inside) continue;
    ++tested;
    const double expected = inner.volume() / outer.volume();
    EXPECT_NEAR(iou_3d(outer, inner), expected, 1e-12);
    EXPECT_NEAR(giou_3d(inner, outer), expected, 1e-12);
    EXPECT_NEAR(giou_bev(inner, outer), iou_bev(inner, outer), 1e-12);
  }
  EXPECT_GT(tested, 50);
}

TEST(Overlap, DegenerateAndBadInput) {
  const Box3 a = unit_box(0, 0, 0);
  Box3 flat = a;
  flat.size.z() = 0.0;
  EXPECT_EQ(iou_3d(a, flat), 0.0);
  EXPECT_NEAR(iou_bev(a, flat), 1.0, 1e-15);
  EXPECT_EQ(iou_3d(flat, flat), 0.0);
  Box3 point = a;
  point.size.setZero();
  EXPECT_EQ(iou_bev(point, point), 0.0);
  EXPECT_EQ(giou_bev(point, point), 0.0);
  EXPECT_EQ(giou_3d(point, point), 0.0);
  Box3 negative = a;
  negative.size.y() = -1.0;
  Box3 nan_box = a;
  nan_box.center.y() = std::nan("");
  Box3 inf_yaw = a;
  inf_yaw.yaw = INFINITY;
  for (const Box3& bad : {negative, nan_box, inf_yaw}) {
    EXPECT_THROW((void)iou_3d(a, bad), std::invalid_argument);
    EXPECT_THROW((void)giou_3d(bad, a), std::invalid_argument);
    EXPECT_THROW((void)iou_bev(a, bad), std::invalid_argument);
    EXPECT_THROW((void)giou_bev(bad, a), std::invalid_argument);
  }
}

TEST(Iou2d, HandValues) {
  const Box2 a{0, 0, 10, 10};
  EXPECT_DOUBLE_EQ(iou_2d(a, a), 1.0);
  EXPECT_DOUBLE_EQ(iou_2d(a, Box2{5, 0, 15, 10}), 50.0 / 150.0);
  EXPECT_DOUBLE_EQ(iou_2d(a, Box2{2, 2, 4, 4}), 4.0 / 100.0);
  EXPECT_DOUBLE_EQ(iou_2d(a, Box2{10, 0, 20, 10}), 0.0);  // touching
  EXPECT_DOUBLE_EQ(iou_2d(a, Box2{20, 20, 30, 30}), 0.0);
  EXPECT_DOUBLE_EQ(iou_2d(a, Box2{5, 5, 4, 4}), 0.0);  // inverted = empty
  EXPECT_DOUBLE_EQ(iou_2d(Box2{}, Box2{}), 0.0);
  EXPECT_DOUBLE_EQ(iou_2d(Box2{2, 2, 4, 4}, a), 4.0 / 100.0);
  EXPECT_THROW((void)iou_2d(a, Box2{0, std::nan(""), 1, 1}), std::invalid_argument);
  EXPECT_THROW((void)iou_2d(Box2{0, 0, INFINITY, 1}, a), std::invalid_argument);
}

}  // namespace
}  // namespace liotrack
