// IMU model: integrating the noise-free measurements reproduces the ground-truth trajectory;
// specific force at rest; white noise and bias random walk reproduce their densities.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "liotrack/sim/imu_model.hpp"
#include "liotrack/sim/simulator.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

ImuConfig noise_free(double rate) {
  ImuConfig c;
  c.rate = rate;
  c.acc_noise_density = c.gyro_noise_density = 0.0;
  c.acc_bias_random_walk = c.gyro_bias_random_walk = 0.0;
  c.acc_bias_initial = c.gyro_bias_initial = 0.0;
  return c;
}

SplineTrajectory constant_pose(const SE3& T) {
  SplineTrajectory::Sample s;
  s << T.translation(), T.so3().rpy();
  return SplineTrajectory(-1.0, 1.0, std::vector<SplineTrajectory::Sample>(40, s));
}

TEST(ImuModel, SpecificForceAtRestIsGravityInTheBody) {
  // Rolled by 10 deg and pitched by -5 deg at rest: f = R^T (0, 0, g).
  const SO3 R = SO3::from_rpy(10.0 * std::numbers::pi / 180, -5.0 * std::numbers::pi / 180, 1.0);
  const SplineTrajectory body = constant_pose(SE3(R, Vec3(1, 2, 3)));
  const ImuSample m = ImuModel::ideal(body, 5.0, 9.81);
  const Vec3 expected = R.inverse() * Vec3(0, 0, 9.81);
  EXPECT_NEAR((m.acc - expected).norm(), 0.0, 1e-12);
  EXPECT_NEAR(m.gyro.norm(), 0.0, 1e-12);
  // Hand-computed: z component g cos(roll) cos(pitch).
  EXPECT_NEAR(m.acc.z(), 9.81 * std::cos(10.0 * std::numbers::pi / 180) * std::cos(5.0 * std::numbers::pi / 180), 1e-12);
}

// Integrates IMU samples from the true initial state (R, v, p) with the trapezoidal rule on
// the rotation increment and the world-frame acceleration.
struct Integrated {
  SE3 T;
  double max_position_error = 0.0;
  double max_rotation_error = 0.0;
};

Integrated integrate(const SplineTrajectory& body, const std::vector<ImuSample>& imu, double gravity) {
  const Vec3 g(0, 0, -gravity);
  KinematicState s0 = body.state(imu.front().t);
  SO3 R = s0.T_world_body.so3();
  Vec3 v = s0.velocity;
  Vec3 p = s0.T_world_body.translation();
  Integrated out;
  for (std::size_t k = 0; k + 1 < imu.size(); ++k) {
    const double dt = imu[k + 1].t - imu[k].t;
    const SO3 R1 = R * SO3::exp(0.5 * (imu[k].gyro + imu[k + 1].gyro) * dt);
    const Vec3 a0 = R * imu[k].acc + g;
    const Vec3 a1 = R1 * imu[k + 1].acc + g;
    p += v * dt + (2.0 * a0 + a1) * (dt * dt / 6.0);
    v += 0.5 * (a0 + a1) * dt;
    R = R1;
    const SE3 gt = body.pose(imu[k + 1].t);
    out.max_position_error = std::max(out.max_position_error, (gt.translation() - p).norm());
    out.max_rotation_error = std::max(out.max_rotation_error, gt.so3().inverse().compose(R).log().norm());
  }
  out.T = SE3(R, p);
  return out;
}

TEST(ImuModel, NoiseFreeIntegrationReproducesTheTrajectory) {
  // The aggressive urban ego (hard braking, fast turns) over 20 s at 400 Hz.
  ScenarioConfig c = scenario_preset(SceneKind::Urban);
  c.duration = 20.0;
  c.aggressive = true;
  c.imu = noise_free(400.0);
  const Simulator sim(c);
  ASSERT_GT(sim.imu().size(), 7000u);
  const Integrated r = integrate(sim.world().ego, sim.imu(), c.imu.gravity);
  RecordProperty("max_position_error_m", std::to_string(r.max_position_error));
  RecordProperty("max_rotation_error_rad", std::to_string(r.max_rotation_error));
  // Dead reckoning from exact measurements: errors are only the integration scheme's
  // (second order in dt); measured 0.1 mm and 1e-7 rad over 20 s and ~150 m.
  EXPECT_LT(r.max_position_error, 5e-3);
  EXPECT_LT(r.max_rotation_error, 2e-5);
  const double path = sim.gt_imu_trajectory().path_length();
  EXPECT_GT(path, 100.0);
}

TEST(ImuModel, NoiseFreeIntegrationOnTheRollingVessel) {
  ScenarioConfig c = scenario_preset(SceneKind::Harbour);
  c.duration = 20.0;
  c.imu = noise_free(200.0);
  const Simulator sim(c);
  const Integrated r = integrate(sim.world().ego, sim.imu(), c.imu.gravity);
  RecordProperty("max_position_error_m", std::to_string(r.max_position_error));
  RecordProperty("max_rotation_error_rad", std::to_string(r.max_rotation_error));
  EXPECT_LT(r.max_position_error, 5e-3);
  EXPECT_LT(r.max_rotation_error, 2e-5);
}

TEST(ImuModel, WhiteNoiseMatchesTheDensity) {
  ImuConfig c = noise_free(200.0);
  c.acc_noise_density = 2e-3;
  c.gyro_noise_density = 3e-4;
  const SplineTrajectory body = constant_pose(SE3());
  const auto samples = ImuModel(c).generate(body, 0.0, 30.0, 7);
  ASSERT_EQ(samples.size(), 6001u);
  double sa = 0.0;
  double sg = 0.0;
  for (const auto& s : samples) {
    sa += (s.acc - Vec3(0, 0, 9.81)).squaredNorm();
    sg += s.gyro.squaredNorm();
  }
  const double n = 3.0 * static_cast<double>(samples.size());
  // sigma_discrete = density * sqrt(rate); 18000 draws: the sample std is within ~1.1 % (2 sigma).
  EXPECT_NEAR(std::sqrt(sa / n), 2e-3 * std::sqrt(200.0), 0.02 * 2e-3 * std::sqrt(200.0));
  EXPECT_NEAR(std::sqrt(sg / n), 3e-4 * std::sqrt(200.0), 0.02 * 3e-4 * std::sqrt(200.0));
}

TEST(ImuModel, BiasRandomWalkGrowsWithTheDensity) {
  ImuConfig c = noise_free(100.0);
  c.gyro_bias_random_walk = 1e-4;
  c.acc_bias_random_walk = 1e-3;
  const SplineTrajectory body = constant_pose(SE3());
  // Bias after T seconds has std rw * sqrt(T) per axis; 40 runs x 3 axes = 120 draws.
  double vg = 0.0;
  double va = 0.0;
  const double T = 25.0;
  int n = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    std::vector<ImuBias> b;
    const auto s = ImuModel(c).generate(body, 0.0, T, seed, &b);
    vg += b.back().gyro.squaredNorm();
    va += b.back().acc.squaredNorm();
    n += 3;
  }
  // chi-square with 120 dof: the std estimate is within ~13 % at 2 sigma.
  EXPECT_NEAR(std::sqrt(vg / n), 1e-4 * std::sqrt(T), 0.2 * 1e-4 * std::sqrt(T));
  EXPECT_NEAR(std::sqrt(va / n), 1e-3 * std::sqrt(T), 0.2 * 1e-3 * std::sqrt(T));
}

TEST(ImuModel, TimeOffsetShiftsTheStamps) {
  ImuConfig c = noise_free(100.0);
  c.time_offset = 0.013;
  const auto s = ImuModel(c).generate(constant_pose(SE3()), 0.0, 1.0, 1);
  ASSERT_EQ(s.size(), 101u);
  EXPECT_DOUBLE_EQ(s[10].t, 0.1 + 0.013);
}

TEST(ImuModel, RejectsBadConfig) {
  ImuConfig c;
  c.rate = 0.0;
  try {
    c.validate();
    FAIL() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "imu.rate");
  }
  c = ImuConfig{};
  c.acc_noise_density = std::nan("");
  EXPECT_THROW(c.validate(), ConfigError);
}

}  // namespace
}  // namespace liotrack
