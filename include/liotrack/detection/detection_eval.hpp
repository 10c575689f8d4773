#pragma once
// Frame-level evaluation of 3D detections against labelled objects (recall and precision of
// one class in bird's-eye view), and of a ground mask against per-point semantic labels.
//
// Rules of evaluate_detections() for class C (docs/detection.md, "Evaluation"):
//   care labels   cls == C, centre within max_range (bird's-eye, from the LiDAR) and at least
//                 min_points sweep points inside the box (labels of fully occluded objects are
//                 not counted);
//   ignore labels every other label of class C (too far, too few points) and every label of
//                 an equivalent class (`equivalent`: Van and Truck for Car);
//   detections    of class C; taken in descending score order, each matches the unmatched care
//                 label it overlaps best (criterion BevIou: IoU >= min_iou, the largest IoU;
//                 CenterDistance: bird's-eye centre distance <= max_center_distance, the
//                 nearest) -> true positive;
//   a detection left unmatched is ignored (neither TP nor FP) when its centre is beyond
//   max_range, outside the camera image (when a camera is given: KITTI labels only cover the
//   image), inside the image box of a DontCare label, or when it matches an ignore label by
//   the same criterion; otherwise it is a false positive. Care labels left are false negatives.

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/geometry/point_cloud.hpp"
#include "liotrack/io/calibration.hpp"
#include "liotrack/io/object.hpp"

namespace liotrack {

enum class MatchCriterion : std::uint8_t { BevIou, CenterDistance };
inline constexpr EnumNames<MatchCriterion, 2> kMatchCriterionNames{
    {{MatchCriterion::BevIou, "bev_iou"}, {MatchCriterion::CenterDistance, "center_distance"}}};

struct DetectionEvalConfig {
  MatchCriterion criterion = MatchCriterion::BevIou;
  double min_iou = 0.3;               ///< bird's-eye IoU of a match (BevIou)
  double max_center_distance = 1.5;   ///< m, bird's-eye centre distance of a match (CenterDistance)
  double max_range = 30.0;            ///< m, bird's-eye range of the evaluated objects
  std::size_t min_points = 1;         ///< sweep points inside a care label's box

  template <class V>
  void fields(V& v) {
    v("criterion", criterion, "bev_iou|center_distance", kMatchCriterionNames);
    v("min_iou", min_iou, "bird's-eye IoU of a match");
    v("max_center_distance", max_center_distance, "m, centre distance of a match");
    v("max_range", max_range, "m, range of the evaluated objects");
    v("min_points", min_points, "sweep points inside a counted label");
  }
  void validate() const;
};

struct DetectionCounts {
  std::size_t tp = 0;
  std::size_t fp = 0;
  std::size_t fn = 0;
  std::size_t ignored = 0;  ///< detections neither TP nor FP
  [[nodiscard]] double recall() const { return tp + fn > 0 ? static_cast<double>(tp) / static_cast<double>(tp + fn) : 0.0; }
  [[nodiscard]] double precision() const { return tp + fp > 0 ? static_cast<double>(tp) / static_cast<double>(tp + fp) : 0.0; }
  DetectionCounts& operator+=(const DetectionCounts& o);
};

/// Per detection of the frame (same order as the input): the index of its care label, or -1.
struct DetectionMatches {
  DetectionCounts counts;
  std::vector<int> label_of;     ///< per detection: matched care label index, -1 otherwise
  std::vector<bool> false_positive;  ///< per detection
};

/// Points of `cloud` inside each box (Box3::contains, no margin); brute force O(points x boxes).
[[nodiscard]] std::vector<std::size_t> points_in_boxes(std::span<const Vec3> points, std::span<const Object3D> objects);

/// The rules above for one frame; `cloud` is the sweep of the frame (for min_points).
[[nodiscard]] DetectionMatches evaluate_detections(std::span<const Object3D> detections, std::span<const Object3D> labels,
                                                   std::span<const Vec3> cloud, ObjectClass cls,
                                                   std::span<const ObjectClass> equivalent,
                                                   const DetectionEvalConfig& config,
                                                   const std::optional<Camera>& camera = std::nullopt);

/// Ground mask against semantic labels: positive = Semantic::Ground (and Water when
/// water_is_ground). Only finite points within max_range (bird's-eye) count.
struct GroundCounts {
  std::size_t tp = 0;
  std::size_t fp = 0;
  std::size_t fn = 0;
  std::size_t tn = 0;
  [[nodiscard]] double recall() const { return tp + fn > 0 ? static_cast<double>(tp) / static_cast<double>(tp + fn) : 0.0; }
  [[nodiscard]] double precision() const { return tp + fp > 0 ? static_cast<double>(tp) / static_cast<double>(tp + fp) : 0.0; }
  GroundCounts& operator+=(const GroundCounts& o);
};
/// std::invalid_argument when the sizes differ.
[[nodiscard]] GroundCounts evaluate_ground(std::span<const std::uint8_t> ground, const PointCloud& cloud,
                                           double max_range, bool water_is_ground = true);

}  // namespace liotrack
