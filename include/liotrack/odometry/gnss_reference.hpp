#pragma once
// The link between GNSS fixes and the odometry's world frame: a local ENU frame at the first
// fix (GeographicLib's LocalCartesian, exact on the WGS84 ellipsoid) and the rigid transform
// T_world_enu, fixed at the first fix that carries an attitude (an INS such as KITTI's OXTS,
// or a vessel's telemetry):
//   T_world_enu = T_world_imu * T_enu_imu^-1,  T_enu_imu = (R(rpy), p_enu(fix) - R l)
// with the antenna at lever arm l in the IMU frame. The attitude is ENU/FLU or NED/FRD
// (AttitudeConvention); NED/FRD is converted as R_enu_ned R_ned_frd R_frd_flu.

#include <memory>
#include <optional>
#include <string>

#include "liotrack/io/sensor_data.hpp"

namespace liotrack {

/// A fix in the local ENU frame.
struct GnssMeasurement {
  double t = 0.0;                    ///< s
  Vec3 p_enu = Vec3::Zero();         ///< m, antenna position
  Mat3 covariance = Mat3::Identity();///< m^2, ENU
  std::optional<SO3> R_enu_imu;      ///< the fix's attitude, when it has one
};

class GnssReference {
 public:
  GnssReference();
  ~GnssReference();
  GnssReference(GnssReference&&) noexcept;
  GnssReference& operator=(GnssReference&&) noexcept;

  /// The fix in ENU (the first usable fix sets the ENU origin), its position_std scaled by
  /// std_scale. nullopt, with the reason in *why, for a non-finite value or a non-positive std.
  std::optional<GnssMeasurement> measure(const GnssFix& fix, double std_scale, std::string* why = nullptr);

  /// Fixes T_world_enu from a measurement with an attitude and the IMU pose at its time;
  /// returns false (nothing changes) when the measurement has no attitude.
  bool align(const GnssMeasurement& m, const SE3& T_world_imu, const Vec3& lever_arm_imu);
  [[nodiscard]] bool aligned() const { return T_world_enu_.has_value(); }
  [[nodiscard]] const SE3& T_world_enu() const { return *T_world_enu_; }

  /// The measurement in the world frame: position and covariance (R Sigma R^T).
  [[nodiscard]] Vec3 position_world(const GnssMeasurement& m) const;
  [[nodiscard]] Mat3 covariance_world(const GnssMeasurement& m) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::optional<SE3> T_world_enu_;
};

/// R_enu_imu of a fix's rpy (std::invalid_argument when it has none).
[[nodiscard]] SO3 fix_attitude_enu(const GnssFix& fix);

}  // namespace liotrack
