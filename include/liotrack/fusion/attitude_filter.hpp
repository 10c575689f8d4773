#pragma once
// Optional filtering of the telemetry attitude (seed 001, Sec. V, Fig. 15): the seed's vessel
// had no gyroscopes, so its roll, pitch and yaw oscillated with the waves beyond the true
// motion. Two remedies, both on SO(3) (no Euler-angle wrap problems):
//
//   low_pass:       R <- R Exp(a Log(R^T R_meas)),            a = dt / (tau + dt)
//   complementary:  R_pred = R Exp(omega dt) from the gyro (vessel frame), then
//                   R <- R_pred Exp((1 - b) Log(R_pred^T R_meas)),  b = tau / (tau + dt)
//
// A low-pass filter delays the true attitude (the LiDAR moves with the hull), so use it only to
// remove measurement noise; the complementary filter keeps the gyro's fast motion and the
// telemetry's drift-free level. tau is the time constant (s).

#include <optional>

#include "liotrack/core/config.hpp"
#include "liotrack/geometry/so3.hpp"

namespace liotrack {

enum class AttitudeFilterMode { None, LowPass, Complementary };

inline constexpr EnumNames<AttitudeFilterMode, 3> kAttitudeFilterModeNames{{
    {AttitudeFilterMode::None, "none"},
    {AttitudeFilterMode::LowPass, "low_pass"},
    {AttitudeFilterMode::Complementary, "complementary"},
}};

struct AttitudeFilterConfig {
  AttitudeFilterMode mode = AttitudeFilterMode::None;
  double tau = 0.5;        ///< s, time constant
  double max_dt = 1.0;     ///< s, a longer gap restarts the filter from the measurement

  template <class V>
  void fields(V& v) {
    v("mode", mode, "none|low_pass|complementary", kAttitudeFilterModeNames);
    v("tau", tau, "s, filter time constant");
    v("max_dt", max_dt, "s, a longer gap between samples restarts the filter");
  }
  void validate() const;
};

class AttitudeFilter {
 public:
  explicit AttitudeFilter(const AttitudeFilterConfig& config = {});

  /// A gyro rate (rad/s, vessel frame) at time t; used by the complementary mode only. Samples
  /// must be time-ordered; older ones are ignored.
  void add_gyro(double t, const Vec3& omega_vessel);
  /// A measured attitude R_ned_vessel at time t; returns the filtered attitude. A sample not
  /// after the previous one, or after a gap > max_dt, restarts the filter.
  SO3 update(double t, const SO3& R_meas);
  void reset();

 private:
  AttitudeFilterConfig config_;
  std::optional<double> t_;
  SO3 R_;
  double t_gyro_ = 0.0;     // time up to which the gyro has been integrated into R_pred_
  SO3 R_pred_;              // R_ propagated by the gyro samples since t_
  bool have_gyro_ = false;
};

}  // namespace liotrack
