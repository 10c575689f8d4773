#pragma once
// GNSS / telemetry: the body (IMU) origin as latitude, longitude, altitude and the body
// attitude, with noise, at the GNSS rate.
//
// World frame = East-North-Up aligned with the UTM grid at the origin: a world point (x, y, z)
// is UTM (E0 + x, N0 + y) in the origin's zone, altitude alt0 + z (WGS84 via GeographicLib).
// The attitude is referenced to true north, as a real INS or compass reports it (the grid
// heading turned by the meridian convergence gamma), either as EnuFlu (KITTI OXTS style) or
// as NedFrd roll/pitch/yaw of a vessel.
//
// Telemetry without gyroscopes (seed 001, Sec. V and Fig. 15): the attitude can lag the truth
// through a first-order low-pass (attitude_lag, s), and a roll error leaks into yaw
// (yaw_tilt_coupling, rad/rad), on top of white attitude noise.

#include <cstdint>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/io/sensor_data.hpp"
#include "liotrack/sim/spline_trajectory.hpp"

namespace liotrack {

inline constexpr EnumNames<AttitudeConvention, 2> kAttitudeConventionNames{{
    {AttitudeConvention::EnuFlu, "enu"},
    {AttitudeConvention::NedFrd, "ned"},
}};

struct GnssConfig {
  bool enabled = true;
  double rate = 10.0;                    ///< Hz
  double origin_latitude = 49.011;       ///< deg (Karlsruhe, KITTI)
  double origin_longitude = 8.4235;      ///< deg
  double origin_altitude = 112.0;        ///< m
  double horizontal_noise = 0.3;         ///< m, 1-sigma east/north
  double vertical_noise = 0.5;           ///< m, 1-sigma up
  double attitude_noise = 0.2;           ///< deg, 1-sigma roll/pitch
  double yaw_noise = 0.5;                ///< deg, 1-sigma yaw
  double velocity_noise = 0.05;          ///< m/s, 1-sigma per axis
  AttitudeConvention attitude_convention = AttitudeConvention::EnuFlu;
  double attitude_lag = 0.0;             ///< s, first-order lag of the reported attitude
  double yaw_tilt_coupling = 0.0;        ///< rad of yaw error per rad of roll error

  template <class V>
  void fields(V& v) {
    v("enabled", enabled, "simulate GNSS/telemetry");
    v("rate", rate, "Hz");
    v("origin_latitude", origin_latitude, "deg, WGS84 latitude of the world origin");
    v("origin_longitude", origin_longitude, "deg, WGS84 longitude of the world origin");
    v("origin_altitude", origin_altitude, "m, altitude of the world origin");
    v("horizontal_noise", horizontal_noise, "m, 1-sigma east/north noise");
    v("vertical_noise", vertical_noise, "m, 1-sigma altitude noise");
    v("attitude_noise", attitude_noise, "deg, 1-sigma roll/pitch noise");
    v("yaw_noise", yaw_noise, "deg, 1-sigma yaw noise");
    v("velocity_noise", velocity_noise, "m/s, 1-sigma velocity noise");
    v("attitude_convention", attitude_convention, "enu|ned", kAttitudeConventionNames);
    v("attitude_lag", attitude_lag, "s, low-pass time constant of the reported attitude");
    v("yaw_tilt_coupling", yaw_tilt_coupling, "rad/rad, roll error leaking into yaw");
  }
  void validate() const;
};

class GnssModel {
 public:
  explicit GnssModel(GnssConfig config);
  [[nodiscard]] const GnssConfig& config() const { return config_; }

  /// (latitude deg, longitude deg, altitude m) of a world point.
  [[nodiscard]] Vec3 to_lla(const Vec3& p_world) const;
  /// Inverse of to_lla (in the origin's UTM zone).
  [[nodiscard]] Vec3 to_world(double latitude, double longitude, double altitude) const;
  /// Meridian convergence at the origin (rad): bearing of grid north east of true north.
  [[nodiscard]] double convergence() const { return gamma_; }
  /// Noise-free attitude (roll, pitch, yaw; rad) of a world-frame body rotation as reported.
  [[nodiscard]] Vec3 reported_rpy(const SO3& R_world_body) const;

  /// Fixes at k / rate for t0 <= k / rate <= t1.
  [[nodiscard]] std::vector<GnssFix> generate(const SplineTrajectory& body, double t0, double t1,
                                              std::uint64_t seed) const;

 private:
  GnssConfig config_;
  int zone_ = 0;
  bool north_ = true;
  double e0_ = 0.0;
  double n0_ = 0.0;
  double gamma_ = 0.0;
};

}  // namespace liotrack
