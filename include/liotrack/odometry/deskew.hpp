#pragma once
// De-skewing (motion compensation) of a sweep: every point is moved from the LiDAR pose at
// its capture time to the LiDAR pose at the sweep's reference time (the stamp),
//   p_ref = T_ref_lidar(t) p,
// with the sensor motion over the sweep from the IMU (gyro and accelerometer integrated from
// the stamp, with the state's velocity and bias) or, without an IMU, from a constant twist
// (the last estimate's velocity, as KISS-ICP). The motion is sampled on a grid of
// `table_size` instants and interpolated per point (linear in R and t between grid
// instants: below 1e-6 rad of error for 1 rad/s and 100 steps a 0.1 s sweep).
//
// Per-point times come from the cloud (PointCloud::time, s relative to the stamp) or, when a
// data set has none (KITTI), from azimuth: a scanner turning `clockwise` (seen from above,
// as Velodynes do) that faces `reference_azimuth` at the stamp captures a point of azimuth a
// at  t = -sign * wrap(a - reference_azimuth) / (2 pi) * scan_period,  sign = +1 clockwise.

#include <span>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/odometry/imu_buffer.hpp"

namespace liotrack {

enum class PointTimeSource : std::uint8_t {
  Auto,     ///< the cloud's per-point times when present, otherwise azimuth
  Data,     ///< the cloud's per-point times; a sweep without them is not de-skewed (warning)
  Azimuth,  ///< always from azimuth
};
inline constexpr EnumNames<PointTimeSource, 3> kPointTimeSourceNames{{
    {PointTimeSource::Auto, "auto"},
    {PointTimeSource::Data, "data"},
    {PointTimeSource::Azimuth, "azimuth"},
}};

struct DeskewConfig {
  bool enabled = true;
  PointTimeSource time_source = PointTimeSource::Auto;
  double scan_period = 0.1;        ///< s, one revolution
  double reference_azimuth = 0.0;  ///< rad, azimuth (atan2(y, x), LiDAR frame) scanned at the stamp
  bool clockwise = true;           ///< rotation seen from above (Velodyne: clockwise)
  int table_size = 100;            ///< motion samples over a sweep

  template <class V>
  void fields(V& v) {
    v("enabled", enabled, "motion-compensate the sweeps");
    v("time_source", time_source, "auto|data|azimuth: where per-point times come from",
      kPointTimeSourceNames);
    v("scan_period", scan_period, "s, one revolution of the scanner");
    v("reference_azimuth", reference_azimuth, "rad, azimuth scanned at the sweep's stamp");
    v("clockwise", clockwise, "the scanner turns clockwise seen from above");
    v("table_size", table_size, "motion samples per sweep");
  }
  void validate() const;
};

/// Capture times from azimuth, s relative to the stamp, in (-period/2, period/2].
[[nodiscard]] std::vector<float> azimuth_times(std::span<const Vec3> points, const DeskewConfig& config);

/// The LiDAR's motion during a sweep, T_ref_lidar(t) with t relative to the stamp.
class SweepMotion {
 public:
  /// No motion.
  SweepMotion() = default;
  /// Constant body twist xi = [v; w] of the LiDAR (LiDAR frame): T(t) = Exp(t xi).
  static SweepMotion constant_twist(const Vec6& twist_lidar, double t_min, double t_max, int table_size);
  /// Integrates the IMU from the stamp (backwards and forwards) with the body state there:
  /// R_world_body and v_world at the stamp, the bias and world gravity. Body = IMU frame.
  static SweepMotion from_imu(const ImuBuffer& imu, double stamp, const NavState& state_at_stamp,
                              const Vec3& gravity_world, const SE3& T_body_lidar, double t_min,
                              double t_max, int table_size);

  [[nodiscard]] SE3 at(double t) const;
  /// Moves the points (LiDAR frame at their times) to the LiDAR frame at the stamp.
  void apply(std::span<Vec3> points, std::span<const float> times) const;
  [[nodiscard]] bool is_identity() const { return poses_.empty(); }

 private:
  double t0_ = 0.0;
  double step_ = 0.0;
  std::vector<Mat3> R_;
  std::vector<Vec3> t_;
  std::vector<SE3> poses_;
};

}  // namespace liotrack
