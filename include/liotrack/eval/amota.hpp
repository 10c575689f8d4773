#pragma once
// sAMOTA, AMOTA and AMOTP (Weng et al., AB3DMOT, IROS 2020), as AB3DMOT's KITTI evaluation
// (scripts/KITTI/evaluate.py) computes them:
//  1. score of a track = mean score of its objects in the sequence;
//  2. a CLEAR pass without threshold collects the scores of all matched tracks and
//     n = tp + fn (tp including ignored matches, as the devkit counts it);
//  3. from the sorted scores, thresholds s_k reaching recall r_k ~ k / 40 (k = 1 .. 40);
//  4. for each, a CLEAR pass without the tracks scoring < s_k gives MOTA_k, MOTP_k and
//       sMOTA_k = min(1, max(0, 1 - (fn + fp + idsw - (1 - r_k) n_gt) / (r_k n_gt)));
//  5. sAMOTA = sum_k sMOTA_k / 40, AMOTA = sum_k MOTA_k / 40, AMOTP = sum_k MOTP_k / 40
//     (recall points never reached count as 0).

#include <span>
#include <vector>

#include "liotrack/eval/clear_mot.hpp"

namespace liotrack {

struct AmotaPoint {
  double score_threshold = 0.0;
  double recall = 0.0;   ///< the target recall r_k
  double mota = 0.0;
  double smota = 0.0;
  double motp = 0.0;
};

struct AmotaResult {
  double samota = 0.0;
  double amota = 0.0;
  double amotp = 0.0;
  std::vector<AmotaPoint> curve;  ///< one point per reached recall target
  /// The best MOTA over the thresholds and its threshold (AB3DMOT prints this CLEAR pass).
  double best_mota = 0.0;
  double best_threshold = 0.0;
};

/// For class `cls` with the devkit rules of clear_mot.hpp and config.similarity (AB3DMOT uses
/// MotConfig::kitti_3d()). `recall_steps` = 40 gives AB3DMOT's 41 sample points.
[[nodiscard]] AmotaResult evaluate_amota(std::span<const MotSequence> sequences, ObjectClass cls,
                                         const MotConfig& config = MotConfig::kitti_3d(),
                                         int recall_steps = 40, const WarningSink& warnings = {});

}  // namespace liotrack
