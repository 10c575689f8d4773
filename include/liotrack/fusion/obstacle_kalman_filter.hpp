#pragma once
// The linear Kalman filter of seed 001, Sec. IV-B5: state x = [x y w l vx vy psi] (Eq. 1) in the
// bird's-eye plane of the inertial frame, measurement y = [x y w l psi] (Eq. 3), constant
// velocity for the centre and constant width, length and heading (random walks).
//
//   x(k+1) = A x(k),   A = I + dt (e_x e_vx^T + e_y e_vy^T)        (Eq. 4/6 as described)
//   y(k)   = C x(k),   C = rows {x, y, w, l, psi} of I_7           (Eq. 5/7 as described)
//
// The printed A puts dt below the diagonal (velocity driven by position) and the printed C
// measures vx instead of psi; both contradict the text's model, see docs/fusion.md. Process
// noise: white acceleration on each axis (continuous-time density sigma_acc^2), random walks on
// w, l (sigma_size_rate^2 dt) and psi (sigma_yaw_rate^2 dt). The heading residual is wrapped to
// (-pi, pi] and the state heading stays wrapped.

#include <Eigen/Core>

#include "liotrack/core/config.hpp"
#include "liotrack/geometry/types.hpp"

namespace liotrack {

using Vec5 = Eigen::Matrix<double, 5, 1>;
using Vec7 = Eigen::Matrix<double, 7, 1>;
using Mat5 = Eigen::Matrix<double, 5, 5>;
using Mat7 = Eigen::Matrix<double, 7, 7>;
using Mat57 = Eigen::Matrix<double, 5, 7>;

struct ObstacleKfConfig {
  double sigma_acc = 1.0;          ///< m/s^2 / sqrt(Hz), white-acceleration density
  double sigma_size_rate = 0.05;   ///< m / sqrt(s), random walk of w and l
  double sigma_yaw_rate = 0.1;     ///< rad / sqrt(s), random walk of psi
  double meas_sigma_pos = 0.3;     ///< m, measured centre
  double meas_sigma_size = 0.4;    ///< m, measured width and length
  double meas_sigma_yaw = 0.2;     ///< rad, measured heading
  double init_sigma_vel = 5.0;     ///< m/s, velocity uncertainty at birth

  template <class V>
  void fields(V& v) {
    v("sigma_acc", sigma_acc, "m/s^2/sqrt(Hz), white-acceleration noise density");
    v("sigma_size_rate", sigma_size_rate, "m/sqrt(s), random walk of width and length");
    v("sigma_yaw_rate", sigma_yaw_rate, "rad/sqrt(s), random walk of the heading");
    v("meas_sigma_pos", meas_sigma_pos, "m, 1-sigma of a measured centre");
    v("meas_sigma_size", meas_sigma_size, "m, 1-sigma of a measured width/length");
    v("meas_sigma_yaw", meas_sigma_yaw, "rad, 1-sigma of a measured heading");
    v("init_sigma_vel", init_sigma_vel, "m/s, velocity 1-sigma of a new track");
  }
  void validate() const;
};

/// Index of each state component.
enum ObstacleStateIndex : int { kX = 0, kY = 1, kW = 2, kL = 3, kVx = 4, kVy = 5, kPsi = 6 };

/// Innovation of a measurement: residual (heading wrapped) and its covariance S = C P C^T + R.
struct KfInnovation {
  Vec5 residual = Vec5::Zero();
  Mat5 S = Mat5::Identity();
  /// residual^T S^-1 residual.
  double mahalanobis2 = 0.0;
};

class ObstacleKalmanFilter {
 public:
  explicit ObstacleKalmanFilter(const ObstacleKfConfig& config = {});

  /// Starts from a measurement [x y w l psi] with zero velocity.
  void initialize(const Vec5& y);
  /// x <- A x, P <- A P A^T + Q. Throws std::invalid_argument for dt < 0 or non-finite dt.
  void predict(double dt);
  /// Innovation of y against the current state (no change of state).
  [[nodiscard]] KfInnovation innovation(const Vec5& y) const;
  /// The same with the measurement noise R of this measurement.
  [[nodiscard]] KfInnovation innovation(const Vec5& y, const Mat5& R) const;
  /// Standard update (Joseph form); returns the innovation used.
  KfInnovation update(const Vec5& y);
  /// The same with the measurement noise R of this measurement (e.g. a partial view, whose
  /// centre is uncertain along one axis). Throws std::invalid_argument for non-finite y or R.
  KfInnovation update(const Vec5& y, const Mat5& R);

  [[nodiscard]] const Vec7& state() const { return x_; }
  [[nodiscard]] const Mat7& covariance() const { return P_; }
  /// Sets the state (heading wrapped) and covariance, e.g. to flip the heading by pi.
  void set_state(const Vec7& x, const Mat7& P);
  [[nodiscard]] const ObstacleKfConfig& config() const { return config_; }

  // The model's matrices, exposed for tests and documentation.
  [[nodiscard]] static Mat7 transition(double dt);
  [[nodiscard]] static Mat57 measurement_matrix();
  [[nodiscard]] Mat7 process_noise(double dt) const;
  [[nodiscard]] Mat5 measurement_noise() const;

 private:
  ObstacleKfConfig config_;
  Vec7 x_ = Vec7::Zero();
  Mat7 P_ = Mat7::Identity();
};

}  // namespace liotrack
