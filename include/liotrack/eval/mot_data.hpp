#pragma once
// Inputs of the multi-object tracking metrics: per frame the ground truth and the tracker
// output (io/object.hpp), the similarity that decides a match, and the KITTI rules of which
// objects count (docs/metrics.md, "MOT").

#include <string>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/io/object.hpp"

namespace liotrack {

/// One frame of one sequence. `gt` holds labelled objects (id >= 0) and DontCare regions
/// (cls DontCare, image_box set, id -1); `tracks` the tracker output (id >= 0, score, box and,
/// for 2D similarity or the KITTI filter, image_box).
struct MotFrame {
  std::vector<Object3D> gt;
  std::vector<Object3D> tracks;
};
/// Frames in time order; frame k of the sequence is element k.
using MotSequence = std::vector<MotFrame>;

/// What makes a ground-truth object and a tracker object the same object.
enum class MotSimilarity {
  Iou2d,           ///< IoU of image_box (KITTI tracking benchmark)
  Iou3d,           ///< IoU of the oriented 3D boxes (AB3DMOT)
  IouBev,          ///< IoU of the boxes seen from above
  CenterDistance,  ///< max(0, 1 - |c_gt - c_tr| / zero_distance) (TrackEval's Euclidean)
};
inline constexpr EnumNames<MotSimilarity, 4> kMotSimilarityNames{{
    {MotSimilarity::Iou2d, "iou_2d"},
    {MotSimilarity::Iou3d, "iou_3d"},
    {MotSimilarity::IouBev, "iou_bev"},
    {MotSimilarity::CenterDistance, "center_distance"},
}};

/// The KITTI tracking benchmark's rules of what is evaluated (devkit evaluate_tracking.py and
/// TrackEval kitti_2d_box.py). They need image boxes of both ground truth and tracks.
struct KittiFilterConfig {
  bool enabled = true;
  double min_height = 25.0;     ///< px; unmatched tracks of height <= min_height are ignored
  int max_occlusion = 2;        ///< ground truth with a larger occlusion level is ignored
  double max_truncation = 0.0;  ///< ground truth with a larger truncation level is ignored
  double dontcare_overlap = 0.5;  ///< unmatched tracks with more than this fraction of their
                                  ///< image area inside a DontCare region are ignored
  bool distractors = true;      ///< Van for Car, Person_sitting for Pedestrian are ignored

  template <class V>
  void fields(V& v) {
    v("enabled", enabled, "apply the KITTI rules");
    v("min_height", min_height, "px, smallest image height of a counted track");
    v("max_occlusion", max_occlusion, "largest occlusion level of counted ground truth");
    v("max_truncation", max_truncation, "largest truncation level of counted ground truth");
    v("dontcare_overlap", dontcare_overlap, "fraction of a track inside DontCare to ignore it");
    v("distractors", distractors, "ignore Van (for Car) and Person_sitting (for Pedestrian)");
  }
  void validate() const;
};

struct MotConfig {
  MotSimilarity similarity = MotSimilarity::Iou2d;
  /// Smallest similarity of a match: 0.5 for KITTI 2D (and TrackEval), 0.25 for AB3DMOT's 3D.
  double match_threshold = 0.5;
  double zero_distance = 2.0;  ///< m, CenterDistance: distance at which similarity reaches 0
  KittiFilterConfig kitti;
  std::vector<std::string> classes = {"Car", "Pedestrian", "Cyclist"};  ///< evaluated, KITTI names
  bool amota = true;           ///< also sAMOTA/AMOTA/AMOTP (40 more CLEAR passes)

  template <class V>
  void fields(V& v) {
    v("similarity", similarity, "iou_2d|iou_3d|iou_bev|center_distance", kMotSimilarityNames);
    v("match_threshold", match_threshold, "smallest similarity of a match");
    v("zero_distance", zero_distance, "m, centre distance of similarity 0");
    v("kitti", kitti, "KITTI benchmark rules");
    v("classes", classes, "classes to evaluate");
    v("amota", amota, "compute sAMOTA, AMOTA, AMOTP");
  }
  void validate() const;

  /// KITTI tracking benchmark: 2D IoU >= 0.5 with the KITTI rules.
  static MotConfig kitti_2d() { return {}; }
  /// AB3DMOT's KITTI 3D evaluation: 3D IoU >= 0.25, KITTI rules (image boxes still needed).
  static MotConfig kitti_3d();
  /// Simulated data: 3D IoU >= 0.25, no KITTI rules (no image boxes needed).
  static MotConfig simulator();
};

/// Similarity of a ground-truth and a tracker object under `config`; in [0, 1], higher is more
/// alike. Throws std::invalid_argument when a needed image_box is missing or a box is not finite.
[[nodiscard]] double mot_similarity(const Object3D& gt, const Object3D& track, const MotConfig& config);

}  // namespace liotrack
