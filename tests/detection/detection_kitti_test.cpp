// The classical detector on real data: KITTI tracking sequence 0000 (HDL-64E, 154 sweeps) with
// the OXTS poses, against label_02 (docs/detection.md, "Evaluation" and "Results").
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "liotrack/detection/classical_detector.hpp"
#include "liotrack/detection/detection_eval.hpp"
#include "liotrack/io/kitti_dataset.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

struct KittiRun {
  DetectionCounts car_iou;
  DetectionCounts car_distance;
  DetectionCounts cyclist;
  DetectionCounts pedestrian;
  std::size_t frames = 0;
};

KittiRun run_sequence_0000(const std::filesystem::path& dir, const ClassicalDetectorConfig& config) {
  const KittiTrackingDataset data(dir, "0000");
  ClassicalDetector detector(config);
  DetectionEvalConfig iou;  // BEV IoU >= 0.3, 30 m, >= 1 point in the box
  DetectionEvalConfig distance;
  distance.criterion = MatchCriterion::CenterDistance;  // <= 1.5 m
  const ObjectClass alike[] = {ObjectClass::Van, ObjectClass::Truck};
  KittiRun run;
  for (std::size_t f = 0; f < data.size(); ++f) {
    const Frame frame = data.frame(f);
    const DetectionResult r = detector.detect(frame.cloud, frame.T_world_lidar_gt);
    run.car_iou += evaluate_detections(r.objects, frame.objects_gt, frame.cloud.points, ObjectClass::Car, alike, iou,
                                       data.calibration().camera).counts;
    run.car_distance += evaluate_detections(r.objects, frame.objects_gt, frame.cloud.points, ObjectClass::Car, alike,
                                            distance, data.calibration().camera).counts;
    run.cyclist += evaluate_detections(r.objects, frame.objects_gt, frame.cloud.points, ObjectClass::Cyclist, {},
                                       distance, data.calibration().camera).counts;
    run.pedestrian += evaluate_detections(r.objects, frame.objects_gt, frame.cloud.points, ObjectClass::Pedestrian, {},
                                          distance, data.calibration().camera).counts;
    ++run.frames;
  }
  return run;
}

// The floors: Car recall >= 80 % and precision >= 70 % within 30 m. Measured (docs):
// 0.870 / 0.833 by BEV IoU, 0.865 / 0.833 by centre distance.
TEST(DetectionKitti, Sequence0000CarRecallAndPrecision) {
  LIOTRACK_REQUIRE_KITTI(dir);
  ClassicalDetectorConfig config = classical_detector_preset("urban");
  // LIOTRACK_DETECTION_NO_MEMORY=1: without the background memory (docs), no floors.
  const char* no_memory = std::getenv("LIOTRACK_DETECTION_NO_MEMORY");
  config.use_background = !(no_memory && *no_memory == '1');
  const KittiRun run = run_sequence_0000(dir, config);
  for (const auto& [name, k] : {std::pair{"Car (BEV IoU >= 0.3)", run.car_iou}, std::pair{"Car (centre <= 1.5 m)", run.car_distance},
                                std::pair{"Cyclist (centre <= 1.5 m)", run.cyclist},
                                std::pair{"Pedestrian (centre <= 1.5 m)", run.pedestrian}}) {
    std::printf("[ kitti 0000 ] %s: tp %zu fp %zu fn %zu ignored %zu, recall %.3f precision %.3f\n", name, k.tp, k.fp,
                k.fn, k.ignored, k.recall(), k.precision());
  }
  if (!config.use_background) GTEST_SKIP() << "measurement without the background memory";
  EXPECT_EQ(run.frames, 154u);
  EXPECT_EQ(run.car_iou.tp + run.car_iou.fn, 230u);  // labelled cars with points within 30 m
  EXPECT_GE(run.car_iou.recall(), 0.80);
  EXPECT_GE(run.car_iou.precision(), 0.70);
  EXPECT_GE(run.car_distance.recall(), 0.80);
  EXPECT_GE(run.car_distance.precision(), 0.70);
  RecordProperty("car_recall_iou", std::to_string(run.car_iou.recall()));
  RecordProperty("car_precision_iou", std::to_string(run.car_iou.precision()));
}

}  // namespace
}  // namespace liotrack
