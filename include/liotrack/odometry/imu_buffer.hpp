#pragma once
// A time-ordered buffer of IMU samples: validation on entry, interpolation, and integration
// of an interval into a preintegration.
//
// Samples are instantaneous readings. Between two samples the signals are linear; before the
// first and after the last they are held. integrate(t0, t1) splits [t0, t1] at the sample
// times and feeds each piece with the (linearly interpolated) reading at its middle, which is
// the trapezoidal rule for the signals and keeps the preintegration second order even with
// KITTI's 10 Hz packets (one per sweep).

#include <deque>
#include <optional>
#include <string>

#include "liotrack/io/sensor_data.hpp"
#include "liotrack/odometry/imu_preintegration.hpp"

namespace liotrack {

class ImuBuffer {
 public:
  /// Adds a sample. Returns a reason (for a warning) instead of adding it when a value is not
  /// finite or its stamp is not after the last one.
  std::optional<std::string> push(const ImuSample& sample);
  /// Drops samples older than t, keeping the last one at or before t (needed to interpolate).
  void discard_before(double t);
  void clear() { samples_.clear(); }

  [[nodiscard]] bool empty() const { return samples_.empty(); }
  [[nodiscard]] std::size_t size() const { return samples_.size(); }
  [[nodiscard]] double front_time() const { return samples_.front().t; }
  [[nodiscard]] double back_time() const { return samples_.back().t; }
  [[nodiscard]] const std::deque<ImuSample>& samples() const { return samples_; }

  /// Reading at t (linear between samples, held outside). Precondition: !empty().
  [[nodiscard]] ImuSample at(double t) const;
  /// The longest stretch of [t0, t1] with no sample inside it or at its ends (s); t1 - t0
  /// when no sample falls in [t0, t1].
  [[nodiscard]] double max_gap(double t0, double t1) const;
  /// Integrates [t0, t1] into pre (see above). Precondition: !empty(), t1 >= t0.
  void integrate(ImuPreintegration& pre, double t0, double t1) const;

 private:
  std::deque<ImuSample> samples_;
};

}  // namespace liotrack
