#include "liotrack/fusion/sweep_merger.hpp"

#include <cmath>
#include <sstream>

namespace liotrack {

void SweepMergerConfig::validate() const {
  require(num_sweeps >= 1 && num_sweeps <= 16, "num_sweeps", "must be in [1, 16]");
  require(std::isfinite(max_age) && max_age >= 0.0, "max_age", "must be finite and >= 0");
}

SweepMerger::SweepMerger(const SweepMergerConfig& config) : config_(config) { config_.validate(); }

void SweepMerger::add(std::vector<Vec3> points, const SE3& T_inertial_lidar, double stamp,
                      const WarningSink& sink) {
  if (!std::isfinite(stamp)) {
    warn(sink, "sweep merger: non-finite stamp; history cleared, sweep not stored");
    sweeps_.clear();
    return;
  }
  if (!sweeps_.empty() && !(stamp > sweeps_.front().stamp)) {
    std::ostringstream os;
    os.precision(10);
    os << "sweep merger: stamp " << stamp << " s is not after the previous " << sweeps_.front().stamp
       << " s (time jump); merge history cleared";
    warn(sink, os.str());
    sweeps_.clear();
  }
  sweeps_.push_front({std::move(points), T_inertial_lidar, stamp});
  while (sweeps_.size() > static_cast<std::size_t>(config_.num_sweeps)) sweeps_.pop_back();
  while (sweeps_.size() > 1 && stamp - sweeps_.back().stamp > config_.max_age) sweeps_.pop_back();
}

MergedSweeps SweepMerger::merged() const {
  MergedSweeps out;
  if (sweeps_.empty()) return out;
  std::size_t n = 0;
  for (const Sweep& s : sweeps_) n += s.points.size();
  out.points.reserve(n);
  out.age.reserve(n);
  out.source.reserve(n);
  const Sweep& now = sweeps_.front();
  const SE3 T_now_inertial = now.T_inertial_lidar.inverse();
  for (const Sweep& s : sweeps_) {
    const float age = static_cast<float>(now.stamp - s.stamp);
    const SE3 T_now_k = T_now_inertial * s.T_inertial_lidar;
    const Mat3 R = T_now_k.rotation();
    const Vec3 t = T_now_k.translation();
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      out.points.push_back(R * s.points[i] + t);
      out.age.push_back(age);
      out.source.push_back(static_cast<std::uint32_t>(i));
    }
  }
  out.num_sweeps = sweeps_.size();
  return out;
}

}  // namespace liotrack
