// Preintegration against an analytic trajectory, its covariance against Monte Carlo, and its
// bias Jacobians against re-integration with perturbed biases.
#include <gtest/gtest.h>

#include "liotrack/core/errors.hpp"
#include "liotrack/odometry/imu_preintegration.hpp"
#include "synthetic.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

using liotrack::testing::AnalyticTrajectory;
using liotrack::testing::rng;

// Midpoint samples: the reading at the middle of each step, held over the step.
ImuPreintegration integrate_analytic(const AnalyticTrajectory& traj, double t0, double t1, double dt,
                                     const ImuNoiseConfig& noise = {}, const ImuBiasEstimate& bias_true = {},
                                     const ImuBiasEstimate& bias_est = {}) {
  ImuPreintegration pre(noise, bias_est);
  const int n = static_cast<int>(std::round((t1 - t0) / dt));
  for (int k = 0; k < n; ++k) {
    const ImuSample s = traj.imu(t0 + (k + 0.5) * dt, bias_true);
    pre.integrate(s.acc, s.gyro, dt);
  }
  return pre;
}

TEST(ImuPreintegration, ReproducesAnalyticRelativeMotion) {
  AnalyticTrajectory traj;
  traj.yaw_rate = 0.4;
  for (const double t0 : {0.0, 1.7, 5.2}) {
    const double T = 1.0;
    const ImuPreintegration pre = integrate_analytic(traj, t0, t0 + T, 1e-3);
    EXPECT_NEAR(pre.delta_t(), T, 1e-12);
    const NavState j = pre.predict(traj.state(t0), traj.gravity);
    const NavState truth = traj.state(t0 + T);
    // The midpoint scheme's error is O(dt^2): with dt = 1 ms, below 1e-6 rad, 1e-5 m/s, 1e-5 m.
    EXPECT_LT(j.T_world_body.so3().minus(truth.T_world_body.so3()).norm(), 1e-6);
    EXPECT_LT((j.v_world - truth.v_world).norm(), 1e-5);
    EXPECT_LT((j.T_world_body.translation() - truth.T_world_body.translation()).norm(), 1e-5);
  }
}

TEST(ImuPreintegration, KnownBiasIsRemoved) {
  AnalyticTrajectory traj;
  const ImuBiasEstimate bias{Vec3(0.1, -0.2, 0.05), Vec3(0.01, 0.02, -0.015)};
  const ImuPreintegration pre = integrate_analytic(traj, 0.3, 1.3, 1e-3, {}, bias, bias);
  NavState i = traj.state(0.3);
  i.bias = bias;
  const NavState j = pre.predict(i, traj.gravity);
  const NavState truth = traj.state(1.3);
  EXPECT_LT(j.T_world_body.so3().minus(truth.T_world_body.so3()).norm(), 1e-6);
  EXPECT_LT((j.T_world_body.translation() - truth.T_world_body.translation()).norm(), 1e-5);
}

TEST(ImuPreintegration, BiasJacobiansMatchReintegration) {
  AnalyticTrajectory traj;
  traj.yaw_rate = 0.8;
  const ImuBiasEstimate b0{Vec3(0.05, 0.02, -0.03), Vec3(0.003, -0.002, 0.004)};
  const ImuPreintegration base = integrate_analytic(traj, 0.0, 0.8, 5e-3, {}, {}, b0);
  const double h = 1e-5;
  Mat3 JR, Jv_a, Jv_g, Jp_a, Jp_g;
  for (int k = 0; k < 3; ++k) {
    ImuBiasEstimate bp = b0;
    ImuBiasEstimate bm = b0;
    bp.gyro[k] += h;
    bm.gyro[k] -= h;
    ImuPreintegration p = base;
    ImuPreintegration m = base;
    p.reintegrate(bp);
    m.reintegrate(bm);
    JR.col(k) = p.delta_R().minus(m.delta_R()) / (2 * h);
    Jv_g.col(k) = (p.delta_v() - m.delta_v()) / (2 * h);
    Jp_g.col(k) = (p.delta_p() - m.delta_p()) / (2 * h);
    bp = b0;
    bm = b0;
    bp.acc[k] += h;
    bm.acc[k] -= h;
    p.reintegrate(bp);
    m.reintegrate(bm);
    Jv_a.col(k) = (p.delta_v() - m.delta_v()) / (2 * h);
    Jp_a.col(k) = (p.delta_p() - m.delta_p()) / (2 * h);
  }
  EXPECT_LT((JR - base.J_dR_bg()).norm(), 1e-6 * (1 + JR.norm()));
  EXPECT_LT((Jv_g - base.J_dv_bg()).norm(), 1e-6 * (1 + Jv_g.norm()));
  EXPECT_LT((Jp_g - base.J_dp_bg()).norm(), 1e-6 * (1 + Jp_g.norm()));
  EXPECT_LT((Jv_a - base.J_dv_ba()).norm(), 1e-6 * (1 + Jv_a.norm()));
  EXPECT_LT((Jp_a - base.J_dp_ba()).norm(), 1e-6 * (1 + Jp_a.norm()));

  // The first-order correction (Eq. 44) leaves an error quadratic in the bias change: halving
  // the change divides it by ~4 (3 to 5 allowed), and it is far below the uncorrected error.
  const auto correction_error = [&](double s) {
    const ImuBiasEstimate b1{b0.acc + s * Vec3(0.2, -0.1, 0.1), b0.gyro + s * Vec3(0.01, 0.02, -0.01)};
    ImuPreintegration re = base;
    re.reintegrate(b1);
    const PreintegratedDelta c = base.corrected(b1);
    Eigen::Matrix<double, 9, 1> e;
    e << c.dR.minus(re.delta_R()), c.dv - re.delta_v(), c.dp - re.delta_p();
    Eigen::Matrix<double, 9, 1> e0;
    e0 << base.delta_R().minus(re.delta_R()), base.delta_v() - re.delta_v(), base.delta_p() - re.delta_p();
    return std::pair{e.norm(), e0.norm()};
  };
  const auto [e1, u1] = correction_error(1.0);
  const auto [e2, u2] = correction_error(0.5);
  EXPECT_GT(e1 / e2, 3.0);
  EXPECT_LT(e1 / e2, 5.0);
  EXPECT_LT(e1, 0.02 * u1);
}

// Integrates 4000 noisy copies of an analytic drive and compares the sample covariance of the
// deltas with the propagated one; `gyro_scale` sets the gyro's density per axis.
void expect_covariance_matches_monte_carlo(const Vec3& gyro_scale) {
  AnalyticTrajectory traj;
  traj.yaw_rate = 0.5;
  ImuNoiseConfig noise;
  noise.gyro_noise = 0.01;
  noise.gyro_noise_scale = gyro_scale;
  noise.accel_noise = 0.1;
  const double dt = 0.01;
  const int steps = 50;
  const ImuPreintegration clean = integrate_analytic(traj, 0.0, steps * dt, dt, noise);
  std::normal_distribution<double> n01(0.0, 1.0);
  const int runs = 4000;
  std::vector<Eigen::Matrix<double, 9, 1>> errors;
  errors.reserve(runs);
  const Vec3 sg = noise.gyro_noise * gyro_scale / std::sqrt(dt);
  const double sa = noise.accel_noise / std::sqrt(dt);
  for (int r = 0; r < runs; ++r) {
    ImuPreintegration noisy(noise);
    for (int k = 0; k < steps; ++k) {
      const ImuSample s = traj.imu((k + 0.5) * dt);
      const Vec3 na(n01(rng()), n01(rng()), n01(rng()));
      const Vec3 ng(n01(rng()), n01(rng()), n01(rng()));
      noisy.integrate(s.acc + sa * na, s.gyro + sg.cwiseProduct(ng), dt);
    }
    Eigen::Matrix<double, 9, 1> e;
    // Forster's error definitions: dR_meas = dR Exp(dphi), dv_meas = dv + ddv, ...
    e << noisy.delta_R().minus(clean.delta_R()), noisy.delta_v() - clean.delta_v(),
        noisy.delta_p() - clean.delta_p();
    errors.push_back(e);
  }
  Mat9 mc = Mat9::Zero();
  for (const auto& e : errors) mc += e * e.transpose();
  mc /= runs;
  const Mat9& P = clean.covariance();
  // Sampling error of a variance from 4000 samples is ~2.2 % (1 sigma); allow 10 %.
  for (int i = 0; i < 9; ++i) {
    EXPECT_NEAR(mc(i, i), P(i, i), 0.10 * P(i, i)) << "diagonal " << i;
  }
  // Correlations: |rho_mc - rho| < 0.06 (sampling sd of a correlation ~ 1/sqrt(4000) = 0.016).
  for (int i = 0; i < 9; ++i) {
    for (int j = 0; j < i; ++j) {
      const double rho = P(i, j) / std::sqrt(P(i, i) * P(j, j));
      const double rho_mc = mc(i, j) / std::sqrt(mc(i, i) * mc(j, j));
      EXPECT_NEAR(rho_mc, rho, 0.06) << "(" << i << ", " << j << ")";
    }
  }
}

TEST(ImuPreintegration, CovarianceMatchesMonteCarlo) { expect_covariance_matches_monte_carlo(Vec3::Ones()); }

// Per-axis gyro densities (x 3 times, z a third of gyro_noise): the rotation block's diagonal
// follows them (the drive turns about z, so the axes stay nearly apart) and the rest still
// matches the samples.
TEST(ImuPreintegration, PerAxisGyroNoiseMatchesMonteCarlo) {
  expect_covariance_matches_monte_carlo(Vec3(3.0, 1.0, 1.0 / 3.0));
  ImuNoiseConfig iso;
  ImuNoiseConfig axes;
  axes.gyro_noise_scale = Vec3(3.0, 1.0, 1.0 / 3.0);
  ImuPreintegration a(iso);
  ImuPreintegration b(axes);
  for (int k = 0; k < 10; ++k) {
    a.integrate(Vec3(0, 0, 9.81), Vec3::Zero(), 0.01);
    b.integrate(Vec3(0, 0, 9.81), Vec3::Zero(), 0.01);
  }
  // No rotation: the rotation variance is (sigma s_a)^2 * T per axis, T = 0.1 s.
  for (int i = 0; i < 3; ++i) {
    const double s = axes.gyro_noise_scale[i];
    EXPECT_NEAR(b.covariance()(i, i), s * s * a.covariance()(i, i), 1e-15);
    EXPECT_NEAR(a.covariance()(i, i), iso.gyro_noise * iso.gyro_noise * 0.1, 1e-15);
  }
}

TEST(ImuPreintegration, AppendEqualsOneIntegration) {
  AnalyticTrajectory traj;
  const ImuBiasEstimate b{Vec3(0.01, 0, 0), Vec3(0, 0.001, 0)};
  const ImuPreintegration whole = integrate_analytic(traj, 0.0, 1.0, 1e-2, {}, {}, b);
  ImuPreintegration first = integrate_analytic(traj, 0.0, 0.5, 1e-2, {}, {}, b);
  const ImuPreintegration second = integrate_analytic(traj, 0.5, 1.0, 1e-2, {}, {}, b);
  first.append(second);
  EXPECT_NEAR(first.delta_t(), whole.delta_t(), 1e-12);
  EXPECT_LT(first.delta_R().minus(whole.delta_R()).norm(), 1e-12);
  EXPECT_LT((first.delta_p() - whole.delta_p()).norm(), 1e-12);
  EXPECT_LT((first.covariance() - whole.covariance()).norm(), 1e-15);
}

TEST(ImuPreintegration, RejectsBadInput) {
  ImuPreintegration pre;
  EXPECT_THROW(pre.integrate(Vec3::Zero(), Vec3::Zero(), -0.01), std::invalid_argument);
  EXPECT_THROW(pre.integrate(Vec3(std::nan(""), 0, 0), Vec3::Zero(), 0.01), std::invalid_argument);
  EXPECT_EQ(pre.measurements().size(), 0U);
  ImuNoiseConfig bad;
  bad.gyro_noise = -1.0;
  EXPECT_THROW(ImuPreintegration{bad}, ConfigError);
  ImuNoiseConfig bad_axis;
  bad_axis.gyro_noise_scale = Vec3(1.0, 0.0, 1.0);
  EXPECT_THROW(ImuPreintegration{bad_axis}, ConfigError);
}

}  // namespace
}  // namespace liotrack
