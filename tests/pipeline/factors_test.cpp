// Factors of the joint graph: analytic Jacobians against numeric ones (the shared checker of
// the odometry), |r_S|^2 == NDD, flip invariance, and hand-computed residuals.
#include <gtest/gtest.h>

#include <limits>
#include <numbers>
#include <random>

#include "liotrack/geometry/box_gaussian.hpp"
#include "liotrack/pipeline/detection_factors.hpp"
#include "liotrack/pipeline/object_factors.hpp"
#include "odometry/factor_check.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

using testing::max_jacobian_error;
using testing::pose_block;
using testing::vector_block;


SE3 random_pose(double t_scale, double angle_scale) {
  std::normal_distribution<double> n(0.0, 1.0);
  auto& g = testing::rng();
  const Vec3 t(n(g), n(g), n(g));
  const Vec3 w(n(g), n(g), n(g));
  return {SO3::exp(angle_scale * w), t_scale * t};
}
Vec6 random_vec6(double s) {
  std::normal_distribution<double> n(0.0, s);
  Vec6 v;
  for (int i = 0; i < 6; ++i) v[i] = n(testing::rng());
  return v;
}

TEST(ObjectMotionFactor, JacobiansMatchNumeric) {
  for (int trial = 0; trial < 20; ++trial) {
    const SE3 T_i = random_pose(10.0, 1.0);
    const Vec6 xi = random_vec6(2.0);
    const double dt = 0.05 + 0.1 * trial;
    const SE3 T_j = T_i * SE3::exp(xi * dt) * random_pose(0.2, 0.05);
    const ObjectMotionFactor f(dt, Vec6::Constant(0.3));
    EXPECT_LT(max_jacobian_error(f, {pose_block(T_i), pose_block(T_j), vector_block(xi)}), 1e-6) << trial;
  }
}

TEST(ObjectMotionFactor, ZeroOnTheClavPrediction) {
  const SE3 T_i = random_pose(5.0, 0.5);
  const Vec6 xi = (Vec6() << 8.0, 0.2, 0.0, 0.0, 0.0, 0.4).finished();  // a car on an arc
  const double dt = 0.3;
  const SE3 T_j = T_i * SE3::exp(xi * dt);  // Eq. 1
  const ObjectMotionFactor f(dt, Vec6::Constant(0.1));
  EXPECT_LT(testing::factor_residual(f, {pose_block(T_i), pose_block(T_j), vector_block(xi)}).norm(), 1e-9);
  // A 0.2 m offset along the world x axis of T_j is 0.2 / (0.1 sqrt(0.3)) in the whitened
  // residual (the translation residual is in the frame of T_i Exp(xi dt), rotated).
  const SE3 T_off = SE3::from_translation(Vec3(0.2, 0, 0)) * T_j;
  const Eigen::VectorXd r = testing::factor_residual(f, {pose_block(T_i), pose_block(T_off), vector_block(xi)});
  EXPECT_NEAR(r.head<3>().norm(), 0.2 / (0.1 * std::sqrt(0.3)), 1e-9);
  EXPECT_LT(r.tail<3>().norm(), 1e-9);
}

TEST(ObjectVelocityFactor, JacobiansAndValues) {
  const Vec6 a = random_vec6(1.0);
  const Vec6 b = random_vec6(1.0);
  const ObjectVelocityFactor f(0.25, Vec6::Constant(2.0));
  EXPECT_LT(max_jacobian_error(f, {vector_block(a), vector_block(b)}), 1e-8);
  const Eigen::VectorXd r = testing::factor_residual(f, {vector_block(a), vector_block(b)});
  EXPECT_NEAR((r - (b - a) / (2.0 * 0.5)).norm(), 0.0, 1e-12);  // sigma sqrt(dt) = 2 * 0.5
  const ObjectVelocityPrior p(a, Vec6::Constant(4.0));
  EXPECT_LT(max_jacobian_error(p, {vector_block(b)}), 1e-8);
  EXPECT_NEAR(testing::factor_residual(p, {vector_block(b)}).norm(), (b - a).norm() / 4.0, 1e-12);
}

TEST(ObjectStatePrior, JacobiansMatchNumeric) {
  using Mat12 = Eigen::Matrix<double, 12, 12>;
  for (int trial = 0; trial < 20; ++trial) {
    const SE3 T0 = random_pose(10.0, 1.0);
    const Vec6 xi0 = random_vec6(2.0);
    Mat12 A;
    for (int c = 0; c < 12; ++c) A.col(c).head<6>() = random_vec6(0.3), A.col(c).tail<6>() = random_vec6(0.3);
    const Mat12 P = A * A.transpose() + 0.01 * Mat12::Identity();  // full, correlated
    const ObjectStatePrior f(T0, xi0, P);
    const SE3 T = T0 * random_pose(0.5, 0.3);
    EXPECT_LT(max_jacobian_error(f, {pose_block(T), vector_block(xi0 + random_vec6(0.5))}), 1e-6) << trial;
  }
}

TEST(ObjectStatePrior, WhitensByTheCovariance) {
  using Mat12 = Eigen::Matrix<double, 12, 12>;
  const SE3 T0(SO3::rot_z(0.3), Vec3(1.0, 2.0, 0.5));
  const Vec6 xi0 = (Vec6() << 5.0, 0.1, 0.0, 0.0, 0.0, 0.2).finished();
  // Diagonal P: each residual is the error over its sigma.
  Eigen::Matrix<double, 12, 1> sigma;
  sigma << 0.1, 0.2, 0.05, 0.01, 0.01, 0.02, 1.0, 0.5, 0.1, 0.01, 0.01, 0.05;
  const Mat12 P = sigma.cwiseAbs2().asDiagonal();
  const ObjectStatePrior f(T0, xi0, P);
  // 0.3 m along world x, 0.04 rad about the body z, +2 m/s forward.
  const SE3 T(SO3::rot_z(0.3) * SO3::rot_z(0.04), Vec3(1.3, 2.0, 0.5));
  Vec6 xi = xi0;
  xi[0] += 2.0;
  const Eigen::VectorXd r = testing::factor_residual(f, {pose_block(T), vector_block(xi)});
  Eigen::Matrix<double, 12, 1> want = Eigen::Matrix<double, 12, 1>::Zero();
  want[0] = 0.3 / 0.1;
  want[5] = 0.04 / 0.02;
  want[6] = 2.0 / 1.0;
  EXPECT_LT((r - want).norm(), 1e-9) << r.transpose();
  // A correlated P: |r|^2 is the Mahalanobis distance e^T P^-1 e.
  Mat12 Pc = P;
  Pc(0, 6) = Pc(6, 0) = 0.05;  // position x and forward speed correlated (rho 0.5)
  const ObjectStatePrior fc(T0, xi0, Pc);
  Eigen::Matrix<double, 12, 1> e = Eigen::Matrix<double, 12, 1>::Zero();
  e[0] = 0.3;
  e[5] = 0.04;
  e[6] = 2.0;
  const double want_sq = e.dot(Pc.inverse() * e);
  EXPECT_NEAR(testing::factor_residual(fc, {pose_block(T), vector_block(xi)}).squaredNorm(), want_sq, 1e-9 * want_sq);
  // Bad covariances are refused.
  EXPECT_THROW(ObjectStatePrior(T0, xi0, Mat12::Zero()), std::invalid_argument);
  Mat12 bad = P;
  bad(2, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ObjectStatePrior(T0, xi0, bad), std::invalid_argument);
  bad = P;
  bad(0, 1) = 0.01;
  EXPECT_THROW(ObjectStatePrior(T0, xi0, bad), std::invalid_argument);  // not symmetric
}

TEST(FastDetectionFactor, JacobiansMatchNumeric) {
  for (int trial = 0; trial < 20; ++trial) {
    const SE3 T_bl = random_pose(1.0, 0.1);
    const SE3 T_wb = random_pose(20.0, 0.5);
    const Box3 det{Vec3(8.0, -3.0, -0.8) + random_pose(1.0, 0.0).translation(), Vec3(4.2, 1.8, 1.5),
                   0.3 * trial - 3.0};
    // Object near the detection, slightly tilted.
    const SE3 T_wo = T_wb * T_bl * det.pose() * random_pose(0.3, 0.05);
    const FastDetectionFactor f(det, T_bl, (Vec6() << 0.3, 0.3, 0.2, 0.1, 0.05, 0.05).finished());
    EXPECT_LT(max_jacobian_error(f, {pose_block(T_wb), pose_block(T_wo)}), 1e-6) << trial;
    const FastDetectionFactor fixed(det, T_bl, Vec6::Constant(0.2), T_wb);
    EXPECT_LT(max_jacobian_error(fixed, {pose_block(T_wo)}), 1e-6) << trial;
  }
}

TEST(FastDetectionFactor, HandValuesAndFlip) {
  // Identity extrinsic and ego: the residual is the LiDAR-frame pose difference.
  const Box3 det{Vec3(10.0, 2.0, -1.0), Vec3(4.0, 1.8, 1.5), 0.4};
  const FastDetectionFactor f(det, SE3(), (Vec6() << 0.5, 0.5, 0.5, 0.1, 0.1, 0.1).finished());
  const SE3 T_wo = SE3::from_xyz_yaw(Vec3(10.5, 2.0, -1.0), 0.4 + 0.05);
  Eigen::VectorXd r = testing::factor_residual(f, {pose_block(SE3()), pose_block(T_wo)});
  EXPECT_NEAR(r[0], 1.0, 1e-12);   // 0.5 m / 0.5 m
  EXPECT_NEAR(r[3], 0.5, 1e-12);   // 0.05 rad / 0.1 rad
  EXPECT_NEAR(r.segment<2>(4).norm(), 0.0, 1e-12);
  // The same object turned by pi is the same box: no heading error (yaw modulo pi).
  const SE3 T_flip = SE3::from_xyz_yaw(Vec3(10.5, 2.0, -1.0), 0.4 + 0.05 + kPi);
  r = testing::factor_residual(f, {pose_block(SE3()), pose_block(T_flip)});
  EXPECT_NEAR(r[3], 0.5, 1e-9);
  // A moved ego moves the expected object: ego 1 m forward, object in the world unchanged.
  r = testing::factor_residual(f, {pose_block(SE3::from_translation(Vec3(1.0, 0, 0))), pose_block(T_wo)});
  EXPECT_NEAR(r[0], -1.0, 1e-12);  // (10.5 - 1 - 10) / 0.5
}

TEST(SlowDetectionFactor, SquaredNormIsTheNdd) {
  // Upright boxes: against geometry's closed-form ndd() for every covariance rule.
  for (const BoxCovariance rule : {BoxCovariance::Printed, BoxCovariance::ThreeSigma, BoxCovariance::Uniform}) {
    const BoxGaussianConfig g{rule, 1.0};
    for (int trial = 0; trial < 20; ++trial) {
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      auto& rng = testing::rng();
      const Box3 a{Vec3(5 * u(rng), 5 * u(rng), u(rng)), Vec3(4.5 + u(rng), 1.8 + 0.3 * u(rng), 1.5 + 0.2 * u(rng)),
                   kPi * u(rng)};
      const Box3 b{a.center + Vec3(u(rng), u(rng), 0.3 * u(rng)), a.size + 0.3 * Vec3(u(rng), u(rng), u(rng)),
                   a.yaw + 0.5 * u(rng)};
      // Object = a (world), detection = b in the LiDAR frame of an identity ego.
      const SlowDetectionFactor f(b, a.size, SE3(), g, 1.0);
      const Eigen::VectorXd r = testing::factor_residual(f, {pose_block(SE3()), pose_block(a.pose())});
      const double d = ndd(a, b, g);
      EXPECT_NEAR(r.squaredNorm(), d, 1e-9 * (1.0 + d)) << trial;
      // Weight 2.5 multiplies the divergence; a flipped detection leaves it unchanged.
      const SlowDetectionFactor fw(b.flipped(), a.size, SE3(), g, 2.5);
      const Eigen::VectorXd rw = testing::factor_residual(fw, {pose_block(SE3()), pose_block(a.pose())});
      EXPECT_NEAR(rw.squaredNorm(), 2.5 * d, 1e-9 * (1.0 + d));
    }
  }
  // General 3D rotations: against the matrix form of Eq. 17.
  for (int trial = 0; trial < 20; ++trial) {
    const SE3 A = random_pose(3.0, 1.0);
    const SE3 B = random_pose(3.0, 1.0);
    const Vec3 va(1.5, 0.6, 0.5);
    const Vec3 vb(1.2, 0.7, 0.4);
    const Gaussian3 ga{A.translation(), A.rotation() * va.asDiagonal() * A.rotation().transpose()};
    const Gaussian3 gb{B.translation(), B.rotation() * vb.asDiagonal() * B.rotation().transpose()};
    const Vec15 r = ndd_smooth_residual(A.translation(), A.so3(), va, B.translation(), B.so3(), vb);
    const double d = normal_distribution_divergence(ga, gb);
    EXPECT_NEAR(r.squaredNorm(), d, 1e-9 * (1.0 + d)) << trial;
  }
}

TEST(SlowDetectionFactor, JacobiansMatchNumeric) {
  for (int trial = 0; trial < 20; ++trial) {
    const SE3 T_bl = random_pose(1.0, 0.1);
    const SE3 T_wb = random_pose(20.0, 0.5);
    const Box3 det{Vec3(6.0, 4.0, -0.9), Vec3(4.4, 1.9, 1.6), 0.3 * trial - 3.0};
    const SE3 T_wo = T_wb * T_bl * det.pose() * random_pose(0.4, 0.1);
    const SlowDetectionFactor f(det, Vec3(4.0, 1.7, 1.5), T_bl, BoxGaussianConfig{}, 1.7);
    EXPECT_LT(max_jacobian_error(f, {pose_block(T_wb), pose_block(T_wo)}), 1e-6) << trial;
    const SlowDetectionFactor fixed(det, Vec3(4.0, 1.7, 1.5), T_bl, {BoxCovariance::ThreeSigma, 1.0}, 1.0, T_wb);
    EXPECT_LT(max_jacobian_error(fixed, {pose_block(T_wo)}), 1e-6) << trial;
  }
  // Where two eigenvalues of the generalized problem cross (equal boxes but for yaw): the
  // sorted-eigenvalue residual has a kink here, this one does not.
  const Box3 det{Vec3(5, 0, 0), Vec3(2.0, 2.0, 1.5), 0.0};
  const SlowDetectionFactor f(det, Vec3(2.0, 2.0, 1.5), SE3(), BoxGaussianConfig{}, 1.0);
  EXPECT_LT(max_jacobian_error(f, {pose_block(SE3()), pose_block(det.pose())}), 1e-6);
}

TEST(DetectionFactors, RejectBadInput) {
  const Box3 bad{Vec3(1, 0, 0), Vec3(0.0, 1.0, 1.0), 0.0};
  EXPECT_THROW(FastDetectionFactor(bad, SE3(), Vec6::Ones()), std::invalid_argument);
  EXPECT_THROW(SlowDetectionFactor(bad, Vec3::Ones(), SE3(), {}, 1.0), std::invalid_argument);
  const Box3 ok{Vec3(1, 0, 0), Vec3::Ones(), 0.0};
  EXPECT_THROW(FastDetectionFactor(ok, SE3(), Vec6::Zero()), std::invalid_argument);
  EXPECT_THROW(SlowDetectionFactor(ok, Vec3::Ones(), SE3(), {}, 0.0), std::invalid_argument);
  EXPECT_THROW(ObjectMotionFactor(0.0, Vec6::Ones()), std::invalid_argument);
  EXPECT_THROW(ObjectVelocityFactor(0.1, -Vec6::Ones()), std::invalid_argument);
}

}  // namespace
}  // namespace liotrack
