#pragma once
// Configuration of the LiDAR-inertial odometry pipeline (LioOdometry): one struct with the
// components' configs nested. Units in the comments; docs/odometry.md explains each choice.

#include <string_view>

#include "liotrack/mapping/voxel_hash_map.hpp"
#include "liotrack/odometry/deskew.hpp"
#include "liotrack/odometry/imu_preintegration.hpp"
#include "liotrack/odometry/registration.hpp"
#include "liotrack/odometry/smoother.hpp"

namespace liotrack {

enum class OdometryMode : std::uint8_t {
  Auto,       ///< LIO when IMU samples arrive, LiDAR-only until then
  Lio,        ///< LIO; without IMU data the sweeps are tracked LiDAR-only with a warning
  LidarOnly,  ///< ignore the IMU: constant-velocity prior
};
inline constexpr EnumNames<OdometryMode, 3> kOdometryModeNames{{
    {OdometryMode::Auto, "auto"}, {OdometryMode::Lio, "lio"}, {OdometryMode::LidarOnly, "lidar_only"}}};

/// How the newest sweep enters the window.
enum class LidarFactorKind : std::uint8_t {
  Pose,    ///< the registration result with its information matrix (LidarPoseFactor)
  Points,  ///< its point-to-plane residuals (PointToPlaneFactor)
};
inline constexpr EnumNames<LidarFactorKind, 2> kLidarFactorKindNames{
    {{LidarFactorKind::Pose, "pose"}, {LidarFactorKind::Points, "points"}}};

enum class MapUpdate : std::uint8_t { EverySweep, Keyframes };
inline constexpr EnumNames<MapUpdate, 2> kMapUpdateNames{
    {{MapUpdate::EverySweep, "every_sweep"}, {MapUpdate::Keyframes, "keyframes"}}};

/// LIO-SAM's keyframe policy (surroundingkeyframeAddingDistThreshold / AngleThreshold), plus
/// a time limit so that a standing platform still refreshes its window.
struct KeyframeConfig {
  double distance = 1.0;      ///< m
  double angle = 0.2;         ///< rad
  double max_interval = 1.0;  ///< s

  template <class V>
  void fields(V& v) {
    v("distance", distance, "m, motion that makes a keyframe");
    v("angle", angle, "rad, rotation that makes a keyframe");
    v("max_interval", max_interval, "s, time that makes a keyframe");
  }
  void validate() const;
};

struct OdometryConfig {
  OdometryMode mode = OdometryMode::Auto;
  int num_threads = 1;                ///< threads of registration and solver (overrides theirs)

  // Sweep preprocessing.
  double min_range = 1.0;             ///< m, closer points are dropped (the platform itself)
  double max_range = 100.0;           ///< m
  double map_voxel = 0.5;             ///< m, sweep downsampling for the map (and output)
  double registration_voxel = 1.5;    ///< m, sweep downsampling for registration
  // Coarse to fine: after the registration at registration_voxel, fine_iterations more
  // Gauss-Newton iterations with the sweep downsampled at fine_registration_voxel, from the
  // coarse pose. The sweep's weight in the window (information, point weights) stays that of
  // the coarse stage.
  double fine_registration_voxel = 0.0;  ///< m, 0: no fine stage
  int fine_iterations = 2;
  int min_points = 100;               ///< fewer registration points: the sweep is not registered

  VoxelHashMapConfig map{0.5, 20, 0.0, 100.0};  ///< 0.5 m voxels measured best on KITTI
  RegistrationConfig registration;
  DeskewConfig deskew;
  ImuNoiseConfig imu;
  SmootherConfig smoother;
  KeyframeConfig keyframes;

  // Adaptive robust kernel (KISS-ICP's adaptive threshold): c = clamp(sigma / 3,
  // registration.kernel_scale, 1 m), sigma the RMS deviation of the registered pose from the
  // prediction (translation plus rotation at 30 m) over the sweeps that moved.
  double initial_model_error = 1.0;   ///< m, sigma before any deviation is measured
  double min_motion = 0.1;            ///< m, sweeps that moved less do not update sigma

  // Window.
  int window_size = 10;                       ///< states kept (keyframes plus the newest sweep)
  LidarFactorKind lidar_factor = LidarFactorKind::Pose;
  double lidar_information_scale = 0.1;       ///< multiplies the registration information
  MapUpdate map_update = MapUpdate::EverySweep;

  // IMU use and initialisation.
  double max_imu_gap = 0.25;                  ///< s, longer gaps are warned and inflate the factor
  double imu_timeout = 1.0;                   ///< s without IMU data: LiDAR-only until it returns
  double reintegrate_acc_bias = 0.05;         ///< m/s^2, bias change that re-integrates a factor
  double reintegrate_gyro_bias = 0.005;       ///< rad/s
  double init_duration = 1.0;                 ///< s of LiDAR-only tracking before IMU initialisation
  double static_max_motion = 0.05;            ///< m, LiDAR motion below which the start is static
  double static_max_gyro_std = 0.02;          ///< rad/s
  double static_max_acc_std = 0.2;            ///< m/s^2
  double init_gravity_tolerance = 0.3;        ///< m/s^2, dynamic initialisation's |g| check
  double init_max_residual = 0.2;             ///< m/s, dynamic initialisation's consistency check
  double prior_velocity_sigma = 0.5;          ///< m/s, prior of the first LIO state
  double prior_acc_bias_sigma = 0.2;          ///< m/s^2
  double prior_gyro_bias_sigma = 0.01;        ///< rad/s
  // A start at speed: the first sweep's velocity from a GNSS/INS fix with velocity and attitude
  // (KITTI's OXTS, a vessel's telemetry) instead of zero; not in lidar_only mode.
  bool gnss_initial_velocity = true;
  double gnss_velocity_sigma = 0.5;           ///< m/s, 1-sigma of that initial velocity

  // LiDAR-only motion prior (white-noise-on-acceleration densities).
  double cv_acc_sigma = 4.0;                  ///< m/s^2/sqrt(Hz)
  double cv_angacc_sigma = 1.0;               ///< rad/s^2/sqrt(Hz)

  // GNSS.
  bool use_gnss = false;
  double gnss_std_scale = 1.0;                ///< multiplies the fixes' position_std
  Vec3 gnss_lever_arm = Vec3::Zero();         ///< m, antenna in the IMU frame
  double gnss_max_time_offset = 0.05;         ///< s, fix to sweep stamp
  double gnss_huber = 3.0;                    ///< whitened residual where Huber starts
  double gnss_correction_walk = 0.1;          ///< m/sqrt(s), random walk of the map-to-world correction
  double gnss_correction_walk_rotation = 0.002;  ///< rad/sqrt(s)

  // Sanity.
  double max_speed = 70.0;                    ///< m/s, faster: the estimate is reset (warning)
  double max_sweep_gap = 0.5;                 ///< s, longer gaps between sweeps are warned
  bool output_deskewed = false;               ///< OdometryStep::deskewed holds the sweep

  template <class V>
  void fields(V& v) {
    v("mode", mode, "auto|lio|lidar_only", kOdometryModeNames);
    v("num_threads", num_threads, "threads of registration and solver");
    v("min_range", min_range, "m, closer points are dropped");
    v("max_range", max_range, "m, farther points are dropped");
    v("map_voxel", map_voxel, "m, sweep downsampling for the map");
    v("registration_voxel", registration_voxel, "m, sweep downsampling for registration");
    v("fine_registration_voxel", fine_registration_voxel, "m, sweep downsampling of a fine registration stage (0: none)");
    v("fine_iterations", fine_iterations, "Gauss-Newton iterations of the fine stage");
    v("min_points", min_points, "fewer registration points: the sweep is not registered");
    v("map", map, "the local voxel map");
    v("registration", registration, "scan-to-map registration");
    v("deskew", deskew, "motion compensation");
    v("imu", imu, "IMU noise");
    v("smoother", smoother, "the window's solver");
    v("keyframes", keyframes, "keyframe policy");
    v("initial_model_error", initial_model_error, "m, prediction error assumed at the start");
    v("min_motion", min_motion, "m, motion below which the prediction error is not sampled");
    v("window_size", window_size, "states in the window");
    v("lidar_factor", lidar_factor, "pose|points: how a sweep enters the window", kLidarFactorKindNames);
    v("lidar_information_scale", lidar_information_scale, "multiplies the registration information");
    v("map_update", map_update, "every_sweep|keyframes", kMapUpdateNames);
    v("max_imu_gap", max_imu_gap, "s, IMU gaps that are warned");
    v("imu_timeout", imu_timeout, "s without IMU before LiDAR-only");
    v("reintegrate_acc_bias", reintegrate_acc_bias, "m/s^2, bias change that re-integrates");
    v("reintegrate_gyro_bias", reintegrate_gyro_bias, "rad/s, bias change that re-integrates");
    v("init_duration", init_duration, "s of tracking before IMU initialisation");
    v("static_max_motion", static_max_motion, "m, LiDAR motion of a static start");
    v("static_max_gyro_std", static_max_gyro_std, "rad/s, gyro spread of a static start");
    v("static_max_acc_std", static_max_acc_std, "m/s^2, accelerometer spread of a static start");
    v("init_gravity_tolerance", init_gravity_tolerance, "m/s^2, |g| check of dynamic init");
    v("init_max_residual", init_max_residual, "m/s, consistency check of dynamic init");
    v("prior_velocity_sigma", prior_velocity_sigma, "m/s, first LIO state's velocity prior");
    v("prior_acc_bias_sigma", prior_acc_bias_sigma, "m/s^2, first state's accelerometer bias prior");
    v("prior_gyro_bias_sigma", prior_gyro_bias_sigma, "rad/s, first state's gyro bias prior");
    v("gnss_initial_velocity", gnss_initial_velocity, "start from a GNSS/INS fix's velocity (not lidar_only)");
    v("gnss_velocity_sigma", gnss_velocity_sigma, "m/s, 1-sigma of that initial velocity");
    v("cv_acc_sigma", cv_acc_sigma, "m/s^2/sqrt(Hz), LiDAR-only acceleration noise");
    v("cv_angacc_sigma", cv_angacc_sigma, "rad/s^2/sqrt(Hz), LiDAR-only angular acceleration noise");
    v("use_gnss", use_gnss, "add GNSS position factors");
    v("gnss_std_scale", gnss_std_scale, "multiplies the fixes' standard deviations");
    v("gnss_lever_arm", gnss_lever_arm, "m, antenna in the IMU frame");
    v("gnss_max_time_offset", gnss_max_time_offset, "s, fix to sweep time difference");
    v("gnss_huber", gnss_huber, "whitened GNSS residual where Huber starts");
    v("gnss_correction_walk", gnss_correction_walk, "m/sqrt(s), drift allowed between map and GNSS");
    v("gnss_correction_walk_rotation", gnss_correction_walk_rotation, "rad/sqrt(s), rotational drift allowed");
    v("max_speed", max_speed, "m/s, faster estimates are reset");
    v("max_sweep_gap", max_sweep_gap, "s, sweep gaps that are warned");
    v("output_deskewed", output_deskewed, "return the de-skewed sweeps");
  }
  void validate() const;
};

/// Named presets: "default" (sweeps with per-point times or raw spinning sweeps: de-skew on)
/// and "kitti" (KITTI's sweeps are already motion-compensated: de-skew off; the 10 Hz OXTS
/// gyro gets 5e-3 rad/s/sqrt(Hz) of noise and the accelerometer 1.0 m/s^2/sqrt(Hz); the
/// HDL-64's planes take up to 10 neighbours with thickness weights, and a fine stage at
/// 0.75 m follows the 1.5 m registration). config/kitti_hdl64.yaml holds the same values.
/// Throws ConfigError("preset") for another name.
[[nodiscard]] OdometryConfig odometry_preset(std::string_view name);

}  // namespace liotrack
