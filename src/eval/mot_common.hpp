#pragma once
// Internal helpers shared by the MOT metrics (not installed, not part of the public API).

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "liotrack/core/warnings.hpp"
#include "liotrack/eval/clear_mot.hpp"
#include "liotrack/eval/mot_data.hpp"

namespace liotrack::detail {

inline constexpr double kEps = std::numeric_limits<double>::epsilon();  // numpy finfo(float).eps

/// The objects of one frame that take part in the evaluation of one class.
struct ClassFrame {
  std::vector<const Object3D*> gt;      ///< of the class or its distractor class
  std::vector<const Object3D*> tracks;  ///< of the class (and its distractor, for the devkit)
  std::vector<Box2> dontcare;           ///< DontCare regions (KITTI rules on)
};

/// Whose rules: the KITTI devkit (CLEAR MOT, sAMOTA) or TrackEval (HOTA, IDF1, its CLEAR).
enum class MotRules { Devkit, TrackEval };

/// Whether objects of class `obj` are the distractor class of `cls` (KITTI distractor rule
/// on): Van for Car; for Pedestrian Person_sitting, and with TrackEval's rules also "Person"
/// (KITTI tracking's spelling, which the devkit does not load at all).
bool is_distractor(ObjectClass obj, ObjectClass cls, const MotConfig& config, MotRules rules);

/// Class-filtered frames of one sequence. Negative ids are skipped (one warning per sequence);
/// a repeated id in a frame throws std::invalid_argument. Ground truth of the class and its
/// distractor; tracks of the class, and with the devkit's rules of its distractor too (the
/// devkit loads them, TrackEval does not).
std::vector<ClassFrame> select_class(const MotSequence& seq, std::size_t seq_index, ObjectClass cls,
                                     const MotConfig& config, MotRules rules, const WarningSink& warnings);

/// similarity(gt_i, track_j) for one frame.
Eigen::MatrixXd similarity_matrix(const ClassFrame& frame, const MotConfig& config);

/// |box ∩ region| / |box| (0 for an empty box): the DontCare test of both reference tools.
double intersection_over_area(const Box2& box, const Box2& region);

/// The image box of an object that the KITTI rules need; throws std::invalid_argument if absent.
const Box2& required_image_box(const Object3D& o, std::size_t seq, std::size_t frame, const char* who);

/// KITTI occlusion/truncation levels are integers; both tools read them with int().
inline double level(double v) { return std::trunc(v); }

/// The devkit's CLEAR pass. Tracks whose mean score in their sequence is < min_track_score are
/// dropped (AB3DMOT's threshold); recall_threshold enters sMOTA only. When tp_scores is given,
/// the (mean) score of every matched track is appended to it (for the AMOTA thresholds).
ClearMotResult run_kitti_clear(std::span<const MotSequence> sequences, ObjectClass cls,
                               const MotConfig& config, double min_track_score,
                               double recall_threshold, std::vector<double>* tp_scores,
                               const WarningSink& warnings);

}  // namespace liotrack::detail
