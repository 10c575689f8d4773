#include "liotrack/detection/object_classifier.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace liotrack {
namespace {

// A shape by hand: visible rect l x w at (x, y) with heading h, standing on ground z0.
ClusterShape shape(double x, double y, double h, double l, double w, double height, std::size_t n,
                   double z0 = -1.73, double clearance = 0.2) {
  ClusterShape s;
  s.rect.center = Vec2(x, y);
  s.rect.heading = h;
  s.rect.length = l;
  s.rect.width = w;
  s.ground_z = z0;
  s.bottom_z = z0 + clearance;
  s.top_z = z0 + height;
  s.num_points = n;
  s.lshape = true;
  return s;
}

TEST(ObjectClassifier, ACarAndItsScoreByHand) {
  const ClassifierConfig c;
  // An L of 3.9 x 1.6, 1.5 m high, 100 points, seen from the origin: nothing to complete
  // (3.9 >= complete_length 3.4, 1.6 >= complete_width 1.45).
  const Classification r = classify(shape(10.0, 2.0, 0.1, 3.9, 1.6, 1.5, 100), c);
  ASSERT_EQ(r.cls, ObjectClass::Car);
  // score = exp(-0.5 ((1.5 - 1.5) / 0.375)^2) * 0.5 (min(1, 3.9 / 4.2) + min(1, 1.6 / 1.75)) * min(1, 100 / 45)
  EXPECT_NEAR(r.score, 0.5 * (3.9 / 4.2 + 1.6 / 1.75), 1e-12);
  EXPECT_NEAR(r.box.length(), 3.9, 1e-12);
  EXPECT_NEAR(r.box.width(), 1.6, 1e-12);
  EXPECT_NEAR(r.box.yaw, 0.1, 1e-12);
  EXPECT_NEAR(r.box.center.x(), 10.0, 1e-12);
  EXPECT_NEAR(r.box.center.z(), -1.73 + 0.75, 1e-12);

  // Lower and with few points: height 1.3 and 20 points.
  const Classification low = classify(shape(10.0, 2.0, 0.1, 3.9, 1.6, 1.3, 20), c);
  ASSERT_EQ(low.cls, ObjectClass::Car);
  const double dh = (1.3 - 1.5) / (0.25 * 1.5);
  EXPECT_NEAR(low.score, std::exp(-0.5 * dh * dh) * 0.5 * (3.9 / 4.2 + 1.6 / 1.75) * (20.0 / 45.0), 1e-12);
}

TEST(ObjectClassifier, PedestrianCyclistAndUnknown) {
  const ClassifierConfig c;
  EXPECT_EQ(classify(shape(6.0, 1.0, 0.3, 0.6, 0.4, 1.75, 60, -1.73, 0.05), c).cls, ObjectClass::Pedestrian);
  EXPECT_EQ(classify(shape(6.0, 1.0, 0.3, 1.8, 0.5, 1.7, 60, -1.73, 0.05), c).cls, ObjectClass::Cyclist);
  // Too tall for everything (a wall piece), too long, floating (a canopy), too few points.
  EXPECT_EQ(classify(shape(6.0, 1.0, 0.3, 4.0, 0.3, 2.6, 200), c).cls, ObjectClass::Unknown);
  EXPECT_EQ(classify(shape(6.0, 1.0, 0.3, 9.0, 1.5, 1.5, 200), c).cls, ObjectClass::Unknown);
  EXPECT_EQ(classify(shape(6.0, 1.0, 0.3, 4.0, 1.6, 1.5, 200, -1.73, 1.2), c).cls, ObjectClass::Unknown);
  EXPECT_EQ(classify(shape(6.0, 1.0, 0.3, 4.0, 1.6, 1.5, 10), c).cls, ObjectClass::Unknown);
  const Classification u = classify(shape(6.0, 1.0, 0.3, 4.0, 0.3, 2.6, 200), c);
  EXPECT_EQ(u.score, 0.0);
  EXPECT_NEAR(u.box.length(), 4.0, 1e-12);  // the visible box
  // A disabled rule never fires.
  ClassifierConfig no_car = c;
  no_car.car.enabled = false;
  EXPECT_EQ(classify(shape(10.0, 2.0, 0.1, 3.9, 1.6, 1.5, 100), no_car).cls, ObjectClass::Unknown);
}

// A boat seen by one scan line 2 m above the water (the harbour preset's VLP-16): heights are
// measured above the water plane, not above a ground that is not there.
TEST(ObjectClassifier, BoatOnWater) {
  ClassifierConfig c;
  c.car.enabled = false;
  c.pedestrian.enabled = false;
  c.cyclist.enabled = false;
  c.boat.enabled = true;
  c.boat.max_clearance = 2.5;
  c.water_level = -2.0;
  // Points at z = 0.0 .. 0.2 (2.0 - 2.2 m above the water), 7 m long; the "ground" from the
  // segmentation under it is meaningless (here 1.5 m above the water).
  ClusterShape s = shape(25.0, 10.0, 0.2, 7.0, 0.1, 1.7, 40, -1.7 + 0.0, 1.7);
  s.bottom_z = 0.0;
  s.top_z = 0.2;
  const Classification r = classify(s, c);
  ASSERT_EQ(r.cls, ObjectClass::Boat);
  EXPECT_NEAR(r.box.center.z(), 0.5 * (0.2 - 2.0), 1e-12);  // from the water to the top
  EXPECT_NEAR(r.box.height(), 2.2, 1e-12);
  EXPECT_NEAR(r.box.width(), 3.0, 1e-12);                   // typical width, grown away
  // A 20 m long face is no boat (a pier side, a quay wall).
  s.rect.length = 20.0;
  EXPECT_EQ(classify(s, c).cls, ObjectClass::Unknown);
}

TEST(ObjectClassifier, ValidateNamesTheRuleAndField) {
  ClassifierConfig c;
  EXPECT_NO_THROW(c.validate());
  c.car.max_length = 0.5;  // < min_length
  try {
    c.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "car.max_length");
  }
  c = {};
  c.boat.typical_size = Vec3(8.0, 0.0, 2.0);
  try {
    c.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "boat.typical_size");
  }
  c = {};
  c.water_level = std::nan("");
  EXPECT_THROW(c.validate(), ConfigError);
}

}  // namespace
}  // namespace liotrack
