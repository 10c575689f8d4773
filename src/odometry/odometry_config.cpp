#include "liotrack/odometry/odometry_config.hpp"

#include <cmath>
#include <string>

namespace liotrack {

void KeyframeConfig::validate() const {
  require(std::isfinite(distance) && distance > 0.0, "distance", "must be > 0");
  require(std::isfinite(angle) && angle > 0.0, "angle", "must be > 0");
  require(std::isfinite(max_interval) && max_interval > 0.0, "max_interval", "must be > 0");
}

void OdometryConfig::validate() const {
  const auto pos = [](double x) { return std::isfinite(x) && x > 0.0; };
  require(num_threads >= 1 && num_threads <= 256, "num_threads", "must be in [1, 256]");
  require(std::isfinite(min_range) && min_range >= 0.0, "min_range", "must be >= 0");
  require(std::isfinite(max_range) && max_range > min_range, "max_range", "must be > min_range");
  require(pos(map_voxel), "map_voxel", "must be > 0");
  require(pos(registration_voxel), "registration_voxel", "must be > 0");
  require(std::isfinite(fine_registration_voxel) && fine_registration_voxel >= 0.0, "fine_registration_voxel",
          "must be >= 0");
  require(fine_iterations >= 1 && fine_iterations <= 1000, "fine_iterations", "must be in [1, 1000]");
  require(min_points >= 10, "min_points", "must be >= 10");
  map.validate();
  registration.validate();
  deskew.validate();
  imu.validate();
  smoother.validate();
  keyframes.validate();
  require(pos(initial_model_error), "initial_model_error", "must be > 0");
  require(std::isfinite(min_motion) && min_motion >= 0.0, "min_motion", "must be >= 0");
  require(window_size >= 2 && window_size <= 200, "window_size", "must be in [2, 200]");
  require(pos(lidar_information_scale), "lidar_information_scale", "must be > 0");
  require(pos(max_imu_gap), "max_imu_gap", "must be > 0");
  require(pos(imu_timeout) && imu_timeout >= max_imu_gap, "imu_timeout", "must be >= max_imu_gap");
  require(pos(reintegrate_acc_bias), "reintegrate_acc_bias", "must be > 0");
  require(pos(reintegrate_gyro_bias), "reintegrate_gyro_bias", "must be > 0");
  require(pos(init_duration), "init_duration", "must be > 0");
  require(pos(static_max_motion), "static_max_motion", "must be > 0");
  require(pos(static_max_gyro_std), "static_max_gyro_std", "must be > 0");
  require(pos(static_max_acc_std), "static_max_acc_std", "must be > 0");
  require(pos(init_gravity_tolerance), "init_gravity_tolerance", "must be > 0");
  require(pos(init_max_residual), "init_max_residual", "must be > 0");
  require(pos(prior_velocity_sigma), "prior_velocity_sigma", "must be > 0");
  require(pos(prior_acc_bias_sigma), "prior_acc_bias_sigma", "must be > 0");
  require(pos(prior_gyro_bias_sigma), "prior_gyro_bias_sigma", "must be > 0");
  require(pos(cv_acc_sigma), "cv_acc_sigma", "must be > 0");
  require(pos(cv_angacc_sigma), "cv_angacc_sigma", "must be > 0");
  require(pos(gnss_velocity_sigma), "gnss_velocity_sigma", "must be > 0");
  require(pos(gnss_std_scale), "gnss_std_scale", "must be > 0");
  require(gnss_lever_arm.allFinite(), "gnss_lever_arm", "must be finite");
  require(pos(gnss_max_time_offset), "gnss_max_time_offset", "must be > 0");
  require(pos(gnss_huber), "gnss_huber", "must be > 0");
  require(pos(gnss_correction_walk), "gnss_correction_walk", "must be > 0");
  require(pos(gnss_correction_walk_rotation), "gnss_correction_walk_rotation", "must be > 0");
  require(pos(max_speed), "max_speed", "must be > 0");
  require(pos(max_sweep_gap), "max_sweep_gap", "must be > 0");
}

OdometryConfig odometry_preset(std::string_view name) {
  OdometryConfig cfg;
  if (name == "default") return cfg;
  if (name == "kitti") {
    // KITTI sweeps are already motion-compensated (docs/formats.md, docs/odometry.md): an
    // azimuth de-skew shears them again and costs accuracy.
    cfg.deskew.enabled = false;
    // One OXTS packet a sweep (10 Hz): integrating the gyro over 0.1 s steps misses the rate's
    // changes within a step (the car pitches at ~1 Hz), an error that acts as extra gyro noise.
    cfg.imu.gyro_noise = 5e-3;
    // The packet stamps jitter by +-5 ms around the steady scanner (docs/kitti.md): about
    // +-0.025 m of position a step at 5 m/s, which the default accelerometer noise (0.02) does
    // not cover, so the IMU pulled LIO below LiDAR-only on APE and parked cars; with 1.0 LIO is
    // at least as good on APE, RPE per frame and parked cars of the full run of 0000
    // (docs/kitti.md).
    cfg.imu.accel_noise = 1.0;
    // The HDL-64's dense sweeps (docs/kitti.md, "The registration of the kitti preset"): planes
    // from up to 10 map points within 1 m, weighted by their thickness (1 cm), and 3 more
    // iterations on the sweep at 0.75 m after the 1.5 m solution. On 0000 every LiDAR-only
    // figure but the parked cars (+4 mm) improves, and LIO's APE and RPE do, for 1.7-1.9x the
    // odometry's time (23.5-34 ms a sweep on the slow 2-core machine, around the 30 ms floor).
    cfg.registration.max_neighbors = 10;
    cfg.registration.plane_thickness = 0.01;
    cfg.fine_registration_voxel = 0.75;
    cfg.fine_iterations = 3;
    return cfg;
  }
  throw ConfigError("preset", "unknown odometry preset '" + std::string(name) + "' (default|kitti)");
}

}  // namespace liotrack
