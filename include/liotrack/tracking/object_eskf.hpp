#pragma once
// Error-state Kalman filter of one object (seed 000, Sec. III-B, Eqs. 1-13).
//
// Nominal state: the pose T_world_obj = (R, p) and the simplified velocity of Eq. 2,
//   xi = Log(velocity) = [rho; omega] = [R^T v; omega]   (body-frame m/s and rad/s),
// so that the constant linear and angular velocity (CLAV) prediction of Eq. 1 is
//   T <- T * Exp(xi dt).
// Error state (Eqs. 5-6): p_true = p + dp (world), R_true = R Exp(dtheta) (body), and
// xi_true = xi + dxi; x = [dp; dtheta; drho; domega], 12 values, P its covariance.
//
// Velocity modes (EskfVelocity):
//   External  - the paper's filter: the error state is [dp; dtheta] only; xi comes from
//               outside (the joint optimiser, or the tracker's finite differences) through
//               set_velocity() and carries no covariance (the velocity block of P stays 0).
//   Estimated - the extension for use without the optimiser: dxi is part of the error state,
//               driven by a random walk, and the update corrects the velocity too.
//
// Prediction (Eq. 7): P <- F P F^T + Q, F the exact Jacobian of Eq. 1 (transition_jacobian()),
//   Q = diag(R S_v R^T dt^2, S_w dt^2, S_a dt^2, S_alpha dt^2), S_* = diag(sigma_*^2).
// Update (Eqs. 8-12): z = [p_obs - p; Log(R^T R_obs)], H = [I_6 0], K = P H^T (H P H^T + V)^-1,
//   dx = K z, p += dp, R <- R Exp(dtheta), xi += dxi, P <- (I - K H) P.
// Reset (Eq. 13): P <- J P J^T, J = diag(I, I - 1/2 hat(dtheta), I)  (reset_jacobian()).

#include <cstdint>

#include "liotrack/core/config.hpp"
#include "liotrack/geometry/se3.hpp"

namespace liotrack {

using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat12 = Eigen::Matrix<double, 12, 12>;

enum class EskfVelocity : std::uint8_t { External, Estimated };

inline constexpr EnumNames<EskfVelocity, 2> kEskfVelocityNames{{
    {EskfVelocity::External, "external"},
    {EskfVelocity::Estimated, "estimated"},
}};

struct EskfConfig {
  EskfVelocity velocity = EskfVelocity::Estimated;  ///< who provides xi, see above
  Vec3 sigma_velocity{0.5, 0.5, 0.2};  ///< m/s, eta_v of Eq. 3, per body axis (x fwd, y, z)
  Vec3 sigma_angular{0.05, 0.05, 0.2}; ///< rad/s, eta_omega of Eq. 4, per body axis
  Vec3 sigma_acceleration{3.0, 1.0, 0.3};        ///< m/s^2, random walk of rho (Estimated)
  Vec3 sigma_angular_acceleration{0.1, 0.1, 1.0}; ///< rad/s^2, random walk of omega (Estimated)
  Vec3 initial_sigma_velocity{10.0, 3.0, 0.5};   ///< m/s, prior on rho at birth (Estimated)
  Vec3 initial_sigma_angular{0.05, 0.05, 0.5};   ///< rad/s, prior on omega at birth (Estimated)
  Vec3 obs_sigma_position{0.3, 0.3, 0.2};  ///< m, detection centre noise in the LiDAR frame
  Vec3 obs_sigma_rotation{0.03, 0.03, 0.15}; ///< rad, detection roll, pitch, yaw noise (body)

  template <class V>
  void fields(V& v) {
    v("velocity", velocity, "external|estimated: velocity from outside or in the state",
      kEskfVelocityNames);
    v("sigma_velocity", sigma_velocity, "m/s, linear velocity noise per body axis (Eq. 3)");
    v("sigma_angular", sigma_angular, "rad/s, angular velocity noise per body axis (Eq. 4)");
    v("sigma_acceleration", sigma_acceleration, "m/s^2, random walk of the body velocity");
    v("sigma_angular_acceleration", sigma_angular_acceleration, "rad/s^2, random walk of omega");
    v("initial_sigma_velocity", initial_sigma_velocity, "m/s, velocity prior at birth");
    v("initial_sigma_angular", initial_sigma_angular, "rad/s, angular velocity prior at birth");
    v("obs_sigma_position", obs_sigma_position, "m, detection centre noise (LiDAR x, y, z)");
    v("obs_sigma_rotation", obs_sigma_rotation, "rad, detection roll, pitch, yaw noise");
  }
  /// Throws ConfigError naming the field (every sigma finite and > 0).
  void validate() const;

  /// V of Eq. 8 for a detection seen by a sensor with orientation R_world_lidar: the position
  /// noise rotated into the world, the rotation noise in the object frame.
  [[nodiscard]] Mat6 observation_covariance(const SO3& R_world_lidar) const;
};

/// What one update did (for tests, gating statistics and the joint optimiser).
struct EskfUpdate {
  Vec6 z = Vec6::Zero();    ///< innovation [p_obs - p; Log(R^T R_obs)]
  Mat6 S = Mat6::Identity(); ///< innovation covariance H P H^T + V
  Vec12 dx = Vec12::Zero(); ///< injected error state K z
  double nis = 0.0;         ///< z^T S^-1 z
};

class ObjectEskf {
 public:
  /// Pose identity and velocity zero, as the paper initialises; P = 0.
  explicit ObjectEskf(const EskfConfig& config = {});
  /// Born from a first observation with covariance V (6x6) and the configured velocity prior.
  ObjectEskf(const EskfConfig& config, const SE3& T_world_obs, const Mat6& V);

  /// Eqs. 1 and 7 over dt >= 0 s. Throws std::invalid_argument for a negative or non-finite dt.
  void predict(double dt);
  /// Eqs. 8-13 with the observation T_world_obs = T_world_lidar * T_lidar_obj.
  EskfUpdate update(const SE3& T_world_obs, const Mat6& V);
  /// The no-ESKF (CLAV only) ablation: the pose becomes the observation, P_pose = V.
  void reset_to(const SE3& T_world_obs, const Mat6& V);
  /// External mode: xi = [R^T v; omega] from outside (Eq. 2). In the Estimated mode it
  /// overwrites the estimate and, if given, its 6x6 covariance (cross terms cleared).
  void set_velocity(const Vec6& xi, const Mat6* covariance = nullptr);
  /// R <- R Rz(pi), with xi and P re-expressed so that the predicted motion is unchanged.
  void flip_heading();

  [[nodiscard]] const SE3& pose() const { return T_world_obj_; }
  [[nodiscard]] const Vec6& velocity() const { return xi_; }
  [[nodiscard]] Vec3 linear_velocity_world() const { return T_world_obj_.so3() * xi_.head<3>(); }
  [[nodiscard]] Vec3 angular_velocity_world() const { return T_world_obj_.so3() * xi_.tail<3>(); }
  [[nodiscard]] double speed() const { return xi_.head<3>().norm(); }
  [[nodiscard]] const Mat12& covariance() const { return P_; }
  [[nodiscard]] const EskfConfig& config() const { return config_; }

  /// F of Eq. 7: d(error after Eq. 1) / d(error before) at the nominal state (T, xi), dt.
  [[nodiscard]] static Mat12 transition_jacobian(const SE3& T, const Vec6& xi, double dt);
  /// J of Eq. 13 (the first-order reset Jacobian of the paper).
  [[nodiscard]] static Mat3 reset_jacobian(const Vec3& dtheta);

 private:
  EskfConfig config_;
  SE3 T_world_obj_;
  Vec6 xi_ = Vec6::Zero();
  Mat12 P_ = Mat12::Zero();
};

}  // namespace liotrack
