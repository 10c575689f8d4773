#include "liotrack/fusion/obstacle_kalman_filter.hpp"

#include <gtest/gtest.h>

#include <limits>

#include <cmath>
#include <numbers>
#include <random>

#include "testing/testing.hpp"

namespace liotrack {
namespace {

TEST(ObstacleKalmanFilter, MatricesOfTheConstantVelocityModel) {
  const double dt = 0.1;
  // x' = x + vx dt, y' = y + vy dt; the printed Eq. 6 has dt in rows vx, vy instead.
  Mat7 A_expected;
  A_expected << 1, 0, 0, 0, dt, 0, 0,  //
      0, 1, 0, 0, 0, dt, 0,            //
      0, 0, 1, 0, 0, 0, 0,             //
      0, 0, 0, 1, 0, 0, 0,             //
      0, 0, 0, 0, 1, 0, 0,             //
      0, 0, 0, 0, 0, 1, 0,             //
      0, 0, 0, 0, 0, 0, 1;
  EXPECT_EQ(ObstacleKalmanFilter::transition(dt), A_expected);
  // y = [x y w l psi]; the printed Eq. 7 has vx in the last row instead of psi.
  Mat57 C_expected;
  C_expected << 1, 0, 0, 0, 0, 0, 0,  //
      0, 1, 0, 0, 0, 0, 0,            //
      0, 0, 1, 0, 0, 0, 0,            //
      0, 0, 0, 1, 0, 0, 0,            //
      0, 0, 0, 0, 0, 0, 1;
  EXPECT_EQ(ObstacleKalmanFilter::measurement_matrix(), C_expected);
}

TEST(ObstacleKalmanFilter, PredictionByHand) {
  ObstacleKfConfig cfg;
  cfg.sigma_acc = 2.0;        // q = 4
  cfg.sigma_size_rate = 0.1;  // 0.01 dt
  cfg.sigma_yaw_rate = 0.2;   // 0.04 dt
  ObstacleKalmanFilter kf(cfg);
  Vec7 x;
  x << 1, 2, 3, 4, 5, 6, 0.5;
  kf.set_state(x, Mat7::Identity());
  kf.predict(0.5);
  Vec7 x_expected;
  x_expected << 1 + 5 * 0.5, 2 + 6 * 0.5, 3, 4, 5, 6, 0.5;
  EXPECT_TRUE(kf.state().isApprox(x_expected, 1e-12));
  const Mat7& P = kf.covariance();
  // P' = A I A^T + Q: P'(x,x) = 1 + dt^2 + q dt^3 / 3 = 1 + 0.25 + 4 * 0.125 / 3.
  EXPECT_NEAR(P(kX, kX), 1.25 + 0.5 / 3.0, 1e-12);
  EXPECT_NEAR(P(kX, kVx), 0.5 + 4 * 0.25 / 2.0, 1e-12);  // dt + q dt^2 / 2
  EXPECT_NEAR(P(kVx, kVx), 1.0 + 4 * 0.5, 1e-12);        // 1 + q dt
  EXPECT_NEAR(P(kW, kW), 1.0 + 0.01 * 0.5, 1e-12);
  EXPECT_NEAR(P(kPsi, kPsi), 1.0 + 0.04 * 0.5, 1e-12);
  EXPECT_NEAR(P(kX, kY), 0.0, 1e-15);
  EXPECT_THROW(kf.predict(-0.1), std::invalid_argument);
  EXPECT_THROW(kf.predict(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}

TEST(ObstacleKalmanFilter, UpdateEqualsClosedForm) {
  ObstacleKfConfig cfg;
  ObstacleKalmanFilter kf(cfg);
  Vec7 x;
  x << 10, -4, 2, 5, 1, -1, 0.3;
  Mat7 P = Mat7::Identity() * 0.5;
  P(kX, kVx) = P(kVx, kX) = 0.2;
  P(kY, kVy) = P(kVy, kY) = -0.1;
  kf.set_state(x, P);
  Vec5 y;
  y << 10.4, -3.8, 2.2, 4.7, 0.35;
  kf.update(y);
  const Mat57 C = ObstacleKalmanFilter::measurement_matrix();
  const Mat5 R = kf.measurement_noise();
  const Eigen::Matrix<double, 7, 5> K = P * C.transpose() * (C * P * C.transpose() + R).inverse();
  const Vec7 x_expected = x + K * (y - C * x);
  const Mat7 P_expected = (Mat7::Identity() - K * C) * P;
  EXPECT_TRUE(kf.state().isApprox(x_expected, 1e-12));
  EXPECT_TRUE(kf.covariance().isApprox(P_expected, 1e-10));
  // Scalar check by hand on x with P(x,x) = 0.5, P(x,vx) = 0.2, R = 0.09:
  // x+ = 10 + 0.5 / 0.59 * 0.4, vx+ = 1 + 0.2 / 0.59 * 0.4 (x and y decouple).
  EXPECT_NEAR(kf.state()(kX), 10.0 + 0.5 / 0.59 * 0.4, 1e-12);
  EXPECT_NEAR(kf.state()(kVx), 1.0 + 0.2 / 0.59 * 0.4, 1e-12);
}

TEST(ObstacleKalmanFilter, UpdateWithItsOwnNoiseEqualsClosedForm) {
  // A partial view: the centre uncertain by 1 m along x (R_xx += 1), as the track manager
  // gives it; the closed form with that R, and the scalar x gain 0.5 / (0.5 + 0.09 + 1).
  ObstacleKalmanFilter kf(ObstacleKfConfig{});
  Vec7 x;
  x << 10, -4, 2, 5, 1, -1, 0.3;
  const Mat7 P = Mat7::Identity() * 0.5;
  kf.set_state(x, P);
  Mat5 R = kf.measurement_noise();
  R(0, 0) += 1.0;
  Vec5 y;
  y << 10.4, -3.8, 2.2, 4.7, 0.35;
  const KfInnovation pre = kf.innovation(y, R);
  kf.update(y, R);
  const Mat57 C = ObstacleKalmanFilter::measurement_matrix();
  const Mat5 S = C * P * C.transpose() + R;
  EXPECT_TRUE(pre.S.isApprox(S, 1e-12));
  const Eigen::Matrix<double, 7, 5> K = P * C.transpose() * S.inverse();
  EXPECT_TRUE(kf.state().isApprox(x + K * (y - C * x), 1e-12));
  EXPECT_TRUE(kf.covariance().isApprox((Mat7::Identity() - K * C) * P, 1e-10));
  EXPECT_NEAR(kf.state()(kX), 10.0 + 0.5 / 1.59 * 0.4, 1e-12);
  Mat5 bad = R;
  bad(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(kf.update(y, bad), std::invalid_argument);
}

TEST(ObstacleKalmanFilter, HeadingResidualIsWrapped) {
  ObstacleKalmanFilter kf;
  Vec7 x = Vec7::Zero();
  x(kPsi) = 3.1;
  kf.set_state(x, Mat7::Identity() * 0.1);
  Vec5 y;
  y << 0, 0, 0, 0, -3.1;
  const KfInnovation inn = kf.innovation(y);
  EXPECT_NEAR(inn.residual(4), 2.0 * std::numbers::pi - 6.2, 1e-12);
  kf.update(y);
  const double psi = kf.state()(kPsi);
  EXPECT_GT(psi, -std::numbers::pi);
  EXPECT_LE(psi, std::numbers::pi);
  // The update moved the heading towards -3.1 across +pi, i.e. it grew beyond 3.1 and wrapped
  // (or stayed just below pi), never swung back through 0.
  EXPECT_GT(std::abs(psi), 3.1);
}

TEST(ObstacleKalmanFilter, ConvergesOnANoisyConstantVelocityTarget) {
  ObstacleKfConfig cfg;
  cfg.sigma_acc = 0.5;
  const double sigma = cfg.meas_sigma_pos;
  std::normal_distribution<double> noise(0.0, sigma);
  const Vec2 v(3.0, -1.5);
  int within = 0;
  const int runs = 50;
  for (int run = 0; run < runs; ++run) {
    ObstacleKalmanFilter kf(cfg);
    Vec2 p(5.0, 20.0);
    Vec5 y;
    y << p.x() + noise(testing::rng()), p.y() + noise(testing::rng()), 2.0, 4.0, 0.4;
    kf.initialize(y);
    for (int k = 1; k <= 80; ++k) {
      p += 0.1 * v;
      kf.predict(0.1);
      y << p.x() + noise(testing::rng()), p.y() + noise(testing::rng()), 2.0, 4.0, 0.4;
      kf.update(y);
    }
    const Vec2 v_err = kf.state().segment<2>(kVx) - v;
    const Mat2 Pv = kf.covariance().block<2, 2>(kVx, kVx);
    // Chi-square with 2 dof: 95 % of runs below 5.99 for a consistent filter.
    if (v_err.dot(Pv.inverse() * v_err) < 5.99) ++within;
    EXPECT_LT(std::sqrt(Pv(0, 0)), 0.5);  // the filter is confident after 8 s
  }
  // Binomial(50, 0.95): fewer than 42 inside happens with probability < 0.1 %.
  EXPECT_GE(within, 42);
}

TEST(ObstacleKalmanFilter, BadInputs) {
  ObstacleKfConfig bad;
  bad.meas_sigma_pos = 0.0;
  try {
    ObstacleKalmanFilter kf(bad);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "meas_sigma_pos");
  }
  ObstacleKalmanFilter kf;
  Vec5 y = Vec5::Zero();
  y(0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(kf.initialize(y), std::invalid_argument);
  EXPECT_THROW(kf.update(y), std::invalid_argument);
}

}  // namespace
}  // namespace liotrack
