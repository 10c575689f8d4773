#include "liotrack/eval/amota.hpp"

#include <algorithm>
#include <functional>
#include <limits>
#include <stdexcept>

#include "mot_common.hpp"

namespace liotrack {
namespace {

// AB3DMOT getThresholds(): walk the matched scores from the highest down; the k-th threshold is
// the score whose recall (i + 1) / n is the first to reach, or the nearest to, the target
// k / steps. The first (recall 0) is dropped.
void recall_thresholds(std::vector<double> scores, std::size_t num_gt, int steps,
                       std::vector<double>& thresholds, std::vector<double>& recalls) {
  std::sort(scores.begin(), scores.end(), std::greater<>());
  const auto n = static_cast<double>(num_gt);
  double current = 0.0;
  for (std::size_t i = 0; i < scores.size(); ++i) {
    const bool last = i + 1 == scores.size();
    const double l_recall = static_cast<double>(i + 1) / n;
    const double r_recall = last ? l_recall : static_cast<double>(i + 2) / n;
    if ((r_recall - current) < (current - l_recall) && !last) continue;
    thresholds.push_back(scores[i]);
    recalls.push_back(current);
    current += 1.0 / static_cast<double>(steps);
  }
  if (!thresholds.empty()) {
    thresholds.erase(thresholds.begin());
    recalls.erase(recalls.begin());
  }
}

}  // namespace

AmotaResult evaluate_amota(std::span<const MotSequence> sequences, ObjectClass cls,
                           const MotConfig& config, int recall_steps, const WarningSink& warnings) {
  if (recall_steps < 1) throw std::invalid_argument("evaluate_amota: recall_steps must be >= 1");
  constexpr double kNoThreshold = -std::numeric_limits<double>::infinity();
  std::vector<double> scores;
  const ClearMotResult all =
      detail::run_kitti_clear(sequences, cls, config, kNoThreshold, 1.0, &scores, warnings);
  AmotaResult r;
  r.best_threshold = -10000.0;  // AB3DMOT's initial value
  const std::size_t num_gt = all.tp + all.fn;
  if (num_gt == 0) return r;
  std::vector<double> thresholds;
  std::vector<double> recalls;
  recall_thresholds(scores, num_gt, recall_steps, thresholds, recalls);
  // The warnings were reported by the first pass; the sweep reads the same data.
  for (std::size_t k = 0; k < thresholds.size(); ++k) {
    const ClearMotResult c =
        detail::run_kitti_clear(sequences, cls, config, thresholds[k], recalls[k], nullptr, {});
    r.curve.push_back({thresholds[k], recalls[k], c.mota, c.smota, c.motp});
    r.samota += c.smota;
    r.amota += c.mota;
    r.amotp += c.motp;
    if (c.mota > r.best_mota) {
      r.best_mota = c.mota;
      r.best_threshold = thresholds[k];
    }
  }
  const auto steps = static_cast<double>(recall_steps);
  r.samota /= steps;
  r.amota /= steps;
  r.amotp /= steps;
  return r;
}

}  // namespace liotrack
