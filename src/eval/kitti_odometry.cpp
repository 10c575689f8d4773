#include "liotrack/eval/kitti_odometry.hpp"

#include <cmath>
#include <numbers>

namespace liotrack {

void KittiOdometryConfig::validate() const {
  association.validate();
  require(!lengths.empty(), "lengths", "must list at least one length");
  for (const double L : lengths) require(std::isfinite(L) && L > 0.0, "lengths", "must be finite and > 0");
  require(step >= 1, "step", "must be >= 1");
}

KittiOdometryResult evaluate_kitti_odometry(const Trajectory& ref, const Trajectory& est,
                                            const KittiOdometryConfig& config) {
  config.validate();
  const AssociatedPoses poses = associate(ref, est, config.association);
  KittiOdometryResult r;
  r.unmatched_ref = poses.unmatched_ref;
  r.unmatched_est = poses.unmatched_est;
  const std::size_t n = poses.size();

  // trajectoryDistances(): path length of the reference up to each frame.
  std::vector<double> dist(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) {
    dist[i] = dist[i - 1] +
              (poses.T_world_ref[i].translation() - poses.T_world_ref[i - 1].translation()).norm();
  }
  r.path_length = dist.back();

  const auto step = static_cast<std::size_t>(config.step);
  for (std::size_t first = 0; first < n; first += step) {
    for (const double L : config.lengths) {
      // lastFrameFromSegmentLength(): the first frame strictly beyond d(first) + L.
      std::size_t last = n;
      for (std::size_t i = first; i < n; ++i) {
        if (dist[i] > dist[first] + L) {
          last = i;
          break;
        }
      }
      if (last == n) continue;
      const SE3 d_ref = poses.T_world_ref[first].inverse() * poses.T_world_ref[last];
      const SE3 d_est = poses.T_world_est[first].inverse() * poses.T_world_est[last];
      const SE3 E = d_est.inverse() * d_ref;
      r.segments.push_back({first, last, L, E.translation().norm() / L, E.so3().log().norm() / L});
    }
  }

  constexpr double kRadToDeg = 180.0 / std::numbers::pi;
  double t_sum = 0.0;
  double r_sum = 0.0;
  for (const auto& s : r.segments) {
    t_sum += s.translation_error;
    r_sum += s.rotation_error;
  }
  if (!r.segments.empty()) {
    const auto m = static_cast<double>(r.segments.size());
    r.translation_percent = 100.0 * t_sum / m;
    r.rotation_deg_per_m = kRadToDeg * r_sum / m;
  }
  for (const double L : config.lengths) {
    KittiLengthError e;
    e.length = L;
    double ts = 0.0;
    double rs = 0.0;
    for (const auto& s : r.segments) {
      if (s.length != L) continue;
      ++e.count;
      ts += s.translation_error;
      rs += s.rotation_error;
    }
    if (e.count > 0) {
      e.translation_percent = 100.0 * ts / static_cast<double>(e.count);
      e.rotation_deg_per_m = kRadToDeg * rs / static_cast<double>(e.count);
    }
    r.per_length.push_back(e);
  }
  return r;
}

}  // namespace liotrack
