#pragma once
// The AB3DMOT baseline's linear Kalman filter (Weng et al., IROS 2020): state
//   x = [x, y, z, yaw, l, w, h, vx, vy, vz]   (m, rad, m, m/frame)
// with a constant-velocity model on the centre, measurement [x, y, z, yaw, l, w, h] (H = [I 0]),
// and AB3DMOT's orientation correction: when the observed yaw differs from the predicted one
// by more than 90 degrees, the *state's* yaw turns by pi before the update (AB3DMOT flips the
// track; LIO-Track flips the observation, see ObjectEskf). Its defaults are AB3DMOT's:
// P0 = 10 I (1e4 on the velocities), Q = I (0.01 on the velocities), R = I, in frame units.
// A gap of n frames is predicted in one step with F(n) and Q scaled by n.

#include "liotrack/core/config.hpp"
#include "liotrack/geometry/box.hpp"

namespace liotrack {

using Vec10 = Eigen::Matrix<double, 10, 1>;
using Mat10 = Eigen::Matrix<double, 10, 10>;

struct Ab3dmotFilterConfig {
  double initial_variance = 10.0;          ///< P0 on x, y, z, yaw, l, w, h (m^2, rad^2)
  double initial_velocity_variance = 1e4;  ///< P0 on vx, vy, vz ((m/frame)^2)
  double process_variance = 1.0;           ///< Q per frame on x .. h
  double process_velocity_variance = 0.01; ///< Q per frame on the velocities ((m/frame)^2)
  double measurement_variance = 1.0;       ///< R on every measured component

  template <class V>
  void fields(V& v) {
    v("initial_variance", initial_variance, "P0 on x y z yaw l w h (AB3DMOT: 10)");
    v("initial_velocity_variance", initial_velocity_variance, "(m/frame)^2, P0 on velocities");
    v("process_variance", process_variance, "Q per frame on x y z yaw l w h (AB3DMOT: 1)");
    v("process_velocity_variance", process_velocity_variance, "(m/frame)^2, Q on velocities");
    v("measurement_variance", measurement_variance, "R on the measured box (AB3DMOT: 1)");
  }
  /// Throws ConfigError naming the field (all finite and > 0).
  void validate() const;
};

class Ab3dmotFilter {
 public:
  Ab3dmotFilter(const Ab3dmotFilterConfig& config, const Box3& first_box);

  /// Constant-velocity prediction over `frames` >= 0 frame periods; yaw wrapped to [-pi, pi).
  void predict(double frames);
  /// Orientation correction, then the linear Kalman update with the box.
  void update(const Box3& box);

  [[nodiscard]] Box3 box() const;
  /// m/s, given the frame period (s).
  [[nodiscard]] Vec3 velocity(double frame_period) const { return x_.tail<3>() / frame_period; }
  [[nodiscard]] const Vec10& state() const { return x_; }
  [[nodiscard]] const Mat10& covariance() const { return P_; }

 private:
  Ab3dmotFilterConfig config_;
  Vec10 x_ = Vec10::Zero();
  Mat10 P_ = Mat10::Identity();
};

}  // namespace liotrack
