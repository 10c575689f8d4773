#pragma once
// Every multi-object tracking metric for every configured class in one call:
//  - CLEAR MOT, MT/PT/ML with the KITTI devkit's rules (clear_mot.hpp),
//  - HOTA, IDF1 and TrackEval's CLEAR with TrackEval's KITTI preprocessing (hota.hpp),
//  - sAMOTA, AMOTA, AMOTP as AB3DMOT (amota.hpp), when config.amota.
// The reference-free metrics of seed 000 (Table III) are in reference_free.hpp.
//
//   const MotResult r = evaluate_mot(sequences, MotConfig::kitti_2d());
//   r.classes[0].clear.mota, r.classes[0].trackeval.hota.hota, ...

#include <optional>
#include <span>
#include <vector>

#include "liotrack/eval/amota.hpp"
#include "liotrack/eval/clear_mot.hpp"
#include "liotrack/eval/hota.hpp"

namespace liotrack {

struct ClassMotResult {
  ObjectClass cls = ObjectClass::Unknown;
  ClearMotResult clear;            ///< KITTI devkit
  TrackEvalResult trackeval;       ///< HOTA, identity, TrackEval's CLEAR
  std::optional<AmotaResult> amota;
};

struct MotResult {
  std::vector<ClassMotResult> classes;  ///< in the order of config.classes
};

/// Throws ConfigError for a bad config and std::invalid_argument for unusable input (a repeated
/// id in a frame, a missing image box the configuration needs, a non-finite box or score).
[[nodiscard]] MotResult evaluate_mot(std::span<const MotSequence> sequences,
                                     const MotConfig& config = {}, const WarningSink& warnings = {});

}  // namespace liotrack
