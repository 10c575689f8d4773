// The classical detector on the simulator's urban and harbour scenes, against frame.objects_gt,
// with the ground-truth poses (sweeps de-skewed to the stamp with the true ego motion, as the
// odometry's de-skew would). Numbers in docs/detection.md, "Results".
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <map>

#include "liotrack/detection/classical_detector.hpp"
#include "liotrack/detection/detection_eval.hpp"
#include "liotrack/sim/simulator.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

// Point i was captured at stamp + time[i] in the sensor frame of that moment.
void deskew(const Simulator& sim, Frame& frame) {
  const SE3 T_stamp_world = sim.T_world_lidar(frame.stamp).inverse();
  for (std::size_t i = 0; i < frame.cloud.size(); ++i) {
    frame.cloud.points[i] = T_stamp_world * sim.T_world_lidar(frame.stamp + frame.cloud.time[i]) * frame.cloud.points[i];
  }
}

// The semantic class most of the non-ground points inside a detection's box have.
Semantic majority_semantic(const Object3D& det, const Frame& frame, const std::vector<std::uint8_t>& ground) {
  std::map<Semantic, int> votes;
  for (std::size_t i = 0; i < frame.cloud.size(); ++i) {
    if (!ground[i] && det.box.contains(frame.cloud.points[i], 0.1)) ++votes[frame.cloud.semantic[i]];
  }
  Semantic best = Semantic::Unknown;
  int most = 0;
  for (const auto& [s, n] : votes) {
    if (n > most) {
      most = n;
      best = s;
    }
  }
  return best;
}

struct SimRun {
  std::map<ObjectClass, DetectionCounts> counts;
  std::size_t frames = 0;
  std::size_t fp_on_structure = 0;  ///< false positives on quay walls, piers, fences, bollards
  std::size_t moving = 0;           ///< care labels moving faster than 0.3 m/s ...
  std::size_t moving_found = 0;     ///< ... and those matched
  GroundCounts ground;
};

SimRun run(SceneKind scene, double duration, const ClassicalDetectorConfig& config, std::vector<ObjectClass> classes,
           double max_range) {
  ScenarioConfig sc = scenario_preset(scene);
  sc.duration = duration;
  sc.threads = 2;
  const Simulator sim(sc);
  ClassicalDetector detector(config);
  DetectionEvalConfig eval;
  eval.max_range = max_range;
  SimRun out;
  for (std::size_t f = 0; f < sim.num_frames(); ++f) {
    Frame frame = sim.frame(f);
    deskew(sim, frame);
    const DetectionResult r = detector.detect(frame.cloud, sim.T_world_lidar(frame.stamp));
    out.ground += evaluate_ground(r.ground, frame.cloud, 40.0);
    std::vector<bool> fp(r.objects.size(), false);
    for (const ObjectClass c : classes) {
      std::vector<ObjectClass> alike;
      if (c == ObjectClass::Car) alike = {ObjectClass::Van, ObjectClass::Truck};
      const DetectionMatches m = evaluate_detections(r.objects, frame.objects_gt, frame.cloud.points, c, alike, eval);
      out.counts[c] += m.counts;
      for (std::size_t d = 0; d < fp.size(); ++d) fp[d] = fp[d] || m.false_positive[d];
      // Moving care labels (the same selection as the evaluation's: class, range, points).
      std::vector<bool> found(frame.objects_gt.size(), false);
      for (const int l : m.label_of) {
        if (l >= 0) found[static_cast<std::size_t>(l)] = true;
      }
      const std::vector<std::size_t> inside = points_in_boxes(frame.cloud.points, frame.objects_gt);
      for (std::size_t k = 0; k < frame.objects_gt.size(); ++k) {
        const Object3D& o = frame.objects_gt[k];
        if (o.cls != c || o.velocity.norm() <= 0.3 || inside[k] < eval.min_points ||
            o.box.center.head<2>().norm() > eval.max_range) {
          continue;
        }
        ++out.moving;
        out.moving_found += found[k];
      }
    }
    for (std::size_t d = 0; d < fp.size(); ++d) {
      if (fp[d] && majority_semantic(r.objects[d], frame, r.ground) == Semantic::Structure) ++out.fp_on_structure;
    }
    ++out.frames;
  }
  return out;
}

// Seconds simulated: `fallback`, or LIOTRACK_DETECTION_SIM_SECONDS for the longer runs of the docs.
double seconds(double fallback) {
  const char* s = std::getenv("LIOTRACK_DETECTION_SIM_SECONDS");
  return s && std::atof(s) > 0.0 ? std::atof(s) : fallback;
}

// LIOTRACK_DETECTION_NO_MEMORY=1: the same run without the background memory (docs), no floors.
bool without_memory() {
  const char* s = std::getenv("LIOTRACK_DETECTION_NO_MEMORY");
  return s && *s == '1';
}

ClassicalDetectorConfig preset(const char* name) {
  ClassicalDetectorConfig c = classical_detector_preset(name);
  c.use_background = !without_memory();
  return c;
}

void print(const char* scene, const SimRun& r) {
  std::printf("[ %s ] %zu frames, ground precision %.4f recall %.4f, structure FP %zu, moving found %zu / %zu\n",
              scene, r.frames, r.ground.precision(), r.ground.recall(), r.fp_on_structure, r.moving_found, r.moving);
  for (const auto& [c, k] : r.counts) {
    std::printf("[ %s ] %s: tp %zu fp %zu fn %zu ignored %zu, recall %.3f precision %.3f\n", scene,
                std::string(to_string(c)).c_str(), k.tp, k.fp, k.fn, k.ignored, k.recall(), k.precision());
  }
}

// Urban, 8 s of HDL-64E at 10 Hz, 30 m. The floors sit below the numbers measured at 8 s
// (docs/detection.md); the first min_age sweeps have no background memory yet.
TEST(DetectionSim, UrbanPerClassRecallAndPrecision) {
  const SimRun r = run(SceneKind::Urban, seconds(8.0), preset("urban"),
                       {ObjectClass::Car, ObjectClass::Pedestrian, ObjectClass::Cyclist}, 30.0);
  print("urban", r);
  if (without_memory()) GTEST_SKIP() << "measurement without the background memory";
  const DetectionCounts& car = r.counts.at(ObjectClass::Car);
  const DetectionCounts& ped = r.counts.at(ObjectClass::Pedestrian);
  const DetectionCounts& cyc = r.counts.at(ObjectClass::Cyclist);
  EXPECT_GT(car.tp + car.fn, 20u);
  EXPECT_GT(ped.tp + ped.fn, 20u);
  EXPECT_GT(cyc.tp + cyc.fn, 20u);
  // Measured at 8 s: car 0.862 / 0.410, pedestrian 0.448 / 0.171, cyclist 0.950 / 0.535.
  EXPECT_GE(car.recall(), 0.80);
  EXPECT_GE(car.precision(), 0.35);
  EXPECT_GE(ped.recall(), 0.40);
  EXPECT_GE(ped.precision(), 0.12);
  EXPECT_GE(cyc.recall(), 0.85);
  EXPECT_GE(cyc.precision(), 0.45);
  EXPECT_GE(r.ground.precision(), 0.95);  // measured 0.969
  EXPECT_GE(r.ground.recall(), 0.995);    // measured 0.9998
  for (const auto& [c, k] : r.counts) {
    RecordProperty(std::string(to_string(c)) + "_recall", std::to_string(k.recall()));
    RecordProperty(std::string(to_string(c)) + "_precision", std::to_string(k.precision()));
  }
}

// Harbour, 30 s of VLP-16 on a rolling vessel, 60 m: boats (moored and moving) are found; the
// quay walls and piers become boats less often than without the memory (2.0 per frame).
TEST(DetectionSim, HarbourBoatsAndStructures) {
  const SimRun r = run(SceneKind::Harbour, seconds(30.0), preset("harbour"), {ObjectClass::Boat}, 60.0);
  print("harbour", r);
  if (without_memory()) GTEST_SKIP() << "measurement without the background memory";
  const DetectionCounts& boat = r.counts.at(ObjectClass::Boat);
  EXPECT_GT(boat.tp + boat.fn, 1000u);
  EXPECT_GT(r.moving, 300u);
  // Measured: 0.571 / 0.785, moving boats 0.652 found, 0.44 false boats on structures per frame
  // (with continuation_max_width 1 m, before issue 12: 0.624 / 0.776, 0.656, 0.54).
  EXPECT_GE(boat.recall(), 0.55);
  EXPECT_GE(boat.precision(), 0.70);
  EXPECT_GE(static_cast<double>(r.moving_found) / static_cast<double>(r.moving), 0.55);
  const double structure_fp_per_frame = static_cast<double>(r.fp_on_structure) / static_cast<double>(r.frames);
  EXPECT_LE(structure_fp_per_frame, 0.65);
  RecordProperty("boat_recall", std::to_string(boat.recall()));
  RecordProperty("boat_precision", std::to_string(boat.precision()));
  RecordProperty("structure_fp_per_frame", std::to_string(structure_fp_per_frame));
}

}  // namespace
}  // namespace liotrack
