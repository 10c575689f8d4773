#pragma once
// The ego state of seed 000 (Sec. III): x = [R; p; v; b_a; b_g] of the body (IMU) frame in
// the world frame, at a time stamp.

#include "liotrack/geometry/se3.hpp"

namespace liotrack {

/// IMU biases; in a Smoother bias block they are stored [acc; gyro] (6 values).
struct ImuBiasEstimate {
  Vec3 acc = Vec3::Zero();   ///< m/s^2
  Vec3 gyro = Vec3::Zero();  ///< rad/s

  [[nodiscard]] Vec6 vector() const {
    Vec6 v;
    v << acc, gyro;
    return v;
  }
  static ImuBiasEstimate from_vector(const Vec6& v) { return {v.head<3>(), v.tail<3>()}; }
};

struct NavState {
  double t = 0.0;               ///< s
  SE3 T_world_body;             ///< R and p
  Vec3 v_world = Vec3::Zero();  ///< m/s, velocity of the body origin in the world frame
  ImuBiasEstimate bias;
};

}  // namespace liotrack
