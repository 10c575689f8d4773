#include "liotrack/eval/trajectory_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace liotrack {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// Cumulative path length along positions: cum[k] = sum_{l < k} |p[l+1] - p[l]|.
std::vector<double> cumulative_path(const std::vector<SE3>& poses) {
  std::vector<double> cum(poses.size(), 0.0);
  for (std::size_t k = 1; k < poses.size(); ++k) {
    cum[k] = cum[k - 1] + (poses[k].translation() - poses[k - 1].translation()).norm();
  }
  return cum;
}

// evo filters.filter_pairs_by_index.
std::vector<std::pair<std::size_t, std::size_t>> pairs_by_index(std::size_t n, std::size_t d,
                                                                bool all_pairs) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  if (all_pairs) {
    for (std::size_t i = 0; i + d < n; ++i) out.emplace_back(i, i + d);
  } else {
    for (std::size_t i = 0; i + d < n; i += d) out.emplace_back(i, i + d);
  }
  return out;
}

// evo filters.filter_pairs_by_path. All pairs: for each i the j whose path length from i is
// nearest to delta (the smallest such j on a tie, which is where evo's bounded binary search
// converges on a non-decreasing path length), kept when within delta * (1 +- tol).
// Consecutive: evo's loop that starts a new pair whenever the accumulated path reaches delta.
std::vector<std::pair<std::size_t, std::size_t>> pairs_by_path(const std::vector<SE3>& poses,
                                                               double delta, double tol,
                                                               bool all_pairs) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  const std::vector<double> cum = cumulative_path(poses);
  const std::size_t n = poses.size();
  if (all_pairs) {
    const double lower = delta - tol * delta;
    const double upper = delta + tol * delta;
    for (std::size_t i = 0; i < n; ++i) {
      const double target = cum[i] + delta;
      // First j with cum[j] >= target (j > i since delta > 0), and the leftmost index holding
      // the largest value below the target. The nearer one wins (the smaller j on a tie); the
      // tolerance band is symmetric, so when the nearer one is outside it, so is the other.
      const auto first = cum.begin() + static_cast<std::ptrdiff_t>(i);
      const auto hi_it = std::lower_bound(first, cum.end(), target);
      const double below = *(hi_it - 1);
      std::size_t best = static_cast<std::size_t>(std::lower_bound(first, hi_it, below) - cum.begin());
      if (hi_it != cum.end() && *hi_it - target < target - below) {
        best = static_cast<std::size_t>(hi_it - cum.begin());
      }
      const double len = cum[best] - cum[i];
      if (lower <= len && len <= upper) out.emplace_back(i, best);
    }
  } else {
    std::vector<std::size_t> ids;
    double path = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (i > 0) path += (poses[i].translation() - poses[i - 1].translation()).norm();
      if (path >= delta) {
        ids.push_back(i);
        path = 0.0;
      }
    }
    for (std::size_t k = 0; k + 1 < ids.size(); ++k) out.emplace_back(ids[k], ids[k + 1]);
  }
  return out;
}

}  // namespace

double rotation_angle_deg(const SO3& R) { return R.log().norm() * kRadToDeg; }

ApeResult evaluate_ape(const Trajectory& ref, const Trajectory& est, const ApeConfig& config) {
  config.validate();
  AssociatedPoses poses = associate(ref, est, config.association);
  ApeResult r;
  r.alignment = align_estimate(poses, config.alignment);
  r.unmatched_ref = poses.unmatched_ref;
  r.unmatched_est = poses.unmatched_est;
  r.stamps = poses.stamps;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const SE3& Tr = poses.T_world_ref[i];
    const SE3& Te = poses.T_world_est[i];
    r.translation_errors.push_back((Te.translation() - Tr.translation()).norm());
    r.rotation_errors.push_back(rotation_angle_deg(Tr.so3().inverse() * Te.so3()));
  }
  r.translation = compute_error_stats(r.translation_errors);
  r.rotation = compute_error_stats(r.rotation_errors);
  return r;
}

void RpeConfig::validate() const {
  association.validate();
  require(std::isfinite(delta) && delta > 0.0, "delta", "must be finite and > 0");
  if (delta_unit == DeltaUnit::Frames) {
    require(delta >= 1.0 && delta == std::floor(delta) && delta < 1e9, "delta",
            "must be a whole number of frames >= 1");
  }
  require(std::isfinite(rel_delta_tol) && rel_delta_tol >= 0.0 && rel_delta_tol < 1.0,
          "rel_delta_tol", "must be in [0, 1)");
}

RpeResult evaluate_rpe(const Trajectory& ref, const Trajectory& est, const RpeConfig& config) {
  config.validate();
  AssociatedPoses poses = associate(ref, est, config.association);
  RpeResult r;
  r.alignment = align_estimate(poses, config.alignment);
  r.unmatched_ref = poses.unmatched_ref;
  r.unmatched_est = poses.unmatched_est;
  const auto& pair_poses = config.pairs_from_reference ? poses.T_world_ref : poses.T_world_est;
  r.pairs = config.delta_unit == DeltaUnit::Frames
                ? pairs_by_index(poses.size(), static_cast<std::size_t>(config.delta), config.all_pairs)
                : pairs_by_path(pair_poses, config.delta, config.rel_delta_tol, config.all_pairs);
  for (const auto& [i, j] : r.pairs) {
    const SE3 d_ref = poses.T_world_ref[i].inverse() * poses.T_world_ref[j];
    const SE3 d_est = poses.T_world_est[i].inverse() * poses.T_world_est[j];
    const SE3 E = d_ref.inverse() * d_est;
    r.translation_errors.push_back(E.translation().norm());
    r.rotation_errors.push_back(rotation_angle_deg(E.so3()));
  }
  r.translation = compute_error_stats(r.translation_errors);
  r.rotation = compute_error_stats(r.rotation_errors);
  return r;
}

EndDriftResult evaluate_end_drift(const Trajectory& ref, const Trajectory& est,
                                  const ApeConfig& config) {
  config.validate();
  AssociatedPoses poses = associate(ref, est, config.association);
  align_estimate(poses, config.alignment);
  EndDriftResult d;
  const SE3& Tr = poses.T_world_ref.back();
  const SE3& Te = poses.T_world_est.back();
  d.translation = (Te.translation() - Tr.translation()).norm();
  d.rotation = rotation_angle_deg(Tr.so3().inverse() * Te.so3());
  d.path_length = cumulative_path(poses.T_world_ref).back();
  d.percent = d.path_length > 0.0 ? 100.0 * d.translation / d.path_length
                                  : std::numeric_limits<double>::quiet_NaN();
  return d;
}

}  // namespace liotrack
