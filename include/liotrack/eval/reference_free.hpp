#pragma once
// Reference-free tracking metrics (seed 000, Table III: "average track length, detection-track
// matching ratio, fragmentation rate, motion jump rate, and bounding-box size instability").
// The paper names them without definitions; these are ours (docs/metrics.md), computed from
// the tracker output alone and, for the match ratio, the detections. For track i, F_i is the
// set of frames in which it is output, c_i(f) its box centre and s_i(f) its size (l, w, h):
//   average track length  L  = sum_i |F_i| / N                       (frames; N tracks)
//   match ratio           M  = sum_f m_f / sum_f |D_f|   m_f = one-to-one matches of the
//                               detections D_f to the tracks of frame f (similarity >= threshold)
//   fragmentation rate    Fr = sum_i (runs_i - 1) / N     runs_i = maximal runs of consecutive
//                               frames in F_i (a track that pauses and resumes has 2 runs)
//   motion jump rate      J  = #{jumps} / #{triplets}     over the triplets f-1, f, f+1 in F_i;
//                               a jump when |c(f+1) - 2 c(f) + c(f-1)| > jump_threshold
//   size instability      S  = mean over pairs f, f+1 in F_i of |s(f+1) - s(f)| / |s(f)|
// Frames are assumed equally spaced; give tracks in the world frame (in the sensor frame ego
// motion shows up as jumps).

#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "liotrack/eval/mot_data.hpp"

namespace liotrack {

struct ReferenceFreeConfig {
  MotSimilarity similarity = MotSimilarity::CenterDistance;  ///< detection-track match
  double match_threshold = 0.5;   ///< smallest similarity (0.5 with zero_distance 2 m: <= 1 m)
  double zero_distance = 2.0;     ///< m, for CenterDistance
  double jump_threshold = 1.0;    ///< m, deviation from constant velocity over one frame
  std::vector<std::string> classes;  ///< evaluated classes (KITTI names); empty: all

  template <class V>
  void fields(V& v) {
    v("similarity", similarity, "iou_2d|iou_3d|iou_bev|center_distance", kMotSimilarityNames);
    v("match_threshold", match_threshold, "smallest similarity of a detection-track match");
    v("zero_distance", zero_distance, "m, centre distance of similarity 0");
    v("jump_threshold", jump_threshold, "m, constant-velocity residual that is a jump");
    v("classes", classes, "classes to evaluate, empty for all");
  }
  void validate() const;
};

struct ReferenceFreeResult {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::size_t tracks = 0;              ///< N, distinct track ids
  std::size_t track_frames = 0;        ///< sum_i |F_i|
  std::size_t detections = 0;          ///< sum_f |D_f|
  std::size_t matched_detections = 0;  ///< sum_f m_f
  std::size_t resumptions = 0;         ///< sum_i (runs_i - 1)
  std::size_t triplets = 0;
  std::size_t jumps = 0;
  std::size_t size_pairs = 0;
  double average_track_length = kNaN;  ///< frames
  double match_ratio = kNaN;
  double fragmentation_rate = kNaN;
  double jump_rate = kNaN;
  double size_instability = kNaN;
};

/// `tracks[f]` is the tracker output of frame f, `detections[f]` the detector output (either
/// may be empty; when detections is empty the match ratio stays NaN). Throws
/// std::invalid_argument when the spans differ in length (detections given), a track id
/// repeats in a frame or a box is not finite.
[[nodiscard]] ReferenceFreeResult evaluate_reference_free(
    std::span<const std::vector<Object3D>> tracks, std::span<const std::vector<Object3D>> detections,
    const ReferenceFreeConfig& config = {});

}  // namespace liotrack
