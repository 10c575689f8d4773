#pragma once
// The metrics of TrackEval (Luiten et al.), on TrackEval's KITTI preprocessing of the data
// (kitti_2d_box.py; it differs slightly from the devkit, see docs/metrics.md):
//  - HOTA (Luiten et al. 2021) with DetA, AssA, LocA, DetRe, DetPr, AssRe, AssPr for
//    alpha = 0.05, 0.10, ..., 0.95 and their mean (metrics/hota.py);
//  - IDF1, IDP, IDR (Ristani et al. 2016) by the global bipartite id matching (identity.py);
//  - TrackEval's own CLEAR variant (clear.py), for comparison with TrackEval's MOTA.

#include <array>
#include <cstddef>
#include <span>

#include "liotrack/core/warnings.hpp"
#include "liotrack/eval/mot_data.hpp"

namespace liotrack {

inline constexpr std::size_t kHotaAlphas = 19;

/// HOTA at one localisation threshold alpha.
struct HotaAtAlpha {
  double alpha = 0.0;
  std::size_t tp = 0, fn = 0, fp = 0;
  double hota = 0.0, deta = 0.0, assa = 0.0, loca = 0.0;
  double detre = 0.0, detpr = 0.0, assre = 0.0, asspr = 0.0;
};

struct HotaResult {
  std::array<HotaAtAlpha, kHotaAlphas> per_alpha{};  ///< alpha = 0.05 .. 0.95
  // Means over alpha (what TrackEval reports as HOTA, DetA, ...).
  double hota = 0.0, deta = 0.0, assa = 0.0, loca = 0.0;
  double detre = 0.0, detpr = 0.0, assre = 0.0, asspr = 0.0;
  double hota0 = 0.0, loca0 = 0.0, hota_loca0 = 0.0;  ///< HOTA(0), LocA(0) at alpha = 0.05
};

struct IdentityResult {
  std::size_t idtp = 0, idfp = 0, idfn = 0;
  double idf1 = 0.0;  ///< idtp / (idtp + (idfp + idfn) / 2), 0 when undefined
  double idp = 0.0;   ///< idtp / (idtp + idfp)
  double idr = 0.0;   ///< idtp / (idtp + idfn)
};

/// TrackEval clear.py: IDSW counted against the last matched track of a ground-truth id (any
/// number of frames before), Frag = resumptions after an untracked gap.
struct TrackEvalClearResult {
  std::size_t tp = 0, fn = 0, fp = 0, id_switches = 0, fragmentations = 0;
  std::size_t mostly_tracked = 0, partly_tracked = 0, mostly_lost = 0;
  double mota = 0.0, moda = 0.0, motp = 0.0, smota = 0.0, recall = 0.0, precision = 0.0;
};

struct TrackEvalResult {
  HotaResult hota;
  IdentityResult identity;
  TrackEvalClearResult clear;
  std::size_t gt_dets = 0;       ///< after preprocessing
  std::size_t tracker_dets = 0;  ///< after preprocessing
};

/// All three for class `cls` (KITTI spelling) over `sequences` (combined as TrackEval does).
[[nodiscard]] TrackEvalResult evaluate_trackeval(std::span<const MotSequence> sequences,
                                                 ObjectClass cls, const MotConfig& config = {},
                                                 const WarningSink& warnings = {});

}  // namespace liotrack
