#include "liotrack/fusion/position_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "liotrack/fusion/telemetry.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

// Steady state of the position-only filter, derived by hand (white-acceleration model,
// Q = q [T^3/3 T^2/2; T^2/2 T], R = r): with the steady gains alpha = M00/S, beta = T M01/S
// (M the prior, S = M00 + r) the Riccati fixed point gives
//   beta^2 = lambda^2 (1 - alpha),  lambda^2 = q T^3 / r,     alpha^2 = beta (2 - alpha) - beta^2 / 6,
// and the posterior P00 = alpha r, P01 = beta r / T, P11 = alpha beta r / ((1 - alpha) T^2) - q T / 2.
// (The discrete-white-noise model of Kalata has alpha^2 = ... without the beta^2/6 term.)
struct SteadyState {
  double p00, p01, p11;
};

SteadyState analytic_steady_state(double q, double r, double T) {
  const double lambda2 = q * T * T * T / r;
  auto f = [&](double a) {
    const double b = std::sqrt(lambda2 * (1.0 - a));
    return a * a - b * (2.0 - a) + b * b / 6.0;
  };
  double lo = 0.0, hi = 1.0;  // f(0) < 0 < f(1)
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) < 0.0 ? lo : hi) = mid;
  }
  const double a = 0.5 * (lo + hi);
  const double b = std::sqrt(lambda2 * (1.0 - a));
  return {a * r, b * r / T, a * b * r / ((1.0 - a) * T * T) - q * T / 2.0};
}

TEST(PositionFilter, SteadyStateCovarianceMatchesTheAnalyticValue) {
  for (const double sigma_acc : {0.2, 1.0, 5.0}) {
    PositionFilterConfig cfg;
    cfg.sigma_acc = sigma_acc;
    cfg.gate_chi2 = 0.0;
    PositionFilter f(cfg);
    const double T = 0.1, sigma = 0.5;
    for (int k = 0; k < 3000; ++k) f.update(T * k, Vec3(0.3 * k, 0.0, 0.0), Vec3::Constant(sigma));
    const SteadyState s = analytic_steady_state(sigma_acc * sigma_acc, sigma * sigma, T);
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::Matrix2d P = f.covariance(axis);
      EXPECT_NEAR(P(0, 0), s.p00, 1e-9 * s.p00) << sigma_acc;
      EXPECT_NEAR(P(0, 1), s.p01, 1e-9 * s.p01) << sigma_acc;
      EXPECT_NEAR(P(1, 0), s.p01, 1e-9 * s.p01) << sigma_acc;
      EXPECT_NEAR(P(1, 1), s.p11, 1e-9 * s.p11) << sigma_acc;
    }
  }
  // The case of the harbour default by hand: q = 1, r = 0.25, T = 0.1: lambda^2 = 0.004; at
  // alpha = 0.3, beta = sqrt(0.004 * 0.7) = 0.05292 and alpha^2 = 0.0900 against
  // beta (2 - alpha) - beta^2 / 6 = 0.0895: alpha = 0.299, P00 = 0.0748 m^2 (0.27 m against the
  // fixes' 0.5 m without the fix velocity).
  const SteadyState s = analytic_steady_state(1.0, 0.25, 0.1);
  EXPECT_NEAR(s.p00 / 0.25, 0.299, 1e-3);
  EXPECT_NEAR(s.p01 * 0.1 / 0.25, std::sqrt(0.004 * (1.0 - s.p00 / 0.25)), 1e-12);
}

// A vessel at 2.5 m/s north-east, 10 Hz fixes with 0.5 m white position noise and 0.05 m/s
// velocity noise (the simulator's harbour telemetry), fixed seed, after 5 s of settling.
struct TrackErrors {
  double raw_rms = 0.0, filtered_rms = 0.0, along_mean = 0.0, predicted_rms = 0.0;
};

TrackErrors run_track(bool with_velocity, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  PositionFilterConfig cfg;
  cfg.sigma_acc = 1.0;
  cfg.sigma_velocity = with_velocity ? 0.05 : 0.0;
  PositionFilter f(cfg);
  const Vec3 v(2.5 / std::sqrt(2.0), 2.5 / std::sqrt(2.0), 0.0);
  double raw = 0.0, filt = 0.0, along = 0.0, pred = 0.0;
  int count = 0;
  for (int k = 0; k <= 600; ++k) {
    const double t = 0.1 * k;
    const Vec3 truth = v * t;
    const Vec3 fix = truth + 0.5 * Vec3(n(rng), n(rng), 0.0);
    const Vec3 vel = v + 0.05 * Vec3(n(rng), n(rng), 0.0);
    f.update(t, fix, Vec3::Constant(0.5), vel);
    if (t < 5.0) continue;
    const Vec3 e = f.position() - truth;
    raw += (fix - truth).head<2>().squaredNorm();
    filt += e.head<2>().squaredNorm();
    along += e.head<2>().dot(v.head<2>().normalized());
    pred += f.covariance(0)(0, 0) + f.covariance(1)(0, 0);
    ++count;
  }
  return {std::sqrt(raw / count), std::sqrt(filt / count), along / count, std::sqrt(pred / count)};
}

TEST(PositionFilter, ConstantVelocityTrackErrorShrinksWithTheFixVelocity) {
  const TrackErrors pos_only = run_track(false, 7);
  const TrackErrors with_vel = run_track(true, 7);
  RecordProperty("raw_rms_m", std::to_string(pos_only.raw_rms));
  RecordProperty("position_only_rms_m", std::to_string(pos_only.filtered_rms));
  RecordProperty("with_velocity_rms_m", std::to_string(with_vel.filtered_rms));
  EXPECT_NEAR(pos_only.raw_rms, 0.5 * std::sqrt(2.0), 0.06);   // the noise itself, 0.71 m
  EXPECT_LT(pos_only.filtered_rms, 0.5 * pos_only.raw_rms);     // measured 0.31 m (raw 0.69 m)
  EXPECT_LT(with_vel.filtered_rms, 0.25 * pos_only.raw_rms);    // measured 0.079 m
  EXPECT_LT(std::abs(with_vel.along_mean), 0.05);               // no lag: constant velocity is the model
  // The filter's own covariance predicts its error (consistency, +-25 %).
  EXPECT_NEAR(with_vel.filtered_rms / with_vel.predicted_rms, 1.0, 0.25);
  EXPECT_NEAR(pos_only.filtered_rms / pos_only.predicted_rms, 1.0, 0.25);
}

TEST(PositionFilter, GateRejectsAJumpAndRestartsAfterRepeatedOnesOrAGap) {
  PositionFilterConfig cfg;
  cfg.max_rejections = 3;
  PositionFilter f(cfg);
  const Vec3 sigma = Vec3::Constant(0.5);
  const Vec3 v(1.0, 0.0, 0.0);
  int k = 0;
  EXPECT_EQ(f.update(0.0, Vec3::Zero(), sigma, v), PositionFixUse::Restart);
  for (k = 1; k < 50; ++k) EXPECT_EQ(f.update(0.1 * k, v * 0.1 * k, sigma, v), PositionFixUse::Fused);
  // One fix 20 m off (multipath): rejected, the position follows the velocity.
  EXPECT_EQ(f.update(0.1 * k, v * 0.1 * k + Vec3(20, 0, 0), sigma, v), PositionFixUse::Rejected);
  EXPECT_LT((f.position() - v * 0.1 * k).norm(), 0.3);
  EXPECT_EQ(f.rejected(), 1u);
  ++k;
  EXPECT_EQ(f.update(0.1 * k, v * 0.1 * k, sigma, v), PositionFixUse::Fused);
  // A real jump (three fixes in a row 20 m off): the third restarts at the fix.
  ++k;
  EXPECT_EQ(f.update(0.1 * k, v * 0.1 * k + Vec3(0, 20, 0), sigma, v), PositionFixUse::Rejected);
  ++k;
  EXPECT_EQ(f.update(0.1 * k, v * 0.1 * k + Vec3(0, 20, 0), sigma, v), PositionFixUse::Rejected);
  ++k;
  EXPECT_EQ(f.update(0.1 * k, v * 0.1 * k + Vec3(0, 20, 0), sigma, v), PositionFixUse::Restart);
  EXPECT_LT((f.position() - (v * 0.1 * k + Vec3(0, 20, 0))).norm(), 1e-12);
  EXPECT_EQ(f.rejected(), 4u);  // the one above and the three in a row (the third restarted)
  // A non-finite position: rejected, the state kept (no restart from NaN), the next fix fused.
  const Vec3 p_before = f.position();
  ++k;
  EXPECT_EQ(f.update(0.1 * k, Vec3(std::nan(""), 0.0, 0.0), sigma, v), PositionFixUse::Rejected);
  EXPECT_LT((f.position() - p_before).norm(), 1e-12);
  EXPECT_TRUE(f.position().allFinite());
  EXPECT_EQ(f.rejected(), 5u);
  ++k;
  EXPECT_EQ(f.update(0.1 * k, p_before + 0.2 * v, sigma, v), PositionFixUse::Fused);
  EXPECT_TRUE(f.position().allFinite());
  // A gap longer than max_gap, time going back, a non-finite sigma: restarts.
  EXPECT_EQ(f.update(0.1 * k + 1.0, Vec3::Zero(), sigma, v), PositionFixUse::Restart);
  EXPECT_EQ(f.update(0.1 * k, Vec3::Zero(), sigma, v), PositionFixUse::Restart);
  EXPECT_EQ(f.update(0.1 * k + 0.1, Vec3::Zero(), Vec3::Constant(std::nan("")), v), PositionFixUse::Restart);
}

TEST(PositionFilter, ConfigIsChecked) {
  PositionFilterConfig c;
  c.sigma_acc = 0.0;
  EXPECT_THROW(c.validate(), ConfigError);
  c = {};
  c.sigma_velocity = -1.0;
  EXPECT_THROW(c.validate(), ConfigError);
  c = {};
  c.max_rejections = 0;
  EXPECT_THROW(c.validate(), ConfigError);
  TelemetryConfig t;
  t.velocity_sigma = std::nan("");
  EXPECT_THROW(t.validate(), ConfigError);
  t = {};
  t.position_gate_chi2 = -1.0;
  EXPECT_THROW(t.validate(), ConfigError);
}

// Through the projector: the fix velocity arrives in true ENU and must be turned into grid NED
// (a wrong axis order or sign would pull the positions away). Heading north-east at 2.5 m/s,
// 0.5 m white fix noise: with the velocities the error is far below the position-only filter's.
TEST(PositionFilter, ProjectorFusesTheEnuFixVelocityInNed) {
  const double lat0 = 44.4056, lon0 = 8.926, kDeg = std::numbers::pi / 180.0;
  const double m_per_deg_lat = 111132.0, m_per_deg_lon = 111320.0 * std::cos(lat0 * kDeg);
  TelemetryConfig raw_cfg;
  raw_cfg.origin_from_first_fix = false;
  raw_cfg.origin_latitude = lat0;
  raw_cfg.origin_longitude = lon0;
  raw_cfg.position_sigma_acc = 0.0;
  TelemetryConfig vel_cfg = raw_cfg;
  vel_cfg.position_sigma_acc = 1.0;
  TelemetryConfig pos_cfg = vel_cfg;
  pos_cfg.velocity_sigma = 0.0;
  TelemetryProjector truth(raw_cfg), with_vel(vel_cfg), pos_only(pos_cfg);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 0.5);
  const Vec2 ne_speed(1.5, 2.0);  // m/s north, east
  double ss_vel = 0.0, ss_pos = 0.0;
  int count = 0;
  for (int k = 0; k <= 400; ++k) {
    const double t = 0.1 * k;
    auto fix = [&](double dn, double de) {
      GnssFix f;
      f.t = t;
      f.latitude = lat0 + (ne_speed.x() * t + dn) / m_per_deg_lat;
      f.longitude = lon0 + (ne_speed.y() * t + de) / m_per_deg_lon;
      f.altitude = 0.0;
      f.position_std = Vec3::Constant(0.5);
      f.rpy = Vec3::Zero();
      f.attitude_convention = AttitudeConvention::NedFrd;
      f.velocity_enu = Vec3(ne_speed.y(), ne_speed.x(), 0.0);  // east, north, up
      return f;
    };
    ASSERT_TRUE(truth.add(fix(0.0, 0.0)));
    const GnssFix noisy = fix(n(rng), n(rng));
    ASSERT_TRUE(with_vel.add(noisy));
    ASSERT_TRUE(pos_only.add(noisy));
    if (t < 5.0) continue;
    const Vec3 p = truth.trajectory().poses().back().T_world_body.translation();
    ss_vel += (with_vel.trajectory().poses().back().T_world_body.translation() - p).head<2>().squaredNorm();
    ss_pos += (pos_only.trajectory().poses().back().T_world_body.translation() - p).head<2>().squaredNorm();
    ++count;
  }
  const double rms_vel = std::sqrt(ss_vel / count), rms_pos = std::sqrt(ss_pos / count);
  RecordProperty("with_velocity_rms_m", std::to_string(rms_vel));
  RecordProperty("position_only_rms_m", std::to_string(rms_pos));
  EXPECT_LT(rms_vel, 0.15);            // exact velocities: measured 0.077 m
  EXPECT_LT(rms_vel, 0.5 * rms_pos);   // position only: measured 0.34 m
}

}  // namespace
}  // namespace liotrack
