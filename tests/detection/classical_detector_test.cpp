#include "liotrack/detection/classical_detector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <string>

#include "detection/synthetic_scene.hpp"
#include "liotrack/geometry/overlap.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

using testing::SceneBox;
using testing::SyntheticScene;

constexpr double kGround = -1.73;

Box3 on_ground(double x, double y, double yaw, const Vec3& size) {
  return Box3{Vec3(x, y, kGround + 0.5 * size.z()), size, yaw};
}

// A street: a car, a pedestrian and a 20 m building wall.
SyntheticScene street() {
  SyntheticScene s;
  s.boxes.push_back({on_ground(12.0, -3.0, 0.2, Vec3(4.3, 1.8, 1.5)), Semantic::Vehicle});
  s.boxes.push_back({on_ground(8.0, 4.0, 0.0, Vec3(0.6, 0.5, 1.75)), Semantic::Pedestrian});
  s.boxes.push_back({on_ground(18.0, 12.0, 0.0, Vec3(20.0, 0.3, 6.0)), Semantic::Building});
  return s;
}

std::vector<const Object3D*> of_class(const DetectionResult& r, ObjectClass c) {
  std::vector<const Object3D*> out;
  for (const Object3D& o : r.objects) {
    if (o.cls == c) out.push_back(&o);
  }
  return out;
}

TEST(ClassicalDetector, FindsTheCarAndThePedestrianButNotTheWall) {
  const SyntheticScene scene = street();
  const PointCloud sweep = testing::cast_sweep(scene, testing::hdl64_like(), testing::rng());
  ClassicalDetector detector(ClassicalDetectorConfig{});
  const DetectionResult r = detector.detect(sweep);
  ASSERT_EQ(r.ground.size(), sweep.size());
  ASSERT_EQ(r.background.size(), sweep.size());
  EXPECT_EQ(std::count(r.background.begin(), r.background.end(), 1), 0);  // no pose, no memory
  const auto cars = of_class(r, ObjectClass::Car);
  const auto peds = of_class(r, ObjectClass::Pedestrian);
  ASSERT_EQ(cars.size(), 1u);
  ASSERT_EQ(peds.size(), 1u);
  EXPECT_EQ(r.objects.size(), 2u);  // the wall gives nothing
  const Box3& car = scene.boxes[0].box;
  EXPECT_GE(iou_bev(cars[0]->box, car), 0.7);
  EXPECT_LE(std::abs(angle_diff_mod_pi(cars[0]->box.yaw, car.yaw)), 2.0 * kDeg);
  EXPECT_NEAR(cars[0]->box.center.z(), car.center.z(), 0.1);
  EXPECT_LT((peds[0]->box.center.head<2>() - scene.boxes[1].box.center.head<2>()).norm(), 0.3);
  for (const Object3D& o : r.objects) {
    EXPECT_EQ(o.id, -1);
    EXPECT_EQ(o.frame, 0);
    EXPECT_GT(o.score, 0.0);
    EXPECT_LE(o.score, 1.0);
  }
  EXPECT_GT(r.timing.total, 0.0);
  EXPECT_GE(r.timing.total + 1e-9, r.timing.ground + r.timing.clustering + r.timing.boxes);
  EXPECT_EQ(detector.detect(sweep).objects.front().frame, 1);  // the sweep counter
}

// The same street seen from a vessel rolled by 3 degrees and pitched by -2: with the pose and
// level_with_pose the boxes, taken back into the levelled frame, are those of the level sweep.
TEST(ClassicalDetector, LevelsASweepWithThePose) {
  const SyntheticScene scene = street();
  const PointCloud level = testing::cast_sweep(scene, testing::hdl64_like(), testing::rng());
  const SE3 T_world_lidar(SO3::from_rpy(3.0 * kDeg, -2.0 * kDeg, 0.0), Vec3::Zero());
  PointCloud tilted = level;
  for (Vec3& p : tilted.points) p = T_world_lidar.inverse() * p;
  ClassicalDetectorConfig config;
  config.level_with_pose = true;
  config.use_background = false;
  ClassicalDetector a(config);
  ClassicalDetector b(config);
  const DetectionResult ra = a.detect(level);
  const DetectionResult rb = b.detect(tilted, T_world_lidar);
  ASSERT_EQ(ra.objects.size(), rb.objects.size());
  for (std::size_t k = 0; k < ra.objects.size(); ++k) {
    const Box3 back = rb.objects[k].box.transformed(T_world_lidar);
    EXPECT_EQ(ra.objects[k].cls, rb.objects[k].cls);
    EXPECT_LT((back.center - ra.objects[k].box.center).norm(), 0.05);
    EXPECT_LE(std::abs(angle_diff_mod_pi(back.yaw, ra.objects[k].box.yaw)), 1.0 * kDeg);
  }
  // The levelled sweep equals the level one up to rounding: the ground masks agree.
  std::size_t same = 0;
  for (std::size_t i = 0; i < ra.ground.size(); ++i) same += ra.ground[i] == rb.ground[i];
  EXPECT_GE(static_cast<double>(same), 0.9999 * static_cast<double>(ra.ground.size()));
}

TEST(ClassicalDetector, EmptyAllGroundAndNaNSweeps) {
  ClassicalDetector detector(ClassicalDetectorConfig{});
  const DetectionResult empty = detector.detect(PointCloud{}, SE3());
  EXPECT_TRUE(empty.objects.empty());
  EXPECT_TRUE(empty.ground.empty());

  const PointCloud flat = testing::cast_sweep(SyntheticScene{}, testing::hdl64_like(), testing::rng());
  const DetectionResult all = detector.detect(flat, SE3());
  EXPECT_TRUE(all.objects.empty());
  EXPECT_EQ(all.num_candidates, 0u);

  PointCloud nans;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  nans.points.assign(5000, Vec3(nan, nan, nan));
  const DetectionResult n = detector.detect(nans, SE3());
  EXPECT_TRUE(n.objects.empty());
  ASSERT_EQ(n.ground.size(), 5000u);
  EXPECT_EQ(std::count(n.ground.begin(), n.ground.end(), 1), 0);
  EXPECT_EQ(std::count(n.background.begin(), n.background.end(), 1), 0);

  EXPECT_THROW((void)detector.detect(flat, SE3(SO3(), Vec3(nan, 0.0, 0.0))), std::invalid_argument);
}

// A static sensor watching a wall (seen up to 2.25 m above the ground at 15 m: the top beam is
// at +2 deg) and a car that drives in and parks in front of it (0.75 m away): from sweep
// min_age on the wall is background, the car is detected whenever it is in view and none of
// its points is background.
TEST(ClassicalDetector, BackgroundWallAndAParkingCar) {
  ClassicalDetectorConfig config;
  ClassicalDetector detector(config);
  const testing::ScanPattern scan = testing::hdl64_like(600);
  const SE3 T_world_lidar(SO3::rot_z(0.4), Vec3(100.0, 50.0, 1.73));  // anywhere in the world
  for (int sweep = 0; sweep < 16; ++sweep) {
    SyntheticScene scene;
    scene.boxes.push_back({on_ground(15.0, 0.0, 0.5 * std::numbers::pi, Vec3(12.0, 0.3, 5.0)), Semantic::Building});
    const double y = sweep < 8 ? -12.0 + 1.5 * sweep : 0.0;  // drives along +y, parked from sweep 8
    scene.boxes.push_back({on_ground(13.2, y, 0.5 * std::numbers::pi, Vec3(4.2, 1.8, 1.5)), Semantic::Vehicle});
    const PointCloud sweep_cloud = testing::cast_sweep(scene, scan, testing::rng());
    const DetectionResult r = detector.detect(sweep_cloud, T_world_lidar);
    std::size_t wall = 0;
    std::size_t wall_bg = 0;
    std::size_t car_bg = 0;
    for (std::size_t i = 0; i < sweep_cloud.size(); ++i) {
      if (r.ground[i]) continue;
      // The wall outside the parked car's shadow (the shadowed columns show only the band above
      // the roof, too short a run to be tall).
      if (sweep_cloud.label[i] == 1 && sweep_cloud.points[i].z() > kGround + 0.3 && std::abs(sweep_cloud.points[i].y()) > 3.0) {
        ++wall;
        wall_bg += r.background[i];
      }
      if (sweep_cloud.label[i] == 2) car_bg += r.background[i];
    }
    EXPECT_EQ(car_bg, 0u) << "sweep " << sweep;
    if (sweep >= config.background.min_age) {
      EXPECT_GE(static_cast<double>(wall_bg), 0.95 * static_cast<double>(wall)) << "sweep " << sweep;
    } else {
      EXPECT_EQ(wall_bg, 0u) << "sweep " << sweep;
    }
    if (std::abs(y) < 6.0) {
      const auto cars = of_class(r, ObjectClass::Car);
      ASSERT_EQ(cars.size(), 1u) << "sweep " << sweep;
      EXPECT_GE(iou_bev(cars[0]->box, scene.boxes[1].box), 0.5) << "sweep " << sweep;
    }
  }
  EXPECT_GT(detector.memory().num_voxels(), 0u);
  detector.reset();
  EXPECT_EQ(detector.memory().num_voxels(), 0u);
}

// Harbour preset with max_static_fraction 0.8: a pier head (a 7 m x 4 m slab 1.2 m above the water,
// boat-sized) is a Boat while it is new, and is dropped as static once its voxels are long-lived;
// a boat passing 3 m off it at 3 m/s is detected in every sweep. With the rule off the pier
// head stays a Boat.
TEST(ClassicalDetector, StaticPierHeadIsDroppedAPassingBoatIsKept) {
  constexpr double kWater = -2.0;  // the harbour preset: sensor 2 m above the water
  testing::ScanPattern vlp16;
  for (int k = 0; k < 16; ++k) vlp16.elevations.push_back(-15.0 + 2.0 * k);
  vlp16.columns = 1800;
  const SE3 T_world_lidar(SO3::rot_z(-0.3), Vec3(40.0, -38.0, 0.0));
  for (const double fraction : {0.8, 1.0}) {
    ClassicalDetectorConfig config = classical_detector_preset("harbour");
    config.max_static_fraction = fraction;
    ClassicalDetector detector(config);
    const Box3 pier{Vec3(14.0, 6.0, kWater + 0.5 * (1.2 - 4.0)), Vec3(7.0, 4.0, 5.2), 0.0};  // 4 m into the water
    for (int sweep = 0; sweep < 16; ++sweep) {
      SyntheticScene scene;
      scene.ground = [](double, double) { return kWater; };
      scene.boxes.push_back({pier, Semantic::Structure});
      const Box3 boat{Vec3(4.0 + 0.3 * sweep, 6.0 - 3.0 - 3.5 - 1.5, kWater + 0.5 * 2.5 - 0.4), Vec3(8.0, 3.0, 2.5), 0.0};
      scene.boxes.push_back({boat, Semantic::Boat});
      const PointCloud cloud = testing::cast_sweep(scene, vlp16, testing::rng());
      const DetectionResult r = detector.detect(cloud, T_world_lidar);
      bool pier_found = false;
      bool boat_found = false;
      for (const Object3D& o : r.objects) {
        ASSERT_EQ(o.cls, ObjectClass::Boat);
        pier_found = pier_found || iou_bev(o.box, pier) > 0.3;
        boat_found = boat_found || iou_bev(o.box, boat) > 0.3;
      }
      EXPECT_TRUE(boat_found) << "fraction " << fraction << " sweep " << sweep;
      if (sweep < config.background.min_age) {
        EXPECT_TRUE(pier_found) << "fraction " << fraction << " sweep " << sweep;  // new: not yet long-lived
      } else if (fraction < 1.0) {
        EXPECT_FALSE(pier_found) << "sweep " << sweep;
        EXPECT_GE(r.num_static, 1u) << "sweep " << sweep;
      } else {
        EXPECT_TRUE(pier_found) << "rule off, sweep " << sweep;
        EXPECT_EQ(r.num_static, 0u);
      }
    }
  }
}

struct NameCollector {
  std::set<std::string> names;
  std::string prefix;
  template <class T, class... Rest>
  void operator()(const char* name, T& value, const char*, Rest&&...) {
    if constexpr (requires { value.template fields<NameCollector>(*this); }) {
      NameCollector inner{{}, prefix + name + "."};
      value.fields(inner);
      names.insert(inner.names.begin(), inner.names.end());
    } else {
      names.insert(prefix + name);
    }
  }
};

TEST(ClassicalDetectorConfig, ValidationPresetsAndFields) {
  ClassicalDetectorConfig c;
  EXPECT_NO_THROW(c.validate());
  c.ground.max_tilt = 95.0;
  try {
    ClassicalDetector d(c);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "ground.max_tilt");
  }
  c = {};
  c.classifier.car.min_points = 0;
  try {
    c.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "classifier.car.min_points");
  }
  c = {};
  c.clustering.tolerance = -1.0;
  EXPECT_THROW(c.validate(), ConfigError);
  c = {};
  c.max_range = 0.0;
  EXPECT_THROW(c.validate(), ConfigError);

  EXPECT_NO_THROW(classical_detector_preset("urban").validate());
  const ClassicalDetectorConfig h = classical_detector_preset("harbour");
  EXPECT_NO_THROW(h.validate());
  EXPECT_TRUE(h.classifier.boat.enabled);
  EXPECT_FALSE(h.classifier.car.enabled);
  EXPECT_TRUE(h.level_with_pose);
  EXPECT_THROW((void)classical_detector_preset("moon"), ConfigError);
  EXPECT_EQ(classical_detector_preset("urban").max_static_fraction, 1.0);  // off: parked cars stay
  EXPECT_EQ(h.max_static_fraction, 1.0);  // off: moored boats stay (docs/detection.md)
  c = {};
  c.max_static_fraction = -0.1;
  try {
    c.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "max_static_fraction");
  }

  NameCollector names;
  ClassicalDetectorConfig all;
  all.fields(names);
  for (const char* n : {"ground.max_tilt", "ground.zone_sectors", "background.tall_height", "clustering.tolerance",
                        "box.lshape.angle_step", "classifier.car.max_height", "classifier.boat.surface",
                        "classifier.water_level", "max_point_height", "background_fraction", "continuation_length",
                        "level_with_pose", "max_static_fraction", "min_score"}) {
    EXPECT_TRUE(names.names.count(n)) << n;
  }
}

}  // namespace
}  // namespace liotrack
