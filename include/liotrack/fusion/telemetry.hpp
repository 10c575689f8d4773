#pragma once
// Platform pose from telemetry (seed 001, Sec. IV-C1): latitude/longitude -> UTM (GeographicLib,
// WGS84) -> a local North-East-Down frame at an origin fix, with the attitude as R_ned_vessel.
//
//   NED of a fix:  n = N - N0,  e = E - E0,  d = -(alt - alt0)    (UTM easting E, northing N:
//                  "switching x and y, and inverting z" of the seed)
//   vessel frame:  x forward, y right, z down (FRD). A NedFrd attitude is R_ned_vessel =
//                  Rz(yaw) Ry(pitch) Rx(roll); an EnuFlu one (KITTI OXTS) is converted by
//                  R_ned_vessel = R_ned_enu R_enu_flu R_flu_frd.
//   grid north:    UTM's grid north is at bearing gamma (meridian convergence) from true north;
//                  with grid_yaw the attitude is turned by -gamma about down, so that headings
//                  and positions share the grid axes (exact to the projection's scale).
//   LiDAR mount:   lidar_axes names the LiDAR's x, y, z as vessel directions (F/B, R/L, D/U);
//                  the seed's LiDAR is x right, y forward, z up: "RFU". Then the extra rotation
//                  mount_rpy and the LiDAR origin lever_arm (vessel frame): T_vessel_lidar.
//
// Every zone is the origin's (forced), so a trip across a zone border stays continuous.

#include <optional>
#include <string>

#include "liotrack/core/config.hpp"
#include "liotrack/core/warnings.hpp"
#include "liotrack/fusion/attitude_filter.hpp"
#include "liotrack/fusion/position_filter.hpp"
#include "liotrack/geometry/trajectory.hpp"
#include "liotrack/io/sensor_data.hpp"

namespace liotrack {

struct TelemetryConfig {
  std::string lidar_axes = "RFU";      ///< LiDAR x, y, z as vessel directions (seed: RFU)
  Vec3 mount_rpy = Vec3::Zero();       ///< rad, extra LiDAR rotation (R = Rz Ry Rx) after the axes
  Vec3 lever_arm = Vec3::Zero();       ///< m, LiDAR origin in the vessel frame (FRD)
  bool origin_from_first_fix = true;   ///< else the origin_* fields
  double origin_latitude = 0.0;        ///< deg
  double origin_longitude = 0.0;       ///< deg
  double origin_altitude = 0.0;        ///< m
  bool grid_yaw = true;                ///< turn headings from true to UTM grid north
  double max_gap = 0.5;                ///< s, longest interval between fixes to interpolate over
  double max_extrapolation = 0.15;     ///< s, hold the first/last fix this long beyond it
  AttitudeFilterConfig attitude;       ///< optional filtering of roll, pitch, yaw
  /// Constant-velocity Kalman filter of the fix positions (position_filter.hpp; per NED axis,
  /// causal, fusing the fix velocity when given): white acceleration of this density, 0 = off
  /// (raw fixes). Restarted after a gap > max_gap.
  double position_sigma_acc = 1.0;     ///< m/s^2/sqrt(Hz)
  double position_sigma = 0.0;         ///< m, 1-sigma fix noise for it (0: each fix's position_std)
  double velocity_sigma = 0.1;         ///< m/s, 1-sigma of the fix velocity (0: velocity not used)
  double position_gate_chi2 = 16.27;   ///< fix rejected above this innovation chi2 (3 dof); 0 = off
  int position_max_rejections = 10;    ///< rejected fixes in a row before the filter restarts

  template <class V>
  void fields(V& v) {
    v("lidar_axes", lidar_axes, "LiDAR x,y,z as vessel directions F/B R/L D/U (seed: RFU)");
    v("mount_rpy", mount_rpy, "rad, extra LiDAR rotation after the axis mapping");
    v("lever_arm", lever_arm, "m, LiDAR origin in the vessel frame (x fwd, y right, z down)");
    v("origin_from_first_fix", origin_from_first_fix, "NED origin at the first valid fix");
    v("origin_latitude", origin_latitude, "deg, NED origin when not the first fix");
    v("origin_longitude", origin_longitude, "deg, NED origin when not the first fix");
    v("origin_altitude", origin_altitude, "m, NED origin when not the first fix");
    v("grid_yaw", grid_yaw, "rotate headings by the UTM meridian convergence");
    v("max_gap", max_gap, "s, longest gap between fixes that is interpolated");
    v("max_extrapolation", max_extrapolation, "s, how long the first/last fix is held");
    v("attitude", attitude, "attitude filtering");
    v("position_sigma_acc", position_sigma_acc, "m/s^2/sqrt(Hz), constant-velocity filter of the fix positions, 0 = off");
    v("position_sigma", position_sigma, "m, fix position noise for that filter (0: the fixes' own std)");
    v("velocity_sigma", velocity_sigma, "m/s, fix velocity noise for that filter (0: velocities not used)");
    v("position_gate_chi2", position_gate_chi2, "chi2 (3 dof) above which a fix position is rejected, 0 = no gate");
    v("position_max_rejections", position_max_rejections, "rejected fixes in a row before the filter restarts");
  }
  void validate() const;
};

/// Rotation R_vessel_sensor of a sensor whose x, y, z point along the vessel directions named
/// by three letters (F forward, B back, R right, L left, D down, U up), e.g. "RFU". Throws
/// ConfigError("lidar_axes") unless they form a right-handed frame.
[[nodiscard]] SO3 axes_rotation(const std::string& axes);

/// A point in UTM: zone (1-60; 0 for UPS), hemisphere, easting/northing (m) and the meridian
/// convergence gamma (rad, bearing of grid north clockwise from true north).
struct UtmPoint {
  int zone = 0;
  bool north = true;
  double easting = 0.0;
  double northing = 0.0;
  double convergence = 0.0;
};

/// UTM of a WGS84 position in its standard zone, or in `zone` when >= 0 (forced zone).
/// Throws std::invalid_argument for non-finite or out-of-range latitude/longitude.
[[nodiscard]] UtmPoint to_utm(double latitude_deg, double longitude_deg, int zone = -1);

/// Converts fixes into T_ned_vessel / T_ned_lidar and keeps them as a trajectory.
class TelemetryProjector {
 public:
  explicit TelemetryProjector(const TelemetryConfig& config = {});

  /// Overrides the mount of the configuration (e.g. KITTI: R_frd_flu * T_imu_lidar).
  void set_T_vessel_lidar(const SE3& T_vessel_lidar) { T_vessel_lidar_ = T_vessel_lidar; }
  [[nodiscard]] const SE3& T_vessel_lidar() const { return T_vessel_lidar_; }

  /// The pose of one fix (no filtering, no storage); sets the origin on the first call when
  /// origin_from_first_fix. nullopt with a warning for a fix with non-finite or out-of-range
  /// latitude/longitude/altitude, or without (or with non-finite) attitude.
  std::optional<SE3> T_ned_vessel(const GnssFix& fix, const WarningSink& warn_sink = {});

  /// Adds a fix to the trajectory (attitude and position filtered). Skips with a warning:
  /// invalid fixes (as above) and fixes not after the previous one; warns when the position
  /// filter rejects a fix's position (the fix is still added, at the predicted position).
  /// Returns whether it was added. The fix velocity (true ENU) is turned to grid NED.
  bool add(const GnssFix& fix, const WarningSink& warn_sink = {});
  /// A gyro rate (rad/s, vessel frame) for the complementary attitude filter.
  void add_gyro(double t, const Vec3& omega_vessel) { filter_.add_gyro(t, omega_vessel); }

  /// Vessel pose at time t interpolated between the stored fixes. nullopt with a warning when
  /// the two fixes around t are more than max_gap apart (a telemetry gap), or t lies more than
  /// max_extrapolation outside the stored fixes.
  std::optional<SE3> T_ned_vessel_at(double t, const WarningSink& warn_sink = {}) const;
  std::optional<SE3> T_ned_lidar_at(double t, const WarningSink& warn_sink = {}) const;

  /// Fix positions rejected by the position filter's gate.
  [[nodiscard]] std::size_t rejected_positions() const {
    return position_filter_ ? position_filter_->rejected() : 0;
  }
  /// The stored (filtered) fixes as T_ned_vessel.
  [[nodiscard]] const Trajectory& trajectory() const { return trajectory_; }
  [[nodiscard]] const std::optional<UtmPoint>& origin() const { return origin_; }
  [[nodiscard]] double origin_altitude() const { return origin_altitude_; }

 private:
  TelemetryConfig config_;
  SE3 T_vessel_lidar_;
  std::optional<UtmPoint> origin_;
  double origin_altitude_ = 0.0;
  AttitudeFilter filter_;
  Trajectory trajectory_;
  std::optional<PositionFilter> position_filter_;  // when position_sigma_acc > 0
  // The NED pose of a fix and the meridian convergence there (rad), or nullopt (warned).
  struct Projected {
    SE3 T_ned_vessel;
    double convergence = 0.0;
  };
  std::optional<Projected> project(const GnssFix& fix, const WarningSink& warn_sink);
};

}  // namespace liotrack
