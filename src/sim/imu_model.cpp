#include "liotrack/sim/imu_model.hpp"

#include <cmath>
#include <random>

namespace liotrack {

void ImuConfig::validate() const {
  require(std::isfinite(rate) && rate >= 1.0 && rate <= 10000.0, "imu.rate", "must be in [1, 10000] Hz");
  require(acc_noise_density >= 0.0 && std::isfinite(acc_noise_density), "imu.acc_noise_density", "must be >= 0");
  require(gyro_noise_density >= 0.0 && std::isfinite(gyro_noise_density), "imu.gyro_noise_density", "must be >= 0");
  require(acc_bias_random_walk >= 0.0 && std::isfinite(acc_bias_random_walk), "imu.acc_bias_random_walk",
          "must be >= 0");
  require(gyro_bias_random_walk >= 0.0 && std::isfinite(gyro_bias_random_walk), "imu.gyro_bias_random_walk",
          "must be >= 0");
  require(acc_bias_initial >= 0.0 && std::isfinite(acc_bias_initial), "imu.acc_bias_initial", "must be >= 0");
  require(gyro_bias_initial >= 0.0 && std::isfinite(gyro_bias_initial), "imu.gyro_bias_initial", "must be >= 0");
  require(gravity > 0.0 && gravity < 20.0, "imu.gravity", "must be in (0, 20) m/s^2");
  require(std::isfinite(time_offset) && std::abs(time_offset) < 1.0, "imu.time_offset", "must be in (-1, 1) s");
}

ImuModel::ImuModel(ImuConfig config) : config_(config) { config_.validate(); }

ImuSample ImuModel::ideal(const SplineTrajectory& body, double t, double gravity) {
  const KinematicState s = body.state(t);
  ImuSample m;
  m.t = t;
  m.acc = s.T_world_body.so3().inverse() * (s.acceleration + Vec3(0.0, 0.0, gravity));
  m.gyro = s.omega_body;
  return m;
}

std::vector<ImuSample> ImuModel::generate(const SplineTrajectory& body, double t0, double t1, std::uint64_t seed,
                                          std::vector<ImuBias>* biases) const {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  auto gauss3 = [&] { return Vec3(n(rng), n(rng), n(rng)); };
  const double dt = 1.0 / config_.rate;
  const double sa = config_.acc_noise_density * std::sqrt(config_.rate);
  const double sg = config_.gyro_noise_density * std::sqrt(config_.rate);
  const double wa = config_.acc_bias_random_walk * std::sqrt(dt);
  const double wg = config_.gyro_bias_random_walk * std::sqrt(dt);
  Vec3 ba = config_.acc_bias_initial * gauss3();
  Vec3 bg = config_.gyro_bias_initial * gauss3();
  std::vector<ImuSample> out;
  if (biases) biases->clear();
  const auto k0 = static_cast<long long>(std::ceil(t0 * config_.rate - 1e-9));
  const auto k1 = static_cast<long long>(std::floor(t1 * config_.rate + 1e-9));
  for (long long k = k0; k <= k1; ++k) {
    const double t = static_cast<double>(k) / config_.rate;
    ImuSample m = ideal(body, t, config_.gravity);
    m.acc += ba + sa * gauss3();
    m.gyro += bg + sg * gauss3();
    m.t = t + config_.time_offset;
    out.push_back(m);
    if (biases) biases->push_back({t, ba, bg});
    ba += wa * gauss3();
    bg += wg * gauss3();
  }
  return out;
}

}  // namespace liotrack
