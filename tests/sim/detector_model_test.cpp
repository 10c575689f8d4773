// 3D detector and camera detector stand-ins: noise statistics, flip rates, miss rates and
// false positives reproduce their configuration; projections are hand-computed.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "liotrack/sim/camera_model.hpp"
#include "liotrack/sim/detector_model.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {


DetectorTruth car_at(double x, double y, double yaw, int id) {
  DetectorTruth t;
  t.id = id;
  t.cls = ObjectClass::Car;
  t.box.center = Vec3(x, y, -0.9);
  t.box.size = Vec3(4.2, 1.8, 1.5);
  t.box.yaw = yaw;
  t.distance = std::hypot(x, y);
  return t;
}

TEST(DetectorModel, NoiseAndFlipsMatchTheConfig) {
  DetectorConfig c;
  c.miss_probability = 0.0;
  c.false_positives = 0.0;
  c.position_noise = 0.2;
  c.height_noise = 0.05;
  c.size_noise = 0.04;
  c.yaw_noise = 3.0;
  c.flip_probability = 0.1;
  const DetectorModel det(c);
  std::mt19937_64 rng(1);
  double sx = 0, sy = 0, sz = 0, sl = 0, syaw = 0;
  int n = 0;
  int flips = 0;
  for (int frame = 0; frame < 10000; ++frame) {
    // One truth a call (so that matching is trivial) at <= 20 m: detected with p > 0.97.
    const DetectorTruth t = car_at(5.0 + 0.0015 * frame, -3.0, -3.0 + 0.0006 * frame, 1);
    const auto out = det.detect(std::span(&t, 1), frame, {}, -1.7, rng);
    for (const auto& d : out) {
      const Vec3 e = d.box.center - t.box.center;
      sx += e.x() * e.x();
      sy += e.y() * e.y();
      sz += e.z() * e.z();
      sl += std::pow(d.box.size.x() / t.box.size.x() - 1.0, 2);
      const double dyaw = angle_diff(d.box.yaw, t.box.yaw);
      const bool flipped = std::abs(dyaw) > kPi / 2;
      flips += flipped ? 1 : 0;
      syaw += std::pow(flipped ? angle_diff(d.box.yaw, t.box.yaw + kPi) : dyaw, 2);
      EXPECT_EQ(d.id, -1);
      EXPECT_EQ(d.frame, frame);
      ++n;
    }
  }
  ASSERT_GT(n, 9700);
  // 10000 draws: sample std within ~1.5 % (2 sigma); flips binomial(10000, 0.1): sigma 0.003.
  EXPECT_NEAR(std::sqrt(sx / n), 0.2, 0.006);
  EXPECT_NEAR(std::sqrt(sy / n), 0.2, 0.006);
  EXPECT_NEAR(std::sqrt(sz / n), 0.05, 0.0015);
  EXPECT_NEAR(std::sqrt(sl / n), 0.04, 0.0012);
  EXPECT_NEAR(std::sqrt(syaw / n), 3.0 * kPi / 180, 0.03 * 3.0 * kPi / 180);
  EXPECT_NEAR(static_cast<double>(flips) / n, 0.1, 0.012);
}

TEST(DetectorModel, MissesFollowDistanceAndOcclusion) {
  DetectorConfig c;
  c.miss_probability = 0.05;
  c.miss_distance = 40.0;
  c.occlusion_exponent = 2.0;
  c.false_positives = 0.0;
  const DetectorModel det(c);
  std::mt19937_64 rng(2);
  // Hand-computed: p = 0.95 * v^2 / (1 + (d / 40)^4).
  struct Case {
    double d, v;
  };
  for (const Case cs : {Case{10.0, 1.0}, Case{40.0, 1.0}, Case{50.0, 0.7}, Case{20.0, 0.5}}) {
    DetectorTruth t = car_at(cs.d, 0.0, 0.0, 1);
    t.visible = cs.v;
    int hits = 0;
    const int n = 8000;
    for (int k = 0; k < n; ++k) hits += static_cast<int>(det.detect(std::span(&t, 1), 0, {}, -1.7, rng).size());
    const double p = 0.95 * cs.v * cs.v / (1.0 + std::pow(cs.d / 40.0, 4));
    EXPECT_NEAR(static_cast<double>(hits) / n, p, 4.0 * std::sqrt(p * (1 - p) / n) + 1e-3) << cs.d << " " << cs.v;
  }
  DetectorTruth far = car_at(80.0, 0.0, 0.0, 1);
  EXPECT_TRUE(det.detect(std::span(&far, 1), 0, {}, -1.7, rng).empty());  // beyond max_range
}

TEST(DetectorModel, FalsePositivesArePoisson) {
  DetectorConfig c;
  c.false_positives = 1.5;
  const DetectorModel det(c);
  std::mt19937_64 rng(3);
  const std::vector<ObjectClass> classes{ObjectClass::Car, ObjectClass::Pedestrian};
  int total = 0;
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    const auto fp = det.detect({}, k, classes, -1.73, rng);
    total += static_cast<int>(fp.size());
    for (const auto& d : fp) {
      EXPECT_NEAR(d.box.center.z(), -1.73 + 0.5 * d.box.size.z(), 1e-12);  // on the ground
      EXPECT_LT(d.score, 12.0);
    }
  }
  EXPECT_NEAR(static_cast<double>(total) / n, 1.5, 4.0 * std::sqrt(1.5 / n));
}

TEST(DetectorModel, PersistentFlipRunsHaveTheConfiguredLength) {
  DetectorConfig c;
  c.persistent_flip_run = 15.0;
  const DetectorModel det(c);
  std::mt19937_64 rng(4);
  bool s = false;
  int switches = 0;
  int flipped = 0;
  const int n = 60000;
  for (int k = 0; k < n; ++k) {
    const bool next = det.next_flip_state(s, rng);
    switches += next != s ? 1 : 0;
    flipped += next ? 1 : 0;
    s = next;
  }
  // Mean run = n / switches ~ 15; switching is binomial(60000, 1/15): sigma ~ 61 of ~4000.
  EXPECT_NEAR(static_cast<double>(n) / switches, 15.0, 1.0);
  EXPECT_NEAR(static_cast<double>(flipped) / n, 0.5, 0.05);
}

TEST(CameraModel, ProjectionIsHandComputed) {
  CameraConfig c;
  c.position = Vec3::Zero();
  const CameraModel cam(c);
  // A 2 m cube 10 m ahead on the LiDAR x axis, centred at height 0: its near face (x = 9)
  // projects to u = cx +- fx * 1 / 9, v = cy +- fy * 1 / 9.
  Box3 b;
  b.center = Vec3(10, 0, 0);
  b.size = Vec3(2, 2, 2);
  const auto p = cam.project(b);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->first.x1, c.cx - c.fx / 9.0, 1e-9);
  EXPECT_NEAR(p->first.x2, c.cx + c.fx / 9.0, 1e-9);
  EXPECT_NEAR(p->first.y1, c.cy - c.fy / 9.0, 1e-9);
  EXPECT_NEAR(p->first.y2, c.cy + c.fy / 9.0, 1e-9);
  // Behind the camera: nothing.
  b.center = Vec3(-10, 0, 0);
  EXPECT_FALSE(cam.project(b));
  // The io Camera agrees with the model's projection.
  const auto uv = cam.camera().project(cam.camera().T_cam_lidar * Vec3(9, 1, 1));
  ASSERT_TRUE(uv);
  EXPECT_NEAR(uv->x(), c.cx - c.fx / 9.0, 1e-9);  // LiDAR +y (left) is image left
  EXPECT_NEAR(uv->y(), c.cy - c.fy / 9.0, 1e-9);  // LiDAR +z (up) is image up
  EXPECT_EQ(coco_category(ObjectClass::Boat).first, 9);
  EXPECT_EQ(coco_category(ObjectClass::Pedestrian).second, "person");
}

TEST(CameraModel, PixelNoiseAndMissesMatchTheConfig) {
  CameraConfig c;
  c.pixel_noise = 3.0;
  c.miss_probability = 0.2;
  c.false_positives = 0.0;
  const CameraModel cam(c);
  std::mt19937_64 rng(5);
  CameraTruth t;
  t.id = 1;
  t.box = Box2{500, 100, 600, 200};
  t.distance = 10.0;
  t.visible = 1.0;
  int hits = 0;
  double s2 = 0.0;
  const int n = 10000;
  for (int k = 0; k < n; ++k) {
    for (const auto& d : cam.detect(std::span(&t, 1), k, rng)) {
      ++hits;
      s2 += std::pow(d.bbox.x1 - 500, 2) + std::pow(d.bbox.y1 - 100, 2) + std::pow(d.bbox.x2 - 600, 2) +
            std::pow(d.bbox.y2 - 200, 2);
      EXPECT_EQ(d.image_id, k);
      EXPECT_EQ(d.category, "car");
      EXPECT_EQ(d.track_id, 1);  // the object that made the box
    }
  }
  const double p = 0.8 / (1.0 + std::pow(10.0 / 60.0, 4));
  EXPECT_NEAR(static_cast<double>(hits) / n, p, 4.0 * std::sqrt(p * (1 - p) / n));
  EXPECT_NEAR(std::sqrt(s2 / (4.0 * hits)), 3.0, 0.06);
  // False positives belong to no object.
  CameraConfig fc;
  fc.false_positives = 3.0;
  const CameraModel fp_cam(fc);
  std::size_t fps = 0;
  for (int k = 0; k < 20; ++k) {
    for (const auto& d : fp_cam.detect({}, k, rng)) {
      EXPECT_EQ(d.track_id, -1);
      ++fps;
    }
  }
  EXPECT_GT(fps, 0u);
}

}  // namespace
}  // namespace liotrack
