#include "liotrack/eval/trajectory_association.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace liotrack {
namespace {

// Index of the stamp in `stamps` (sorted) nearest to t; the earlier one on a tie (numpy argmin).
std::size_t nearest_stamp(const std::vector<double>& stamps, double t) {
  const auto it = std::lower_bound(stamps.begin(), stamps.end(), t);
  if (it == stamps.begin()) return 0;
  if (it == stamps.end()) return stamps.size() - 1;
  const auto hi = static_cast<std::size_t>(it - stamps.begin());
  const std::size_t lo = hi - 1;
  return (t - stamps[lo]) <= (stamps[hi] - t) ? lo : hi;
}

}  // namespace

void AssociationConfig::validate() const {
  require(std::isfinite(max_time_diff) && max_time_diff >= 0.0, "max_time_diff",
          "must be finite and >= 0");
  require(std::isfinite(time_offset), "time_offset", "must be finite");
}

AssociatedPoses associate(const Trajectory& ref, const Trajectory& est,
                          const AssociationConfig& config) {
  config.validate();
  if (ref.empty() || est.empty()) {
    throw std::invalid_argument("associate: the " + std::string(ref.empty() ? "reference" : "estimate") +
                                " trajectory is empty");
  }
  std::vector<double> ref_t;
  std::vector<double> est_t;
  for (const auto& p : ref) ref_t.push_back(p.t);
  for (const auto& p : est) est_t.push_back(p.t + config.time_offset);
  for (const auto* traj : {&ref, &est}) {
    for (std::size_t i = 0; i < traj->size(); ++i) {
      const StampedPose& p = (*traj)[i];
      if (!std::isfinite(p.t) || !p.T_world_body.translation().allFinite() ||
          !p.T_world_body.so3().quaternion().coeffs().allFinite()) {
        throw std::invalid_argument("associate: pose " + std::to_string(i) + " (t = " +
                                    std::to_string(p.t) + " s) of the " +
                                    (traj == &ref ? "reference" : "estimate") + " is not finite");
      }
    }
  }

  AssociatedPoses out;
  const bool est_longer = est.size() > ref.size();
  const auto& short_t = est_longer ? ref_t : est_t;
  const auto& long_t = est_longer ? est_t : ref_t;
  for (std::size_t i = 0; i < short_t.size(); ++i) {
    const std::size_t j = nearest_stamp(long_t, short_t[i]);
    if (std::abs(long_t[j] - short_t[i]) > config.max_time_diff) continue;
    const std::size_t ir = est_longer ? i : j;
    const std::size_t ie = est_longer ? j : i;
    out.stamps.push_back(ref[ir].t);
    out.T_world_ref.push_back(ref[ir].T_world_body);
    out.T_world_est.push_back(est[ie].T_world_body);
    out.ref_index.push_back(ir);
    out.est_index.push_back(ie);
  }
  if (out.size() == 0) {
    throw std::invalid_argument("associate: no matching timestamps within " +
                                std::to_string(config.max_time_diff) + " s");
  }
  std::vector<char> ref_used(ref.size(), 0);
  std::vector<char> est_used(est.size(), 0);
  for (std::size_t k = 0; k < out.size(); ++k) {
    ref_used[out.ref_index[k]] = 1;
    est_used[out.est_index[k]] = 1;
  }
  out.unmatched_ref = static_cast<std::size_t>(std::count(ref_used.begin(), ref_used.end(), 0));
  out.unmatched_est = static_cast<std::size_t>(std::count(est_used.begin(), est_used.end(), 0));
  return out;
}

}  // namespace liotrack
