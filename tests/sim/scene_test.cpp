// Ray casting: primitives against hand-computed hits, the BVH against testing every
// primitive, the height-field ground against fine marching, foliage transparency against the
// expected pass-through of its voxels.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "liotrack/sim/scene.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

Primitive box_at(const Vec3& c, const Vec3& size, double yaw) {
  Primitive p;
  p.center = c;
  p.half_size = 0.5 * size;
  p.yaw = yaw;
  p.semantic = Semantic::Building;
  return p;
}

TEST(Primitives, BoxHitHandComputed) {
  const Primitive b = box_at(Vec3::Zero(), Vec3(1, 2, 3), 0.0);
  const auto h = intersect(b, Vec3(-5, 0, 0), Vec3::UnitX(), 100.0, 0);
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->t, 4.5, 1e-12);
  EXPECT_NEAR((h->normal - Vec3(-1, 0, 0)).norm(), 0.0, 1e-12);
  // Rotated by 90 deg the 2 m side faces the ray: hit at x = -1.
  const auto r = intersect(box_at(Vec3::Zero(), Vec3(1, 2, 3), std::numbers::pi / 2), Vec3(-5, 0, 0), Vec3::UnitX(),
                           100.0, 0);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->t, 4.0, 1e-12);
  // Beyond t_max, missing, or from inside: no hit.
  EXPECT_FALSE(intersect(b, Vec3(-5, 0, 0), Vec3::UnitX(), 4.0, 0));
  EXPECT_FALSE(intersect(b, Vec3(-5, 5, 0), Vec3::UnitX(), 100.0, 0));
  EXPECT_FALSE(intersect(b, Vec3(0, 0, 0), Vec3::UnitX(), 100.0, 0));
}

TEST(Primitives, TopFaceSemantic) {
  Primitive b = box_at(Vec3::Zero(), Vec3(10, 10, 2), 0.0);
  b.semantic = Semantic::Structure;
  b.top_semantic = Semantic::Ground;
  EXPECT_EQ(intersect(b, Vec3(0, 0, 5), -Vec3::UnitZ(), 100.0, 0)->semantic, Semantic::Ground);
  EXPECT_EQ(intersect(b, Vec3(-9, 0, 0), Vec3::UnitX(), 100.0, 0)->semantic, Semantic::Structure);
}

TEST(Primitives, CylinderHitHandComputed) {
  Primitive c;
  c.kind = PrimitiveKind::Cylinder;
  c.center = Vec3(0, 0, 1);
  c.half_size = Vec3(1, 1, 1);
  const auto h = intersect(c, Vec3(-5, 0, 1), Vec3::UnitX(), 100.0, 0);
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->t, 4.0, 1e-12);
  // Oblique: from (-5, 0.6, 1) along x the circle x^2 + 0.36 = 1 is entered at x = -0.8.
  EXPECT_NEAR(intersect(c, Vec3(-5, 0.6, 1), Vec3::UnitX(), 100.0, 0)->t, 4.2, 1e-12);
  // Top cap from above.
  const auto top = intersect(c, Vec3(0.3, 0.2, 7), -Vec3::UnitZ(), 100.0, 0);
  ASSERT_TRUE(top);
  EXPECT_NEAR(top->t, 5.0, 1e-12);
  EXPECT_NEAR(top->normal.z(), 1.0, 1e-12);
  EXPECT_FALSE(intersect(c, Vec3(-5, 0, 2.5), Vec3::UnitX(), 100.0, 0));
}

Scene random_scene(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  std::uniform_real_distribution<double> s(0.3, 8.0);
  std::uniform_real_distribution<double> a(-3.2, 3.2);
  Scene scene;
  scene.seed = 99;
  for (int k = 0; k < n; ++k) {
    Primitive p = box_at(Vec3(u(rng), u(rng), 0.2 * u(rng)), Vec3(s(rng), s(rng), s(rng)), a(rng));
    if (k % 5 == 3) {
      p.kind = PrimitiveKind::Cylinder;
      p.half_size.y() = p.half_size.x();
    } else if (k % 5 == 4) {
      p.kind = PrimitiveKind::Foliage;
      p.fill = 0.2f;
      p.voxel = 0.3f;
      p.semantic = Semantic::Vegetation;
    }
    scene.primitives.push_back(p);
  }
  scene.build();
  return scene;
}

TEST(Bvh, ClosestHitEqualsBruteForce) {
  std::mt19937_64 rng(3);
  const Scene scene = random_scene(rng, 600);
  std::uniform_real_distribution<double> u(-60.0, 60.0);
  std::normal_distribution<double> n(0.0, 1.0);
  int hits = 0;
  for (int k = 0; k < 4000; ++k) {
    const Vec3 o(u(rng), u(rng), 0.1 * u(rng));
    const Vec3 d = Vec3(n(rng), n(rng), 0.3 * n(rng)).normalized();
    const auto a = scene.cast(o, d, 150.0);
    const auto b = scene.cast_brute_force(o, d, 150.0);
    ASSERT_EQ(a.has_value(), b.has_value()) << k;
    if (!a) continue;
    ++hits;
    EXPECT_NEAR(a->t, b->t, 1e-9) << k;
    EXPECT_EQ(a->semantic, b->semantic);
  }
  EXPECT_GT(hits, 1000);  // the comparison is not vacuous
}

TEST(Ground, IntersectionMatchesFineMarching) {
  GroundModel g;
  g.z0 = -0.2;
  g.slope = Vec2(0.02, -0.015);
  g.waves = {{0.04, Vec2(0.6, 0.2), 0.3}, {0.03, Vec2(-0.1, 0.35), 1.1}};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> el(-0.5, -0.002);
  std::uniform_real_distribution<double> az(-3.14, 3.14);
  int hits = 0;
  for (int k = 0; k < 300; ++k) {
    const Vec3 o(0.0, 0.0, 1.73);
    const double e = el(rng);
    const double a = az(rng);
    const Vec3 d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
    const auto h = g.intersect(o, d, 120.0);
    // Reference: first sign change of the height above ground on a 2 mm grid.
    double t_ref = -1.0;
    for (double t = 0.0; t < 120.0; t += 0.002) {
      const Vec3 p = o + t * d;
      if (p.z() <= g.height(p.x(), p.y())) {
        t_ref = t;
        break;
      }
    }
    ASSERT_EQ(h.has_value(), t_ref >= 0.0) << k;
    if (!h) continue;
    ++hits;
    EXPECT_NEAR(h->t, t_ref, 0.0025) << k;
    const Vec3 p = o + h->t * d;
    EXPECT_NEAR(p.z(), g.height(p.x(), p.y()), 1e-6);
  }
  EXPECT_GT(hits, 200);
}

TEST(Foliage, TransparencyMatchesItsVoxels) {
  // Pass-through probability of a ray = (1 - fill)^k over the k voxels it crosses whose centre
  // is inside the ellipsoid; k counted by sampling the ray every millimetre.
  Primitive f;
  f.kind = PrimitiveKind::Foliage;
  f.center = Vec3(10, 0, 3);
  f.half_size = Vec3(2.5, 2.0, 1.8);
  f.fill = 0.1f;
  f.voxel = 0.25f;
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double expected = 0.0;
  int passed = 0;
  const int n = 3000;
  for (int k = 0; k < n; ++k) {
    const Vec3 o(0.0, 1.5 * u(rng), 3.0 + 1.2 * u(rng));
    const Vec3 d = (Vec3(10, 1.5 * u(rng), 3.0 + 1.2 * u(rng)) - o).normalized();
    std::vector<std::array<long, 3>> cells;
    for (double t = 0.0; t < 20.0; t += 0.001) {
      const Vec3 p = o + t * d;
      const std::array<long, 3> c{static_cast<long>(std::floor(p.x() / f.voxel)),
                                  static_cast<long>(std::floor(p.y() / f.voxel)),
                                  static_cast<long>(std::floor(p.z() / f.voxel))};
      if (!cells.empty() && cells.back() == c) continue;
      const Vec3 centre = (Vec3(c[0], c[1], c[2]) + Vec3::Constant(0.5)) * f.voxel;
      if ((centre - f.center).cwiseQuotient(f.half_size).squaredNorm() <= 1.0) cells.push_back(c);
    }
    expected += std::pow(1.0 - f.fill, static_cast<double>(cells.size()));
    if (!intersect(f, o, d, 100.0, 1234)) ++passed;
  }
  expected /= n;
  // Binomial: 3000 rays, p ~ 0.2 -> sigma ~ 0.0073; 4 sigma.
  EXPECT_NEAR(static_cast<double>(passed) / n, expected, 0.03);
  EXPECT_GT(expected, 0.05);  // partly transparent ...
  EXPECT_LT(expected, 0.6);   // ... and partly opaque
}

TEST(Foliage, SameSolidFromEveryViewpoint) {
  // A hit from one origin is hit again, at the same point, by a ray from another origin aimed
  // at it (unless the second ray is blocked earlier by another voxel of the crown).
  Primitive f;
  f.kind = PrimitiveKind::Foliage;
  f.center = Vec3(0, 0, 3);
  f.half_size = Vec3(2.5, 2.5, 2.0);
  f.fill = 0.15f;
  std::mt19937_64 rng(2);
  std::normal_distribution<double> n(0.0, 1.0);
  int same = 0;
  int total = 0;
  for (int k = 0; k < 500; ++k) {
    const Vec3 a = Vec3(-15, 0, 3) + Vec3(0, 2 * n(rng), n(rng));
    const Vec3 da = (f.center + Vec3(0, 1.5 * n(rng), n(rng)) - a).normalized();
    const auto ha = intersect(f, a, da, 100.0, 77);
    if (!ha) continue;
    const Vec3 p = a + ha->t * da;
    const Vec3 b = p + Vec3(-8, 9 * n(rng), 3 * n(rng));  // another viewpoint outside
    const Vec3 db = (p - b).normalized();
    const auto hb = intersect(f, b, db, (p - b).norm() + 0.5, 77);
    ASSERT_TRUE(hb);  // the occupied voxel is solid
    ++total;
    // p lies on its (occupied) voxel, so the ray from b stops at or before p.
    EXPECT_LE(hb->t, (p - b).norm() + 1e-6);
    const Vec3 q = b + hb->t * db;
    if ((q - p).norm() < 0.25 * std::sqrt(3.0) + 1e-9) ++same;
  }
  ASSERT_GT(total, 100);
  EXPECT_GT(same, total / 10);
}

}  // namespace
}  // namespace liotrack
