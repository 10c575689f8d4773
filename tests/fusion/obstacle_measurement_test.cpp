#include "liotrack/fusion/obstacle_measurement.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "fusion/fusion_testing.hpp"
#include "liotrack/fusion/frustum.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {


TEST(CompleteRect, RearViewOfACarMovesTheCentreAwayByHalfTheHiddenLength) {
  // Sensor at the origin, a car ahead along +x seen from behind: the visible part is its rear,
  // a 1.6 m segment across the line of sight at x = 10 (0.1 m deep).
  BevRect visible;
  visible.center = Vec2(10.05, 0.0);
  visible.heading = kPi / 2;  // the segment's long side is along y
  visible.length = 1.6;
  visible.width = 0.1;
  const BevRect c = complete_rect(visible, Vec2::Zero(), Vec2(4.0, 1.8), std::nullopt);
  // Without a track the face-on hypothesis wins: the car's length is along x (the line of
  // sight). Along x: E = 4.0, e = 0.1, shift (4.0 - 0.1) / 2 = 1.95 away from the sensor;
  // along y the sensor lies within the visible 1.6 m (straight behind): no shift.
  EXPECT_NEAR(std::abs(angle_diff_mod_pi(c.heading, 0.0)), 0.0, 1e-12);
  EXPECT_NEAR(c.center.x(), 10.05 + 1.95, 1e-12);
  EXPECT_NEAR(c.center.y(), 0.0, 1e-12);
  EXPECT_NEAR(c.length, 4.0, 1e-12);
  EXPECT_NEAR(c.width, 1.8, 1e-12);
}

TEST(CompleteRect, SideViewAndLShapeAndHint) {
  // Side view: a 4 m segment along x at y = 8.1 straight across the line of sight (sensor at
  // (0.5, 0)): the end faces are seen edge-on, so the hidden width lies beyond, at larger y:
  // shift (1.8 - 0.2) / 2 = 0.8 in +y.
  BevRect side{Vec2(0.5, 8.1), 0.0, 4.0, 0.2};
  const BevRect c = complete_rect(side, Vec2(0.5, 0.0), Vec2(4.0, 1.8), std::nullopt);
  EXPECT_NEAR(c.heading, 0.0, 1e-12);
  EXPECT_NEAR(c.center.x(), 0.5, 1e-12);
  EXPECT_NEAR(c.center.y(), 8.1 + 0.8, 1e-12);
  // Seen from the origin the segment's end faces turn towards the sensor: the line of sight
  // s = (0.5, 8.1) / |.| has |s . x| = 0.0616 < sin 10 deg, still fully hidden; from
  // (-2, 0) it is 2.5 / |(2.5, 8.1)| = 0.2950, so the hidden fraction is
  // 1 - (0.2949 - sin 10) / (sin 30 - sin 10) = 0.6284 and the shift 0.8 * 0.6284.
  const double s_dot = 2.5 / std::hypot(2.5, 8.1);
  const double hidden = 1.0 - (s_dot - std::sin(10.0 * kPi / 180)) / (0.5 - std::sin(10.0 * kPi / 180));
  EXPECT_NEAR(hidden, 0.6284, 1e-4);
  const BevRect o = complete_rect(side, Vec2(-2.0, 0.0), Vec2(4.0, 1.8), std::nullopt);
  EXPECT_NEAR(o.center.y(), 8.1 + 0.8 * hidden, 1e-12);
  // A segment seen at 45 deg shows its width face whole: no shift at all (from (4, 4) the
  // end faces are seen at 45 deg > 30 deg) although its width is only 0.2 m.
  const BevRect g = complete_rect(BevRect{Vec2(4.5, 8.1), 0.0, 4.0, 0.2}, Vec2(0.4, 4.0), Vec2(4.0, 1.8), 0.0);
  EXPECT_TRUE(g.center.isApprox(Vec2(4.5, 8.1), 1e-12));
  // FaceView {89, 90} turns the view test off: the full 0.8 m.
  const BevRect f90 = complete_rect(side, Vec2(-2.0, 0.0), Vec2(4.0, 1.8), std::nullopt, FaceView{89.0, 90.0});
  EXPECT_NEAR(f90.center.y(), 8.1 + 0.8, 1e-12);
  EXPECT_THROW((void)complete_rect(side, Vec2::Zero(), Vec2(4.0, 1.8), std::nullopt, FaceView{30.0, 10.0}),
               std::invalid_argument);
  side.center = Vec2(5.0, 8.1);
  // A complete L (both extents at least the reference): nothing moves.
  BevRect full{Vec2(12.0, -3.0), 0.3, 4.2, 1.9};
  const BevRect f = complete_rect(full, Vec2::Zero(), Vec2(4.0, 1.8), std::nullopt);
  EXPECT_TRUE(f.center.isApprox(full.center, 1e-12));
  EXPECT_NEAR(f.length, 4.2, 1e-12);
  // No reference (boats without a prior, no track yet): unchanged.
  const BevRect n = complete_rect(side, Vec2::Zero(), Vec2::Zero(), std::nullopt);
  EXPECT_TRUE(n.center.isApprox(side.center, 1e-12));
  // A track heading along y turns the same segment into the car's rear (seen from (5, 0),
  // straight along y): the length (4 m reference) is hidden beyond it along y; the visible
  // 4 m along x exceed the 1.8 m width, so x does not move.
  const BevRect h = complete_rect(side, Vec2(5.0, 0.0), Vec2(4.0, 1.8), kPi / 2);
  EXPECT_NEAR(std::abs(angle_diff_mod_pi(h.heading, kPi / 2)), 0.0, 1e-12);
  EXPECT_NEAR(h.center.y(), 8.1 + (4.0 - 0.2) / 2, 1e-12);
  EXPECT_NEAR(h.center.x(), 5.0, 1e-12);
}

TEST(RectAlong, ExtentsByHand) {
  const std::vector<Vec2> pts = {{0, 0}, {2, 0}, {2, 1}, {1, 0.5}};
  const BevRect r = rect_along(pts, 0.0);
  EXPECT_TRUE(r.center.isApprox(Vec2(1.0, 0.5)));
  EXPECT_DOUBLE_EQ(r.length, 2.0);
  EXPECT_DOUBLE_EQ(r.width, 1.0);
  const BevRect d = rect_along(pts, kPi / 4);  // projections on (1,1)/sqrt2: 0 .. 3/sqrt2
  EXPECT_NEAR(d.length, 3.0 / std::sqrt(2.0), 1e-12);
  EXPECT_THROW((void)rect_along(std::vector<Vec2>{}, 0.0), std::invalid_argument);
}

// Points on the visible faces of an upright box (sensor at the origin), z from 0.1 to h.
std::vector<Vec3> box_surface(const Vec2& c, double yaw, double l, double w, double h, double step) {
  std::vector<Vec3> out;
  const Vec2 u(std::cos(yaw), std::sin(yaw));
  const Vec2 v(-u.y(), u.x());
  for (int side = 0; side < 4; ++side) {
    const Vec2 a = side < 2 ? u : v;
    const Vec2 b = side < 2 ? v : u;
    const double ea = side < 2 ? l : w;
    const double eb = side < 2 ? w : l;
    const double sgn = side % 2 ? 1.0 : -1.0;
    const Vec2 face_c = c + sgn * 0.5 * eb * b;
    if ((face_c - c).dot(-c) <= 0.0) continue;  // face turned away from the sensor
    for (double s = -0.5 * ea; s <= 0.5 * ea; s += step) {
      for (double z = 0.1; z <= h; z += step) out.emplace_back(face_c.x() + s * a.x(), face_c.y() + s * a.y(), z);
    }
  }
  return out;
}

TEST(CompleteCut, ABoxCutByTheBorderCompletesTowardsTheCut) {
  // A boat 20 m ahead, its length along x, the view's border line x = 20.5 through the
  // sensor's side (cut = +x): a visible 3 m x 2 m rectangle centred at (19, 5) whose +x face
  // lies 0 m inside the border. Reference 7 m: the centre moves by (7 - 3)/2 = 2 m along +x,
  // the visible length becomes the reference, the partial extent 4 m; the width is untouched.
  const Vec2 sensor(20.5, -10.0);
  BevRect visible;
  visible.center = Vec2(19.0, 5.0);
  visible.heading = 0.0;
  visible.length = 3.0;
  visible.width = 2.0;
  CompletedRect rect;
  static_cast<BevRect&>(rect) = visible;
  rect.visible_length = 3.0;
  rect.visible_width = 2.0;
  const CompletedRect out = complete_cut(rect, visible, Vec2(1.0, 0.0), sensor, Vec2(7.0, 2.5));
  EXPECT_NEAR(out.center.x(), 21.0, 1e-12);
  EXPECT_NEAR(out.center.y(), 5.0, 1e-12);
  EXPECT_NEAR(out.visible_length, 7.0, 1e-12);
  EXPECT_NEAR(out.partial_length, 4.0, 1e-12);
  EXPECT_NEAR(out.length, 7.0, 1e-12);
  EXPECT_NEAR(out.visible_width, 2.0, 1e-12);
  EXPECT_NEAR(out.partial_width, 0.0, 1e-12);
  // No cut, a face farther than `touch` (1 m) inside the border, or a reference not longer
  // than the visible extent: unchanged.
  EXPECT_TRUE(complete_cut(rect, visible, Vec2::Zero(), sensor, Vec2(7.0, 2.5)).center.isApprox(rect.center));
  EXPECT_TRUE(complete_cut(rect, visible, Vec2(1.0, 0.0), Vec2(22.0, -10.0), Vec2(7.0, 2.5)).center.isApprox(rect.center));
  EXPECT_TRUE(complete_cut(rect, visible, Vec2(1.0, 0.0), sensor, Vec2(2.5, 2.5)).center.isApprox(rect.center));
}

TEST(CentreOnBox, MovesTheSilhouetteAcrossTheLineOfSightOntoTheBoxColumn) {
  // Camera at the inertial origin (z up), 2 m high, looking along +x: camera z = x, camera
  // x = -y, camera y = -z; fx = 600, cx = 516. A 4 m x 2 m rectangle at (20, 0) of which 2 m
  // were seen (unexplained 2 m: shifts up to 1 m + slack 1 m allowed).
  Mat3 R_cam_inertial;
  R_cam_inertial << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  const SE3 T_cam_inertial(SO3::from_matrix(R_cam_inertial), -(R_cam_inertial * Vec3(0, 0, 2)));
  Eigen::Matrix<double, 3, 4> P = Eigen::Matrix<double, 3, 4>::Zero();
  P << 600, 0, 516, 0, 0, 600, 389, 0, 0, 0, 1, 0;
  ObstacleMeasurement m;
  m.G_inertial = P * T_cam_inertial.matrix();
  m.camera_z = 2.0;
  m.sensor_xy = Vec2::Zero();
  m.bearing_slack = 1.0;
  CompletedRect rect;
  rect.center = Vec2(20.0, 0.0);
  rect.heading = 0.0;
  rect.length = 4.0;
  rect.width = 2.0;
  rect.visible_length = 2.0;
  rect.visible_width = 2.0;
  auto mid_u = [&](const CompletedRect& r) {
    double lo = 1e9, hi = -1e9;
    for (const double a : {-0.5, 0.5}) {
      for (const double b : {-0.5, 0.5}) {
        const Vec3 h = m.G_inertial * Eigen::Vector4d(r.center.x() + a * r.length, r.center.y() + b * r.width, 2.0, 1.0);
        lo = std::min(lo, h.x() / h.z());
        hi = std::max(hi, h.x() / h.z());
      }
    }
    return 0.5 * (lo + hi);
  };
  EXPECT_NEAR(mid_u(rect), 516.0, 1e-9);  // centred on the optical axis
  m.box_centre_u = 531.0;  // about 0.5 m to the right (-y) at 20 m
  const CompletedRect out = centre_on_box(m, rect);
  EXPECT_NEAR(mid_u(out), 531.0, 0.05);
  EXPECT_LT(out.center.y(), -0.4);
  EXPECT_GT(out.center.y(), -0.6);
  EXPECT_NEAR(out.center.x(), 20.0, 1e-9);  // across the line of sight only
  // A box 100 px off (about 3.3 m): beyond 1 m + slack, the cluster is not the box's object.
  m.box_centre_u = 616.0;
  EXPECT_TRUE(centre_on_box(m, rect).center.isApprox(rect.center));
  // Without the projection (box_bearing off, or a cut box): unchanged.
  m.G_inertial.setZero();
  m.box_centre_u = 531.0;
  EXPECT_TRUE(centre_on_box(m, rect).center.isApprox(rect.center));
}

TEST(MeasureBox, PicksTheBoxedObjectNotTheWallBehindAndCompletesIt) {
  // Camera = KITTI's; LiDAR frame = inertial (identity pose, z up, sensor 1.73 m above ground).
  const Camera cam = testing::kitti_camera();
  const double ground_z = -1.73;
  std::vector<Vec3> pts;
  // A car 12 m ahead, yaw 0.3, and a wide wall 25 m ahead behind it, plus ground points.
  for (Vec3 p : box_surface(Vec2(12.0, 0.5), 0.3, 4.0, 1.8, 1.5, 0.05)) pts.push_back(p + Vec3(0, 0, ground_z));
  for (double y = -10; y <= 10; y += 0.05) {
    for (double z = 0.1; z <= 3.0; z += 0.1) pts.emplace_back(25.0, y, ground_z + z);
  }
  for (double x = 5; x <= 30; x += 0.2) {
    for (double y = -5; y <= 5; y += 0.2) pts.emplace_back(x, y, ground_z);
  }
  // The car's image box: projection of its 3D box.
  const Box3 car{Vec3(12.0, 0.5, ground_z + 0.75), Vec3(4.0, 1.8, 1.5), 0.3};
  Box2 b{1e9, 1e9, -1e9, -1e9};
  for (const Vec3& c : car.corners()) {
    const Vec2 px = *cam.project(cam.T_cam_lidar * c);
    b = {std::min(b.x1, px.x()), std::min(b.y1, px.y()), std::max(b.x2, px.x()), std::max(b.y2, px.y())};
  }
  const std::vector<Box2> boxes = {b};
  const FrustumSet fs(boxes, cam);
  const auto sel = fs.select(pts);
  ASSERT_GT(sel[0].size(), 100u);
  GroundRemovalConfig ground;
  ground.sensor_height = 1.73;
  ObstacleMeasurementConfig cfg;
  for (const ClusterChoice choice : {ClusterChoice::BestFit, ClusterChoice::MostPoints, ClusterChoice::Nearest}) {
    cfg.choice = choice;
    const auto m = measure_box(pts, {}, sel[0], fs[0].box(), ObjectClass::Car, cam, SE3(), Vec3::UnitZ(), ground, cfg);
    ASSERT_TRUE(m);
    EXPECT_GE(m->num_clusters, 2u);  // the car and the wall behind it
    // The visible L hugs the car: its centre is on the sensor side of the true centre.
    EXPECT_LT((m->visible.center - Vec2(12.0, 0.5)).norm(), 1.0) << int(choice);
    // Both faces are visible, so the completion moves the centre at most a few cm and the
    // heading is the car's (mod pi) within the L-shape search step.
    EXPECT_LT((m->completed.center - Vec2(12.0, 0.5)).norm(), 0.15) << int(choice);
    EXPECT_LT(std::abs(angle_diff_mod_pi(m->completed.heading, 0.3)), 0.05) << int(choice);
  }
  // Nothing in the frustum: no measurement.
  EXPECT_FALSE(measure_box(pts, {}, std::vector<std::uint32_t>{}, b, ObjectClass::Car, cam, SE3(), Vec3::UnitZ(),
                           ground, cfg));
  // Only ground in the frustum: no measurement.
  std::vector<std::uint32_t> ground_only;
  for (const auto i : sel[0]) {
    if (pts[i].z() < ground_z + 0.01) ground_only.push_back(i);
  }
  ASSERT_FALSE(ground_only.empty());
  EXPECT_FALSE(measure_box(pts, {}, ground_only, b, ObjectClass::Car, cam, SE3(), Vec3::UnitZ(), ground, cfg));
}

TEST(MeasureBox, ConfigErrorsNameTheField) {
  ObstacleMeasurementConfig cfg;
  cfg.priors.car = {1.0};
  try {
    cfg.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "car");
  }
  cfg = {};
  cfg.fit_cell = -1.0;
  EXPECT_THROW(cfg.validate(), ConfigError);
  cfg = {};
  cfg.clustering.tolerance = 0.0;
  EXPECT_THROW(cfg.validate(), ConfigError);
}

}  // namespace
}  // namespace liotrack
