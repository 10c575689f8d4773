#pragma once
// CLEAR MOT metrics (Bernardin & Stiefelhagen 2008) and MT/PT/ML (Li et al. 2009) exactly as the
// KITTI tracking devkit computes them (evaluate_tracking.py, also AB3DMOT's evaluate.py):
// per frame a Hungarian assignment of ground truth to tracks on 1 - similarity, gated at the
// match threshold; ignored ground truth (distractor class, occluded, truncated) and ignored
// tracks (distractor class, too small, inside DontCare) are neither FN nor FP; ID switches and
// fragmentations are counted on each ground-truth trajectory. Definitions: docs/metrics.md.

#include <cstddef>
#include <limits>
#include <span>

#include "liotrack/core/warnings.hpp"
#include "liotrack/eval/mot_data.hpp"

namespace liotrack {

struct ClearMotResult {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::size_t frames = 0;
  std::size_t tp = 0;            ///< matched pairs, ignored ones included (the devkit's "tp")
  std::size_t ignored_tp = 0;    ///< matches of ignored ground truth
  std::size_t fp = 0;            ///< unmatched, not ignored tracks
  std::size_t fn = 0;            ///< unmatched, not ignored ground truth
  std::size_t ignored_fn = 0;    ///< unmatched ignored ground truth
  std::size_t ignored_tracks = 0;
  std::size_t id_switches = 0;
  std::size_t fragmentations = 0;
  std::size_t gt_objects = 0;    ///< counted ground truth: tp - ignored_tp + fn
  std::size_t gt_trajectories = 0;       ///< ground-truth ids (distractor ids included)
  std::size_t ignored_trajectories = 0;  ///< ids ignored in every frame
  std::size_t tracker_objects = 0;
  std::size_t mostly_tracked = 0;        ///< tracked in > 80 % of their counted frames
  std::size_t partly_tracked = 0;
  std::size_t mostly_lost = 0;           ///< tracked in < 20 % (or never)
  double mt_ratio = 0.0;         ///< over gt_trajectories - ignored_trajectories (0 when none)
  double pt_ratio = 0.0;
  double ml_ratio = 0.0;
  double mota = kNaN;            ///< 1 - (fn + fp + id_switches) / gt_objects (NaN: no ground truth)
  double moda = kNaN;            ///< 1 - (fn + fp) / gt_objects
  double motal = kNaN;           ///< 1 - (fn + fp + log10(id_switches)) / gt_objects
  double smota = kNaN;           ///< AB3DMOT's MOTA scaled to recall 1, clamped to [0, 1]
  double motp = 0.0;             ///< mean similarity of the tp matches (0 when tp == 0)
  double modp = kNaN;            ///< mean over frames of the mean similarity of counted matches
  double precision = 0.0;        ///< tp / (tp + fp), 0 when undefined (devkit)
  double recall = 0.0;           ///< tp / (tp + fn), 0 when undefined (devkit)
  double f1 = 0.0;
  double false_alarm_rate = kNaN;  ///< fp per frame
};

/// CLEAR MOT of class `cls` (KITTI spelling, e.g. "Car") over `sequences` (counts summed).
/// Tracks and ground truth with a negative id are skipped with a warning; two tracks (or two
/// ground-truth objects) with one id in one frame throw std::invalid_argument.
[[nodiscard]] ClearMotResult evaluate_clear_mot(std::span<const MotSequence> sequences,
                                                ObjectClass cls, const MotConfig& config = {},
                                                const WarningSink& warnings = {});

}  // namespace liotrack
