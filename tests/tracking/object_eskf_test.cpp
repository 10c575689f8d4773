// The object ESKF (seed 000, Eqs. 1-13): prediction against a hand-computed arc, the transition
// and reset Jacobians against numeric derivatives, the update against the closed-form Kalman
// update, convergence and velocity estimation on simulated targets, and NEES consistency.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "liotrack/tracking/object_eskf.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

using liotrack::testing::numeric_jacobian;
using liotrack::testing::rng;


Vec3 gaussian3(const Vec3& sigma) {
  std::normal_distribution<double> n(0.0, 1.0);
  return {sigma.x() * n(rng()), sigma.y() * n(rng()), sigma.z() * n(rng())};
}

// Decoupled perturbation of Eqs. 5-6: p + dp, R Exp(dtheta).
SE3 oplus(const SE3& T, const Vec6& d) {
  return {T.so3().compose(SO3::exp(d.tail<3>())), T.translation() + d.head<3>()};
}
Vec6 ominus(const SE3& A, const SE3& B) {  // A (-) B in the same decoupled form
  Vec6 d;
  d.head<3>() = A.translation() - B.translation();
  d.tail<3>() = B.so3().inverse().compose(A.so3()).log();
  return d;
}

EskfConfig planar_config(EskfVelocity mode) {
  EskfConfig c;
  c.velocity = mode;
  return c;
}

TEST(ObjectEskf, PredictionIsEq1OnAHandComputedArc) {
  // T0 = (Rz(0.3), (1, 2, 0.5)), body velocity 2 m/s forward, yaw rate 0.5 rad/s, dt = 0.4 s:
  // a circular arc of radius r = 2 / 0.5 = 4 m through phi = 0.2 rad; in the body frame the
  // displacement is (r sin phi, r (1 - cos phi), 0), and the heading becomes 0.3 + 0.2.
  ObjectEskf f(planar_config(EskfVelocity::External), SE3(SO3::rot_z(0.3), Vec3(1, 2, 0.5)),
               Mat6::Identity() * 0.01);
  Vec6 xi;
  xi << 2.0, 0.0, 0.0, 0.0, 0.0, 0.5;
  f.set_velocity(xi);
  f.predict(0.4);
  const double r = 4.0;
  const double phi = 0.2;
  const Vec3 d_body(r * std::sin(phi), r * (1.0 - std::cos(phi)), 0.0);
  const Vec3 expected = Vec3(1, 2, 0.5) + SO3::rot_z(0.3) * d_body;
  EXPECT_LT((f.pose().translation() - expected).norm(), 1e-12);
  EXPECT_NEAR(f.pose().so3().yaw(), 0.5, 1e-12);
  EXPECT_LT((f.velocity() - xi).norm(), 1e-15);  // CLAV: the velocity does not change
  // Straight motion: p + R rho dt.
  xi << 3.0, -1.0, 0.2, 0.0, 0.0, 0.0;
  f.set_velocity(xi);
  const SE3 before = f.pose();
  f.predict(0.25);
  EXPECT_LT((f.pose().translation() - (before.translation() + before.so3() * Vec3(0.75, -0.25, 0.05)))
                .norm(),
            1e-12);
  // dt = 0 changes nothing.
  const Mat12 P = f.covariance();
  f.predict(0.0);
  EXPECT_EQ(f.covariance(), P);
}

TEST(ObjectEskf, TransitionJacobianMatchesNumericDerivativeOfEq1) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int rep = 0; rep < 50; ++rep) {
    const SE3 T = SE3::exp((Vec6() << 5 * u(rng()), 5 * u(rng()), u(rng()), u(rng()), u(rng()),
                            3 * u(rng())).finished());
    Vec6 xi;
    xi << 10 * u(rng()), 2 * u(rng()), 0.5 * u(rng()), 0.3 * u(rng()), 0.3 * u(rng()), u(rng());
    const double dt = 0.05 + 0.3 * std::abs(u(rng()));
    const SE3 T_next = T * SE3::exp(xi * dt);
    const auto f = [&](const Vec12& d) -> Vec12 {
      const SE3 Td = oplus(T, d.head<6>());
      const Vec6 xid = xi + d.tail<6>();
      const SE3 Td_next = Td * SE3::exp(xid * dt);
      Vec12 out;
      out.head<6>() = ominus(Td_next, T_next);
      out.tail<6>() = xid - xi;
      return out;
    };
    const Mat12 F_num = numeric_jacobian<12, 12>(f, 1e-6);
    const Mat12 F = ObjectEskf::transition_jacobian(T, xi, dt);
    EXPECT_LT((F - F_num).cwiseAbs().maxCoeff(), 1e-6) << "rep " << rep << "\n" << F - F_num;
  }
}

TEST(ObjectEskf, UpdateEqualsClosedFormKalmanUpdate) {
  for (const EskfVelocity mode : {EskfVelocity::External, EskfVelocity::Estimated}) {
    ObjectEskf f(planar_config(mode), SE3(SO3::rot_z(0.7), Vec3(10, -3, 1)),
                 planar_config(mode).observation_covariance(SO3::rot_z(0.2)));
    Vec6 xi;
    xi << 4.0, 0.3, 0.0, 0.0, 0.0, 0.2;
    f.set_velocity(xi);
    f.predict(0.1);
    f.predict(0.1);  // a correlated P with pose-velocity cross terms (Estimated)
    const SE3 T_pred = f.pose();
    const Vec6 xi_pred = f.velocity();
    const Mat12 P = f.covariance();
    const SE3 T_obs(SO3::rot_z(0.81) * SO3::rot_x(0.02), T_pred.translation() + Vec3(0.4, -0.2, 0.1));
    const Mat6 V = f.config().observation_covariance(SO3::rot_z(0.2));
    const EskfUpdate up = f.update(T_obs, V);

    // Closed form with H = [I 0], computed with an explicit inverse.
    Eigen::Matrix<double, 6, 12> H = Eigen::Matrix<double, 6, 12>::Zero();
    H.leftCols<6>().setIdentity();
    const Mat6 S = H * P * H.transpose() + V;
    const Eigen::Matrix<double, 12, 6> K = P * H.transpose() * S.inverse();
    Vec6 z;
    z << T_obs.translation() - T_pred.translation(), T_pred.so3().inverse().compose(T_obs.so3()).log();
    const Vec12 dx = K * z;
    const Mat12 P_upd = (Mat12::Identity() - K * H) * P;
    Mat12 J = Mat12::Identity();
    J.block<3, 3>(3, 3) = Mat3::Identity() - 0.5 * hat(dx.segment<3>(3));

    EXPECT_LT((up.z - z).norm(), 1e-12);
    EXPECT_LT((up.S - S).norm(), 1e-12);
    EXPECT_LT((up.dx - dx).norm(), 1e-10);
    EXPECT_NEAR(up.nis, z.dot(S.inverse() * z), 1e-9);
    EXPECT_LT((f.pose().translation() - (T_pred.translation() + dx.head<3>())).norm(), 1e-10);
    EXPECT_LT((f.pose().rotation() - (T_pred.so3() * SO3::exp(dx.segment<3>(3))).matrix()).norm(), 1e-10);
    const Vec6 xi_expected = mode == EskfVelocity::Estimated ? Vec6(xi_pred + dx.tail<6>()) : xi_pred;
    EXPECT_LT((f.velocity() - xi_expected).norm(), 1e-10);
    EXPECT_LT((f.covariance() - J * P_upd * J.transpose()).norm(), 1e-10);
    if (mode == EskfVelocity::External) {
      // The paper's filter: no velocity error state at all.
      EXPECT_EQ(f.covariance().rightCols<6>().norm(), 0.0);
      EXPECT_EQ(up.dx.tail<6>().norm(), 0.0);
    }
  }
}

TEST(ObjectEskf, EqualCovariancesGiveTheMidpoint) {
  // Hand-computed: P_pose = V gives K = 1/2 on the pose: the new position is the midpoint and
  // the rotation the geodesic midpoint R Exp(Log(R^T R_obs) / 2).
  const Mat6 V = Mat6::Identity() * 0.04;
  ObjectEskf f(planar_config(EskfVelocity::External), SE3(SO3::rot_z(0.0), Vec3(0, 0, 0)), V);
  const SE3 T_obs(SO3::rot_z(0.1), Vec3(1.0, -2.0, 0.5));
  f.update(T_obs, V);
  EXPECT_LT((f.pose().translation() - Vec3(0.5, -1.0, 0.25)).norm(), 1e-12);
  EXPECT_NEAR(f.pose().so3().yaw(), 0.05, 1e-12);
  // Posterior variance V/2 on every axis, then the reset with dtheta = (0, 0, 0.05) mixes only
  // the x-y rotation block: J = I - 0.5 hat(dtheta) keeps the diagonal at (1 + 0.025^2) V/2.
  EXPECT_NEAR(f.covariance()(0, 0), 0.02, 1e-15);
  EXPECT_NEAR(f.covariance()(3, 3), 0.02 * (1.0 + 0.025 * 0.025), 1e-15);
  EXPECT_NEAR(f.covariance()(5, 5), 0.02, 1e-15);
}

TEST(ObjectEskf, ResetJacobianIsTheFirstOrderDerivativeOfTheResetMap) {
  // Eq. 13: after injecting dtheta_hat, the error relative to the new nominal is
  // dtheta+ = Log(Exp(dtheta_hat)^-1 Exp(dtheta)). Its derivative at dtheta = dtheta_hat is
  // exactly Jr(dtheta_hat) = I - a hat(d) + b hat(d)^2 with a = (1 - cos t) / t^2 = 1/2 - t^2/24
  // + ..., b = (t - sin t) / t^3 <= 1/6, t = |d|. The paper's J = I - 1/2 hat(d) is its first
  // order: in the Frobenius norm (|hat(d)|_F = sqrt(2) t, |hat(d)^2|_F = sqrt(2) t^2),
  // |Jr - J|_F <= sqrt(2) (t^3 / 24 + t^2 / 6).
  std::normal_distribution<double> n(0.0, 1.0);
  for (const double mag : {1e-3, 1e-2, 0.05, 0.1, 0.2}) {
    for (int rep = 0; rep < 10; ++rep) {
      const Vec3 dhat = Vec3(n(rng()), n(rng()), n(rng())).normalized() * mag;
      const auto reset = [&](const Vec3& e) -> Vec3 {
        return SO3::exp(dhat).inverse().compose(SO3::exp(dhat + e)).log();
      };
      const Mat3 J_num = numeric_jacobian<3, 3>(reset, 1e-7);
      const Mat3 J = ObjectEskf::reset_jacobian(dhat);
      EXPECT_LT((SO3::right_jacobian(dhat) - J_num).norm(), 1e-7);
      const double bound = std::sqrt(2.0) * (std::pow(mag, 3) / 24.0 + mag * mag / 6.0);
      EXPECT_LT((J - J_num).norm(), bound + 1e-7) << "magnitude " << mag;
      // and it is really first order: the plain identity is off by |dtheta_hat| / 2.
      EXPECT_GT((Mat3::Identity() - J_num).norm(), 0.4 * mag);
    }
  }
}

TEST(ObjectEskf, FlipHeadingKeepsThePredictedMotion) {
  ObjectEskf f(planar_config(EskfVelocity::Estimated), SE3(SO3::rot_z(1.0), Vec3(3, 4, 0)),
               planar_config(EskfVelocity::Estimated).observation_covariance(SO3()));
  Vec6 xi;
  xi << 5.0, 0.5, 0.0, 0.01, -0.02, 0.3;
  f.set_velocity(xi);
  f.predict(0.1);
  ObjectEskf g = f;
  g.flip_heading();
  EXPECT_NEAR(std::abs(angle_diff(g.pose().so3().yaw(), f.pose().so3().yaw())), kPi, 1e-12);
  EXPECT_LT((g.linear_velocity_world() - f.linear_velocity_world()).norm(), 1e-12);
  EXPECT_LT((g.angular_velocity_world() - f.angular_velocity_world()).norm(), 1e-12);
  f.predict(0.7);
  g.predict(0.7);
  EXPECT_LT((g.pose().translation() - f.pose().translation()).norm(), 1e-12);
  EXPECT_LT((g.covariance().topLeftCorner<3, 3>() - f.covariance().topLeftCorner<3, 3>()).norm(), 1e-12);
  g.flip_heading();
  EXPECT_LT((g.pose().matrix() - f.pose().matrix()).norm(), 1e-12);
  EXPECT_LT((g.covariance() - f.covariance()).norm(), 1e-12);
}

// A target moving at constant velocity in a straight line; noisy pose observations.
struct ErrorSum {
  double sum_sq_position = 0.0;
  int count = 0;
};

TEST(ObjectEskf, ConvergesOnAConstantVelocityTarget) {
  // Observation noise 0.3 m per horizontal axis (0.2 m vertical). After 30 frames the
  // filtered position error must be below the observation noise: RMS over frames 30-59 of 50
  // runs < 0.3 m per horizontal axis.
  for (const EskfVelocity mode : {EskfVelocity::Estimated, EskfVelocity::External}) {
    const EskfConfig cfg = planar_config(mode);
    const Vec3 v(8.0, 3.0, 0.0);
    const double yaw = std::atan2(v.y(), v.x());
    ErrorSum run;
    double raw_sq = 0.0;
    for (int r = 0; r < 50; ++r) {
      const auto truth = [&](int k) { return SE3(SO3::rot_z(yaw), Vec3(5, -2, 0.8) + v * (0.1 * k)); };
      const auto observe = [&](const SE3& T) {
        Vec6 noise;
        noise << gaussian3(cfg.obs_sigma_position), gaussian3(cfg.obs_sigma_rotation);
        return oplus(T, noise);
      };
      const Mat6 V = cfg.observation_covariance(SO3());
      ObjectEskf f(cfg, observe(truth(0)), V);
      if (mode == EskfVelocity::External) {
        f.set_velocity((Vec6() << v.norm(), 0, 0, 0, 0, 0).finished());  // the optimiser's velocity
      }
      for (int k = 1; k < 60; ++k) {
        f.predict(0.1);
        const SE3 obs = observe(truth(k));
        f.update(obs, V);
        if (k >= 30) {
          run.sum_sq_position += (f.pose().translation() - truth(k).translation()).head<2>().squaredNorm();
          raw_sq += (obs.translation() - truth(k).translation()).head<2>().squaredNorm();
          run.count += 2;
        }
      }
    }
    const double rms = std::sqrt(run.sum_sq_position / run.count);
    RecordProperty(mode == EskfVelocity::Estimated ? "rms_estimated" : "rms_external", std::to_string(rms));
    EXPECT_LT(rms, 0.3) << "mode " << static_cast<int>(mode);
    // The raw observations are at the noise level (a check of the simulation itself).
    EXPECT_NEAR(std::sqrt(raw_sq / run.count), 0.3, 0.02);
  }
}

TEST(ObjectEskf, EstimatedVelocityFollowsATurningObject) {
  // Speed 6 m/s with a yaw rate of 0.4 rad/s (a 15 m radius circle), observed at 10 Hz with
  // 0.2 m and 0.05 rad noise. Bounds over frames 40-99 of 30 runs: speed RMS < 0.5 m/s, yaw
  // rate RMS < 0.1 rad/s, heading RMS < 0.05 rad.
  EskfConfig cfg = planar_config(EskfVelocity::Estimated);
  cfg.obs_sigma_position = Vec3(0.2, 0.2, 0.1);
  cfg.obs_sigma_rotation = Vec3(0.02, 0.02, 0.05);
  const double speed = 6.0;
  const double rate = 0.4;
  double se_speed = 0.0;
  double se_rate = 0.0;
  double se_heading = 0.0;
  int n = 0;
  for (int r = 0; r < 30; ++r) {
    Vec6 xi_true;
    xi_true << speed, 0, 0, 0, 0, rate;
    const SE3 T0(SO3::rot_z(0.5), Vec3(20, 10, 0.5));
    const auto truth = [&](int k) { return T0 * SE3::exp(xi_true * (0.1 * k)); };
    const Mat6 V = cfg.observation_covariance(SO3());
    const auto observe = [&](const SE3& T) {
      Vec6 noise;
      noise << gaussian3(cfg.obs_sigma_position), gaussian3(cfg.obs_sigma_rotation);
      return oplus(T, noise);
    };
    ObjectEskf f(cfg, observe(truth(0)), V);
    for (int k = 1; k < 100; ++k) {
      f.predict(0.1);
      f.update(observe(truth(k)), V);
      if (k >= 40) {
        se_speed += std::pow(f.speed() - speed, 2);
        se_rate += std::pow(f.velocity()[5] - rate, 2);
        se_heading += std::pow(angle_diff(f.pose().so3().yaw(), truth(k).so3().yaw()), 2);
        ++n;
      }
    }
  }
  RecordProperty("speed_rms", std::to_string(std::sqrt(se_speed / n)));
  RecordProperty("rate_rms", std::to_string(std::sqrt(se_rate / n)));
  RecordProperty("heading_rms", std::to_string(std::sqrt(se_heading / n)));
  EXPECT_LT(std::sqrt(se_speed / n), 0.5);
  EXPECT_LT(std::sqrt(se_rate / n), 0.1);
  EXPECT_LT(std::sqrt(se_heading / n), 0.05);
}

// Wilson-Hilferty approximation of the chi-square quantile (relative error < 1e-3 at k >= 100).
double chi2_quantile(double k, double z) {
  const double a = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - a + z * std::sqrt(a), 3);
}

TEST(ObjectEskf, PositionNeesIsConsistentOverAMonteCarloRun) {
  // Truth drawn from the filter's own discrete model (Estimated mode): initial velocity from
  // the birth prior, each step T <- (T Exp(xi dt)) (+) w_pose, xi <- xi + w_xi with the
  // covariances of Q, observations T (+) v with v ~ N(0, V). For M runs the average position
  // NEES at each step times M is chi-square with 3M dof; we ask that at least 90 % of the
  // steps lie inside the two-sided 99 % interval (a consistent filter has ~99 % inside; a
  // filter 30 % over- or under-confident in position has almost none).
  EskfConfig cfg = planar_config(EskfVelocity::Estimated);
  const int M = 100;
  const int K = 50;
  const double dt = 0.1;
  std::vector<double> nees(K, 0.0);
  for (int m = 0; m < M; ++m) {
    Vec6 xi;
    xi << gaussian3(cfg.initial_sigma_velocity), gaussian3(cfg.initial_sigma_angular);
    SE3 T(SO3::rot_z(0.3 * m), Vec3(0, 0, 0.5));
    const Mat6 V = cfg.observation_covariance(SO3());
    const auto observe = [&](const SE3& X) {
      Vec6 noise;
      noise << gaussian3(cfg.obs_sigma_position), gaussian3(cfg.obs_sigma_rotation);
      return oplus(X, noise);
    };
    ObjectEskf f(cfg, observe(T), V);
    for (int k = 0; k < K; ++k) {
      T = T * SE3::exp(xi * dt);
      Vec6 w;
      w << T.so3() * gaussian3(cfg.sigma_velocity * dt), gaussian3(cfg.sigma_angular * dt);
      T = oplus(T, w);
      xi.head<3>() += gaussian3(cfg.sigma_acceleration * dt);
      xi.tail<3>() += gaussian3(cfg.sigma_angular_acceleration * dt);
      f.predict(dt);
      f.update(observe(T), V);
      const Vec3 e = T.translation() - f.pose().translation();
      nees[k] += e.dot(f.covariance().topLeftCorner<3, 3>().ldlt().solve(e));
    }
  }
  const double lo = chi2_quantile(3.0 * M, -2.5758) / M;
  const double hi = chi2_quantile(3.0 * M, 2.5758) / M;
  int inside = 0;
  double mean = 0.0;
  for (double& x : nees) {
    x /= M;
    mean += x / K;
    if (x >= lo && x <= hi) ++inside;
  }
  RecordProperty("nees_mean", std::to_string(mean));
  RecordProperty("nees_inside", inside);
  EXPECT_GE(inside, static_cast<int>(0.9 * K)) << "mean NEES " << mean << " bounds " << lo << " " << hi;
  EXPECT_NEAR(mean, 3.0, 0.3);
}

TEST(ObjectEskf, RejectsBadArguments) {
  ObjectEskf f(planar_config(EskfVelocity::Estimated), SE3(), Mat6::Identity());
  EXPECT_THROW(f.predict(-0.1), std::invalid_argument);
  EXPECT_THROW(f.predict(std::nan("")), std::invalid_argument);
  EXPECT_THROW(f.set_velocity(Vec6::Constant(std::nan(""))), std::invalid_argument);
  EXPECT_THROW(f.update(SE3(), Mat6::Zero() - Mat6::Identity() * 10.0), std::invalid_argument);
  EskfConfig bad;
  bad.sigma_acceleration = Vec3(1.0, -1.0, 1.0);
  try {
    bad.validate();
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "sigma_acceleration");
  }
}

}  // namespace
}  // namespace liotrack
