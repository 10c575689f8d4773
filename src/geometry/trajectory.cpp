#include "liotrack/geometry/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace liotrack {

Trajectory::Trajectory(std::vector<StampedPose> poses) : poses_(std::move(poses)) {
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    if (!std::isfinite(poses_[i].t)) {
      throw std::invalid_argument("Trajectory: non-finite stamp at pose " + std::to_string(i));
    }
    if (i > 0 && !(poses_[i].t > poses_[i - 1].t)) {
      throw std::invalid_argument("Trajectory: stamps not increasing at pose " + std::to_string(i));
    }
  }
}

void Trajectory::push_back(double t, const SE3& T_world_body) {
  if (!std::isfinite(t)) throw std::invalid_argument("Trajectory::push_back: non-finite stamp");
  if (!poses_.empty() && !(t > poses_.back().t)) {
    throw std::invalid_argument("Trajectory::push_back: stamp " + std::to_string(t) +
                                " not after " + std::to_string(poses_.back().t));
  }
  poses_.push_back({t, T_world_body});
}

std::optional<SE3> Trajectory::at(double t) const {
  // The negated test also rejects NaN, which would otherwise pass both comparisons.
  if (poses_.empty() || !(t >= poses_.front().t && t <= poses_.back().t)) return std::nullopt;
  const auto it = std::lower_bound(poses_.begin(), poses_.end(), t,
                                   [](const StampedPose& p, double tt) { return p.t < tt; });
  if (it->t == t) return it->T_world_body;
  const auto& b = *it;
  const auto& a = *(it - 1);
  const double s = (t - a.t) / (b.t - a.t);
  return a.T_world_body.interpolate_decoupled(b.T_world_body, s);
}

double Trajectory::path_length() const {
  double len = 0.0;
  for (std::size_t i = 1; i < poses_.size(); ++i) {
    len += (poses_[i].T_world_body.translation() - poses_[i - 1].T_world_body.translation()).norm();
  }
  return len;
}

}  // namespace liotrack
