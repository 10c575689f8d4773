#pragma once
// IMU initialisation: gravity direction (in the world = map frame), gyro bias and velocity.
//
// Static start: the mean specific force is -g seen from the body and the mean gyro reading
// is the gyro bias; the velocity is zero.
//
// Dynamic start (the platform already moves; the visual-inertial alignment of VINS-Mono,
// Qin et al. 2018, Sec. V, with LiDAR odometry poses instead of camera poses, so the scale is
// known): from the body poses (R_k, p_k) of K+1 sweeps tracked LiDAR-only and the
// preintegrations between them,
//   1. gyro bias:  min sum_k |Log(dR_k^T R_k^T R_k+1) - J_dR_bg,k b_g|^2    (linear)
//   2. velocities and gravity (re-integrated with b_g), linear in x = [v_0 .. v_K, g]:
//        v_k dt + 1/2 g dt^2 = p_k+1 - p_k - R_k dp_k
//        v_k+1 - v_k - g dt  = R_k dv_k
//   3. |g| is fixed to its known magnitude and the velocities solved again.
// It fails (with a reason) when the estimated |g| is off by more than gravity_tolerance, or
// when the equations of step 3 leave an RMS residual above max_residual (m/s): too little
// motion or poor poses (a LiDAR pose that jumped absorbs into a tilted gravity, which the
// accelerometer bias then has to explain); the caller retries with later sweeps.

#include <span>
#include <string>
#include <vector>

#include "liotrack/geometry/trajectory.hpp"
#include "liotrack/odometry/imu_buffer.hpp"

namespace liotrack {

struct ImuInitResult {
  bool success = false;
  bool static_start = false;
  Vec3 gravity_world = Vec3::Zero();  ///< m/s^2, world frame
  ImuBiasEstimate bias;                       ///< gyro bias estimated; accelerometer bias left at 0
  std::vector<Vec3> velocities;       ///< m/s, world frame, one per pose (dynamic start)
  double gravity_norm_error = 0.0;    ///< m/s^2, | |g_est| - gravity | before normalisation
  double residual_rms = 0.0;          ///< m/s, of the alignment equations with |g| fixed
  std::string reason;                 ///< why it failed
};

/// Static start from the samples in [t0, t1] with the body attitude R_world_body.
[[nodiscard]] ImuInitResult static_imu_init(const ImuBuffer& imu, double t0, double t1,
                                            const SO3& R_world_body, double gravity);

/// Mean and standard deviation of |acc| and |gyro| readings over [t0, t1] (at the samples).
struct ImuStillness {
  std::size_t samples = 0;
  double acc_std = 0.0;   ///< m/s^2, std of the accelerometer vector (RMS over axes)
  double gyro_std = 0.0;  ///< rad/s
  double gyro_mean = 0.0; ///< rad/s, norm of the mean rate
};
[[nodiscard]] ImuStillness imu_stillness(const ImuBuffer& imu, double t0, double t1);

/// Dynamic start from world-frame body poses at increasing stamps (at least 4) covered by
/// the IMU buffer.
[[nodiscard]] ImuInitResult dynamic_imu_init(std::span<const StampedPose> body_poses,
                                             const ImuBuffer& imu, const ImuNoiseConfig& noise,
                                             double gravity_tolerance, double max_residual);

}  // namespace liotrack
