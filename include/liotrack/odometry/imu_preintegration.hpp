#pragma once
// IMU preintegration on the manifold (Forster, Carlone, Dellaert, Scaramuzza, "On-Manifold
// Preintegration for Real-Time Visual-Inertial Odometry", IEEE T-RO 33(1), 2017).
//
// Between the states i and j, with bias estimate b (the linearisation point):
//   dR_ij = prod_k Exp((w_k - b_g) dt)                                   (Eq. 33)
//   dv_ij = sum_k R_m (a_k - b_a) dt,  R_m = dR_ik Exp((w_k - b_g) dt / 2)
//   dp_ij = sum_k dv_ik dt + 1/2 R_m (a_k - b_a) dt^2
// (R_m, the rotation at the middle of the step, instead of Forster's dR_ik: second order in
// dt; see the .cpp),
// the 9x9 covariance of [dphi; dv; dp] propagated sample by sample (Eq. 62-63), and the
// bias Jacobians J_dR_bg, J_dv_ba, J_dv_bg, J_dp_ba, J_dp_bg (App. B), which correct the
// deltas to first order for another bias (Eq. 44). When the bias estimate moves too far from
// the linearisation point the caller re-integrates (reintegrate()): the raw measurements
// are kept.

#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/odometry/nav_state.hpp"

namespace liotrack {

using Mat9 = Eigen::Matrix<double, 9, 9>;

struct ImuNoiseConfig {
  double gyro_noise = 2e-3;        ///< rad/s/sqrt(Hz), gyro white-noise density
  /// Factors on gyro_noise per IMU axis (x, y, z): the density of axis a is gyro_noise * s_a.
  /// KITTI's 10 Hz rates alias the body's vibration about x and y, not its turning about z.
  Vec3 gyro_noise_scale = Vec3::Ones();
  double accel_noise = 2e-2;       ///< m/s^2/sqrt(Hz), accelerometer white-noise density
  double gyro_bias_walk = 2e-5;    ///< rad/s^2/sqrt(Hz), gyro bias random walk
  double accel_bias_walk = 2e-4;   ///< m/s^3/sqrt(Hz), accelerometer bias random walk
  double gravity = 9.81;           ///< m/s^2, magnitude of gravity

  template <class V>
  void fields(V& v) {
    v("gyro_noise", gyro_noise, "rad/s/sqrt(Hz), gyro white noise density");
    v("gyro_noise_scale", gyro_noise_scale, "factors on gyro_noise per IMU axis (x, y, z)");
    v("accel_noise", accel_noise, "m/s^2/sqrt(Hz), accelerometer white noise density");
    v("gyro_bias_walk", gyro_bias_walk, "rad/s^2/sqrt(Hz), gyro bias random walk");
    v("accel_bias_walk", accel_bias_walk, "m/s^3/sqrt(Hz), accelerometer bias random walk");
    v("gravity", gravity, "m/s^2, magnitude of gravity");
  }
  void validate() const;
};

/// Bias-corrected deltas of a preintegration.
struct PreintegratedDelta {
  SO3 dR;
  Vec3 dv = Vec3::Zero();
  Vec3 dp = Vec3::Zero();
};

class ImuPreintegration {
 public:
  struct Measurement {
    Vec3 acc;
    Vec3 gyro;
    double dt;
  };

  explicit ImuPreintegration(const ImuNoiseConfig& noise = {}, const ImuBiasEstimate& bias = {});

  /// One measurement (specific force, angular rate; IMU frame) held constant over dt (s).
  /// Throws std::invalid_argument for a negative or non-finite dt or non-finite values.
  void integrate(const Vec3& acc, const Vec3& gyro, double dt);
  /// Starts again from the stored measurements at a new linearisation bias.
  void reintegrate(const ImuBiasEstimate& bias);
  /// Appends the measurements of `next` (which follows this interval), integrated at this
  /// preintegration's bias: the preintegration over both intervals.
  void append(const ImuPreintegration& next);

  /// Multiplies the covariance by factor (> 0): a caller's inflation over a data gap.
  void inflate_covariance(double factor);

  [[nodiscard]] double delta_t() const { return dt_; }
  [[nodiscard]] const SO3& delta_R() const { return dR_; }
  [[nodiscard]] const Vec3& delta_v() const { return dv_; }
  [[nodiscard]] const Vec3& delta_p() const { return dp_; }
  /// Covariance of [dphi; dv; dp].
  [[nodiscard]] const Mat9& covariance() const { return cov_; }
  [[nodiscard]] const ImuBiasEstimate& bias() const { return bias_; }
  [[nodiscard]] const ImuNoiseConfig& noise() const { return noise_; }
  [[nodiscard]] const std::vector<Measurement>& measurements() const { return meas_; }

  [[nodiscard]] const Mat3& J_dR_bg() const { return J_R_bg_; }
  [[nodiscard]] const Mat3& J_dv_ba() const { return J_v_ba_; }
  [[nodiscard]] const Mat3& J_dv_bg() const { return J_v_bg_; }
  [[nodiscard]] const Mat3& J_dp_ba() const { return J_p_ba_; }
  [[nodiscard]] const Mat3& J_dp_bg() const { return J_p_bg_; }

  /// The deltas corrected to first order for another bias (Forster Eq. 44).
  [[nodiscard]] PreintegratedDelta corrected(const ImuBiasEstimate& bias) const;
  /// State j from state i (Eq. 38), with the deltas corrected for i's bias; gravity_world is
  /// the gravity vector in the world frame (e.g. (0, 0, -9.81)).
  [[nodiscard]] NavState predict(const NavState& i, const Vec3& gravity_world) const;

 private:
  void reset();
  void step(const Measurement& m);

  ImuNoiseConfig noise_;
  ImuBiasEstimate bias_;
  std::vector<Measurement> meas_;
  double dt_ = 0.0;
  SO3 dR_;
  Vec3 dv_ = Vec3::Zero();
  Vec3 dp_ = Vec3::Zero();
  Mat9 cov_ = Mat9::Zero();
  Mat3 J_R_bg_ = Mat3::Zero();
  Mat3 J_v_ba_ = Mat3::Zero();
  Mat3 J_v_bg_ = Mat3::Zero();
  Mat3 J_p_ba_ = Mat3::Zero();
  Mat3 J_p_bg_ = Mat3::Zero();
};

}  // namespace liotrack
