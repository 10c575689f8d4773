// Simulator frames: per-point labels agree with the objects' boxes at the points' own times,
// ground truth and detections are consistent, the same seed gives the same output whatever
// the thread count, and one sensor's settings do not change another's output.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "liotrack/sim/sim_dataset.hpp"
#include "liotrack/sim/simulator.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

ScenarioConfig short_urban(double duration = 8.0) {
  ScenarioConfig c = scenario_preset(SceneKind::Urban);
  c.duration = duration;
  return c;
}

bool is_dynamic_class(Semantic s) {
  return s == Semantic::Vehicle || s == Semantic::Pedestrian || s == Semantic::Cyclist || s == Semantic::Boat ||
         s == Semantic::Buoy;
}

void expect_labels_match_boxes(const Simulator& sim, std::size_t i, double margin) {
  const Frame f = sim.frame(i);
  const World& w = sim.world();
  ASSERT_TRUE(f.cloud.has_label() && f.cloud.has_semantic() && f.cloud.has_time() && f.cloud.has_ring());
  f.cloud.check_consistent();
  std::size_t dynamic = 0;
  for (std::size_t k = 0; k < f.cloud.size(); ++k) {
    const double t = f.stamp + static_cast<double>(f.cloud.time[k]);
    const Vec3 p = sim.T_world_lidar(t) * f.cloud.points[k];
    const int label = f.cloud.label[k];
    if (label != kStaticLabel) {
      ++dynamic;
      ASSERT_GE(label, 1);
      ASSERT_LE(static_cast<std::size_t>(label), w.actors.size());
      const Actor& a = w.actors[static_cast<std::size_t>(label - 1)];
      EXPECT_FALSE(a.parked);
      EXPECT_TRUE(is_dynamic_class(f.cloud.semantic[k]));
      const ActorState s = a.state(t, w.scene);
      ASSERT_TRUE(s.active);
      // `margin`: 6 sigma of the range noise (or float rounding without noise).
      EXPECT_TRUE(a.box(s).contains(p, margin)) << "frame " << i << " point " << k << " label " << label;
    } else {
      EXPECT_FALSE(is_dynamic_class(f.cloud.semantic[k]));
      // Not inside any moving object at its time (shrunk by the noise margin, and without its
      // bottom 0.25 m, where sloped and bumpy ground rises into the upright box).
      for (const auto& pa : w.dynamic_at(t)) {
        Box3 inner = pa.actor->box(pa.state);
        inner.center.z() += 0.125;
        inner.size.z() -= 0.25;
        ASSERT_FALSE(inner.contains(p, -margin)) << "static point inside object " << pa.actor->id;
      }
    }
  }
  // Parked objects' points are static with their own class.
  for (const auto& o : f.objects_gt) EXPECT_GE(o.id, 1);
  ::testing::Test::RecordProperty("dynamic_points_frame_" + std::to_string(i), static_cast<int>(dynamic));
}

TEST(Simulator, PointLabelsAgreeWithBoxMembership) {
  // Without range noise every labelled point lies on its object's box (to float rounding).
  ScenarioConfig c = short_urban();
  c.lidar.range_noise = 0.0;
  const Simulator sim(c);
  int with_dynamic = 0;
  for (const std::size_t i : {5u, 30u, 55u, 79u}) {
    expect_labels_match_boxes(sim, i, 1e-3);
    const Frame f = sim.frame(i);
    for (const auto l : f.cloud.label) {
      if (l != kStaticLabel) {
        ++with_dynamic;
        break;
      }
    }
  }
  EXPECT_GE(with_dynamic, 2);  // the check is not vacuous
}

TEST(Simulator, IntersectionLabelsAgreeWithBoxMembership) {
  ScenarioConfig c = scenario_preset(SceneKind::Intersection);
  c.duration = 20.0;
  c.ego_stop_duration = 12.0;
  const Simulator sim(c);
  expect_labels_match_boxes(sim, 60, 0.12);  // 2 cm range noise: 6 sigma
  // Waiting at the intersection, a large share of the sweep hits moving objects.
  std::size_t dynamic = 0;
  const Frame f = sim.frame(60);
  for (const auto l : f.cloud.label) dynamic += l != kStaticLabel ? 1 : 0;
  EXPECT_GT(static_cast<double>(dynamic) / f.cloud.size(), 0.03);
}

TEST(Simulator, FrameContentsAndTiming) {
  const Simulator sim(short_urban(3.0));
  ASSERT_EQ(sim.num_frames(), 30u);
  std::size_t imu = 0;
  std::size_t gnss = 0;
  for (std::size_t i = 0; i < sim.num_frames(); i += 7) {
    const Frame f = sim.frame(i);
    EXPECT_DOUBLE_EQ(f.stamp, (i + 1) / 10.0);
    ASSERT_TRUE(f.T_world_lidar_gt);
    EXPECT_NEAR((f.T_world_lidar_gt->translation() - sim.T_world_lidar(f.stamp).translation()).norm(), 0.0, 1e-12);
    for (const auto& s : f.imu) {
      EXPECT_GT(s.t, f.stamp - 0.1 - 1e-9);
      EXPECT_LE(s.t, f.stamp);
    }
    imu += f.imu.size();
    gnss += f.gnss.size();
    // Ground truth: ids, boxes in the LiDAR frame within the GT range.
    for (const auto& o : f.objects_gt) {
      EXPECT_LE(o.box.center.norm(), sim.config().gt_range);
      const Actor& a = sim.world().actors[static_cast<std::size_t>(o.id - 1)];
      const ActorState s = a.state(f.stamp, sim.world().scene);
      const Box3 world_box = o.box.transformed(*f.T_world_lidar_gt);
      EXPECT_NEAR((world_box.center - a.box(s).center).norm(), 0.0, 1e-9);
    }
  }
  // 100 Hz: 10 samples a frame, 5 frames visited; frame 0 also holds the sample at t = 0.
  EXPECT_EQ(imu, 5u * 10u + 1u);
  EXPECT_EQ(gnss, 5u + 1u);
  EXPECT_THROW((void)sim.frame(30), std::out_of_range);
}

TEST(Simulator, PersistentFlipsHitSomeParkedCars) {
  ScenarioConfig c = short_urban(10.0);
  c.detector.persistent_flip_fraction = 0.5;
  const Simulator sim(c);
  int persistent = 0;
  int parked_cars = 0;
  for (const auto& a : sim.world().actors) {
    if (a.parked && (a.cls == ObjectClass::Car || a.cls == ObjectClass::Van)) {
      ++parked_cars;
      persistent += a.persistent_flip ? 1 : 0;
    }
    if (!a.parked) {
      EXPECT_FALSE(a.persistent_flip);
    }
  }
  ASSERT_GT(parked_cars, 20);
  // Binomial(n, 0.5): within 4 sigma.
  EXPECT_NEAR(static_cast<double>(persistent) / parked_cars, 0.5, 4.0 * 0.5 / std::sqrt(parked_cars));
}

TEST(Simulator, DeterministicPerSeedAndThreadCount) {
  ScenarioConfig c = short_urban(2.0);
  c.threads = 1;
  const Simulator a(c);
  c.threads = 2;
  const Simulator b(c);
  for (const std::size_t i : {3u, 17u}) {
    const Frame fa = a.frame(i);
    const Frame fb = b.frame(i);
    ASSERT_EQ(fa.cloud.size(), fb.cloud.size());
    EXPECT_TRUE(fa.cloud.points == fb.cloud.points);
    EXPECT_TRUE(fa.cloud.intensity == fb.cloud.intensity);
    EXPECT_TRUE(fa.cloud.label == fb.cloud.label);
    ASSERT_EQ(fa.detections.size(), fb.detections.size());
    for (std::size_t k = 0; k < fa.detections.size(); ++k) {
      EXPECT_EQ(fa.detections[k].box.center, fb.detections[k].box.center);
    }
  }
  c.seed = 2;
  const Simulator other(c);
  EXPECT_FALSE(other.frame(3).cloud.points == a.frame(3).cloud.points);
}

TEST(Simulator, ChangingOneSensorLeavesTheOthersUnchanged) {
  ScenarioConfig c = short_urban(2.0);
  const Simulator a(c);
  c.lidar.range_noise = 0.05;
  c.lidar.dropout = 0.2;
  c.camera.pixel_noise = 9.0;
  const Simulator b(c);
  EXPECT_EQ(a.imu().size(), b.imu().size());
  for (std::size_t k = 0; k < a.imu().size(); ++k) EXPECT_EQ(a.imu()[k].acc, b.imu()[k].acc);
  const Frame fa = a.frame(10);
  const Frame fb = b.frame(10);
  ASSERT_EQ(fa.detections.size(), fb.detections.size());
  for (std::size_t k = 0; k < fa.detections.size(); ++k) EXPECT_EQ(fa.detections[k].box.center, fb.detections[k].box.center);
  EXPECT_NE(fa.cloud.size(), fb.cloud.size());
}

TEST(SimDataset, ServesTheSimulatorsFrames) {
  auto sim = std::make_shared<const Simulator>(short_urban(1.0));
  const SimDataset streamed(sim);
  EXPECT_EQ(streamed.size(), 10u);
  EXPECT_TRUE(streamed.info().has_imu && streamed.info().has_point_labels && streamed.info().has_gt_poses);
  EXPECT_TRUE(streamed.calibration().camera.has_value());
  const SimDataset rendered(simulate(short_urban(1.0)));
  ASSERT_EQ(rendered.size(), 10u);
  for (const std::size_t i : {0u, 9u}) {
    EXPECT_TRUE(rendered.frame(i).cloud.points == streamed.frame(i).cloud.points);
    EXPECT_EQ(rendered.frame(i).objects_gt.size(), streamed.frame(i).objects_gt.size());
  }
  EXPECT_THROW((void)rendered.frame(10), std::out_of_range);
  ASSERT_NE(rendered.sequence(), nullptr);
  EXPECT_EQ(rendered.sequence()->gt_lidar.size(), 10u);
}

}  // namespace
}  // namespace liotrack
