#pragma once
// IMU: specific force and angular rate of the body (IMU frame = vehicle body) from the
// analytic derivatives of the ego trajectory, with gravity, white noise and a bias random
// walk per axis (continuous-time densities, discretised at the sample rate):
//
//   f = R_world_body^T (a_world - g_world),  g_world = (0, 0, -gravity)
//   acc  = f     + b_a + n_a,   n_a ~ N(0, acc_noise_density^2 * rate)
//   gyro = omega + b_g + n_g,   n_g ~ N(0, gyro_noise_density^2 * rate)
//   b_{k+1} = b_k + N(0, random_walk^2 / rate)
//
// Samples are stamped t_true + time_offset (the IMU clock leads the LiDAR's by time_offset).

#include <cstdint>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/io/sensor_data.hpp"
#include "liotrack/sim/spline_trajectory.hpp"

namespace liotrack {

struct ImuConfig {
  bool enabled = true;
  double rate = 100.0;                   ///< Hz
  // Defaults: a Bosch BMI088-class automotive MEMS unit (see docs/simulator.md).
  double acc_noise_density = 1.7e-3;     ///< m/s^2/sqrt(Hz)  (175 ug/sqrt(Hz))
  double gyro_noise_density = 2.4e-4;    ///< rad/s/sqrt(Hz)  (0.014 deg/s/sqrt(Hz))
  double acc_bias_random_walk = 4.0e-4;  ///< m/s^3/sqrt(Hz)
  double gyro_bias_random_walk = 2.0e-5; ///< rad/s^2/sqrt(Hz)
  double acc_bias_initial = 0.02;        ///< m/s^2, 1-sigma turn-on bias
  double gyro_bias_initial = 1.0e-3;     ///< rad/s, 1-sigma turn-on bias
  double gravity = 9.81;                 ///< m/s^2
  double time_offset = 0.0;              ///< s, IMU stamp minus true time

  template <class V>
  void fields(V& v) {
    v("enabled", enabled, "simulate the IMU");
    v("rate", rate, "Hz, sample rate");
    v("acc_noise_density", acc_noise_density, "m/s^2/sqrt(Hz), accelerometer white noise");
    v("gyro_noise_density", gyro_noise_density, "rad/s/sqrt(Hz), gyroscope white noise");
    v("acc_bias_random_walk", acc_bias_random_walk, "m/s^3/sqrt(Hz), accelerometer bias walk");
    v("gyro_bias_random_walk", gyro_bias_random_walk, "rad/s^2/sqrt(Hz), gyroscope bias walk");
    v("acc_bias_initial", acc_bias_initial, "m/s^2, 1-sigma initial accelerometer bias");
    v("gyro_bias_initial", gyro_bias_initial, "rad/s, 1-sigma initial gyroscope bias");
    v("gravity", gravity, "m/s^2");
    v("time_offset", time_offset, "s, IMU time stamp minus true time");
  }
  void validate() const;
};

/// True biases at a sample (ground truth for estimators).
struct ImuBias {
  double t = 0.0;   ///< s, true time
  Vec3 acc = Vec3::Zero();
  Vec3 gyro = Vec3::Zero();
};

class ImuModel {
 public:
  explicit ImuModel(ImuConfig config);
  [[nodiscard]] const ImuConfig& config() const { return config_; }

  /// Noise-free measurement of the trajectory at true time t (stamped t).
  [[nodiscard]] static ImuSample ideal(const SplineTrajectory& body, double t, double gravity);
  /// Samples at k / rate for k with t0 <= k / rate <= t1; biases (if not null) per sample.
  [[nodiscard]] std::vector<ImuSample> generate(const SplineTrajectory& body, double t0, double t1,
                                                std::uint64_t seed, std::vector<ImuBias>* biases = nullptr) const;

 private:
  ImuConfig config_;
};

}  // namespace liotrack
