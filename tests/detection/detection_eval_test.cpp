#include "liotrack/detection/detection_eval.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

namespace liotrack {
namespace {

Object3D object(ObjectClass cls, double x, double y, double score = 1.0, double yaw = 0.0, Vec3 size = Vec3(4.0, 1.8, 1.5)) {
  Object3D o;
  o.cls = cls;
  o.box = Box3{Vec3(x, y, -1.0), size, yaw};
  o.score = score;
  return o;
}

// Points filling a box on a 0.25 m grid (its interior), so that labels have points.
std::vector<Vec3> fill(const Box3& b) {
  std::vector<Vec3> out;
  for (double x = -0.4; x <= 0.4; x += 0.2) {
    for (double y = -0.4; y <= 0.4; y += 0.2) {
      out.push_back(b.pose() * Vec3(x * b.length(), y * b.width(), 0.0));
    }
  }
  return out;  // 25 points
}

TEST(DetectionEval, CountsByHand) {
  std::vector<Object3D> labels{
      object(ObjectClass::Car, 10.0, 0.0),   // 0: care, matched by detection 0
      object(ObjectClass::Car, 20.0, 5.0),   // 1: care, missed (FN)
      object(ObjectClass::Car, 25.0, -5.0),  // 2: no points (fully occluded): ignore
      object(ObjectClass::Van, 15.0, -8.0),  // 3: equivalent class: ignore
      object(ObjectClass::Car, 45.0, 0.0),   // 4: beyond 30 m: ignore
      object(ObjectClass::Pedestrian, 5.0, 3.0, 1.0, 0.0, Vec3(0.6, 0.6, 1.7)),  // 5: other class
  };
  std::vector<Vec3> cloud;
  for (const int k : {0, 1, 3, 4}) {
    const auto pts = fill(labels[static_cast<std::size_t>(k)].box);
    cloud.insert(cloud.end(), pts.begin(), pts.end());
  }
  std::vector<Object3D> dets{
      object(ObjectClass::Car, 10.3, 0.2, 0.9),         // 0: TP
      object(ObjectClass::Car, 25.2, -5.0, 0.8),        // 1: on the label without points: ignored
      object(ObjectClass::Car, 15.0, -8.2, 0.7),        // 2: on the van: ignored
      object(ObjectClass::Car, 44.0, 0.5, 0.6),         // 3: beyond 30 m: ignored
      object(ObjectClass::Car, 0.0, -15.0, 0.5),        // 4: nothing there: FP
      object(ObjectClass::Car, 10.0, 0.1, 0.4),         // 5: second detection of label 0: FP
      object(ObjectClass::Pedestrian, 5.0, 3.0, 0.9),   // 6: another class: not counted
  };
  const ObjectClass eq[] = {ObjectClass::Van, ObjectClass::Truck};
  const DetectionMatches m = evaluate_detections(dets, labels, cloud, ObjectClass::Car, eq, DetectionEvalConfig{});
  EXPECT_EQ(m.counts.tp, 1u);
  EXPECT_EQ(m.counts.fn, 1u);
  EXPECT_EQ(m.counts.fp, 2u);
  EXPECT_EQ(m.counts.ignored, 3u);
  EXPECT_EQ(m.label_of, (std::vector<int>{0, -1, -1, -1, -1, -1, -1}));
  EXPECT_EQ(m.false_positive, (std::vector<bool>{false, false, false, false, true, true, false}));
  EXPECT_DOUBLE_EQ(m.counts.recall(), 0.5);
  EXPECT_DOUBLE_EQ(m.counts.precision(), 1.0 / 3.0);

  // Without the van as an equivalent class, detection 2 is a false positive.
  const DetectionMatches strict = evaluate_detections(dets, labels, cloud, ObjectClass::Car, {}, DetectionEvalConfig{});
  EXPECT_EQ(strict.counts.fp, 3u);
}

// Greedy in score order: the higher-scored detection takes the label even if a lower-scored
// one overlaps it more.
TEST(DetectionEval, ScoreOrderAndCriteria) {
  const std::vector<Object3D> labels{object(ObjectClass::Car, 10.0, 0.0)};
  const std::vector<Vec3> cloud = fill(labels[0].box);
  const std::vector<Object3D> dets{object(ObjectClass::Car, 11.0, 0.0, 0.3), object(ObjectClass::Car, 10.0, 0.0, 0.9)};
  const DetectionMatches m = evaluate_detections(dets, labels, cloud, ObjectClass::Car, {}, DetectionEvalConfig{});
  EXPECT_EQ(m.label_of, (std::vector<int>{-1, 0}));
  EXPECT_EQ(m.counts.fp, 1u);

  // Offset 1.2 m along x: BEV IoU = 2.8 / 5.2 = 0.538 (>= 0.3), centre distance 1.2 (<= 1.5).
  // Offset 1.0 m across (y): IoU = 0.8 / 2.8 = 0.286 (< 0.3) but the centres are 1 m apart.
  const std::vector<Object3D> across{object(ObjectClass::Car, 10.0, 1.0)};
  DetectionEvalConfig iou;
  DetectionEvalConfig dist;
  dist.criterion = MatchCriterion::CenterDistance;
  EXPECT_EQ(evaluate_detections(across, labels, cloud, ObjectClass::Car, {}, iou).counts.tp, 0u);
  EXPECT_EQ(evaluate_detections(across, labels, cloud, ObjectClass::Car, {}, dist).counts.tp, 1u);
  const std::vector<Object3D> along{object(ObjectClass::Car, 11.2, 0.0)};
  EXPECT_EQ(evaluate_detections(along, labels, cloud, ObjectClass::Car, {}, iou).counts.tp, 1u);
  const std::vector<Object3D> far{object(ObjectClass::Car, 11.6, 0.0)};
  EXPECT_EQ(evaluate_detections(far, labels, cloud, ObjectClass::Car, {}, dist).counts.tp, 0u);
  // min_points: the label has 25 points.
  DetectionEvalConfig many = iou;
  many.min_points = 26;
  const DetectionMatches none = evaluate_detections(dets, labels, cloud, ObjectClass::Car, {}, many);
  EXPECT_EQ(none.counts.tp + none.counts.fn + none.counts.fp, 0u);
  EXPECT_EQ(none.counts.ignored, 2u);
}

// With a camera: detections outside the image, and inside DontCare boxes, are ignored.
TEST(DetectionEval, CameraFieldOfViewAndDontCare) {
  Camera cam;  // looks along LiDAR x: camera z = LiDAR x, camera x = -LiDAR y, camera y = -LiDAR z
  cam.P << 500.0, 0.0, 600.0, 0.0, 0.0, 500.0, 180.0, 0.0, 0.0, 0.0, 1.0, 0.0;
  Mat3 R;
  R << 0.0, -1.0, 0.0, 0.0, 0.0, -1.0, 1.0, 0.0, 0.0;
  cam.T_cam_lidar = SE3(SO3::from_matrix(R), Vec3::Zero());
  cam.width = 1200;
  cam.height = 360;
  Object3D dont_care;
  dont_care.cls = ObjectClass::DontCare;
  dont_care.image_box = Box2{700.0, 100.0, 900.0, 300.0};
  const std::vector<Object3D> labels{dont_care};
  const std::vector<Object3D> dets{
      object(ObjectClass::Car, -10.0, 0.0),  // behind the camera
      object(ObjectClass::Car, 10.0, 15.0),  // u = 600 - 500 * 1.5 < 0: left of the image
      object(ObjectClass::Car, 20.0, -6.0),  // u = 600 + 500 * 0.3 = 750, v = 180 + 500 * 0.05 = 205: in the DontCare box
      object(ObjectClass::Car, 20.0, 2.0),   // u = 550: in the image, nothing there: FP
  };
  const DetectionMatches m = evaluate_detections(dets, labels, {}, ObjectClass::Car, {}, DetectionEvalConfig{}, cam);
  EXPECT_EQ(m.counts.ignored, 3u);
  EXPECT_EQ(m.counts.fp, 1u);
  EXPECT_TRUE(m.false_positive[3]);
  // Without the camera all four are false positives.
  EXPECT_EQ(evaluate_detections(dets, labels, {}, ObjectClass::Car, {}, DetectionEvalConfig{}).counts.fp, 4u);
}

TEST(DetectionEval, PointsInBoxesByHand) {
  const std::vector<Object3D> boxes{object(ObjectClass::Car, 0.0, 0.0, 1.0, 0.5), object(ObjectClass::Car, 100.0, 0.0)};
  std::vector<Vec3> pts{Vec3(0.0, 0.0, -1.0), Vec3(1.5 * std::cos(0.5), 1.5 * std::sin(0.5), -1.0),
                        Vec3(2.5 * std::cos(0.5), 2.5 * std::sin(0.5), -1.0), Vec3(0.0, 0.0, 0.0),
                        Vec3(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0)};
  // Inside: the centre and 1.5 m along the heading; outside: 2.5 m along it (> 2.0), 1 m up (> 0.75).
  EXPECT_EQ(points_in_boxes(pts, boxes), (std::vector<std::size_t>{2, 0}));
}

TEST(DetectionEval, GroundCountsByHand) {
  PointCloud c;
  c.points = {Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(3, 0, 0), Vec3(4, 0, 0), Vec3(5, 0, 0), Vec3(50, 0, 0)};
  c.semantic = {Semantic::Ground, Semantic::Ground, Semantic::Building, Semantic::Water, Semantic::Vehicle, Semantic::Ground};
  const std::vector<std::uint8_t> mask{1, 0, 1, 1, 0, 1};
  const GroundCounts g = evaluate_ground(mask, c, 40.0);
  EXPECT_EQ(g.tp, 2u);  // 0 and the water point 3
  EXPECT_EQ(g.fn, 1u);  // 1
  EXPECT_EQ(g.fp, 1u);  // 2
  EXPECT_EQ(g.tn, 1u);  // 4; point 5 is beyond 40 m
  const GroundCounts strict = evaluate_ground(mask, c, 40.0, false);
  EXPECT_EQ(strict.fp, 2u);
  EXPECT_THROW((void)evaluate_ground(std::vector<std::uint8_t>{1}, c, 40.0), std::invalid_argument);
  DetectionEvalConfig bad;
  bad.min_iou = 0.0;
  EXPECT_THROW(bad.validate(), ConfigError);
}

}  // namespace
}  // namespace liotrack
