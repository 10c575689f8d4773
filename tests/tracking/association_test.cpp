// Association costs: the pose difference r_F and its Jacobians (numeric), its covariance, the
// Mahalanobis cost (hand values), the NDD residual r_S (equal to the NDD), the fast/slow
// hysteresis.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "liotrack/tracking/association.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

using liotrack::testing::numeric_jacobian;
using liotrack::testing::rng;


SE3 random_pose(double tilt) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return SE3(SO3::from_rpy(tilt * u(rng()), tilt * u(rng()), kPi * u(rng())),
             Vec3(20 * u(rng()), 20 * u(rng()), u(rng())));
}

TEST(Association, HeadingJacobianMatchesNumeric) {
  for (int rep = 0; rep < 100; ++rep) {
    const SO3 R = random_pose(0.3).so3();
    Vec3 J;
    const double yaw = heading(R, &J);
    EXPECT_NEAR(yaw, R.yaw(), 1e-12);
    const auto f = [&](const Vec3& d) -> Eigen::Matrix<double, 1, 1> {
      return Eigen::Matrix<double, 1, 1>(angle_diff(heading(R.plus(d)), yaw));
    };
    const Eigen::Matrix<double, 1, 3> J_num = numeric_jacobian<3, 1>(f);
    EXPECT_LT((J_num.transpose() - J).norm(), 1e-7);
  }
}

TEST(Association, PoseDifferenceValuesAndJacobians) {
  // Hand values: 1 m ahead, 0.5 m left, heading 0.2 rad more; and the same detection flipped.
  const SE3 T_obj = SE3::from_xyz_yaw(Vec3(10, 5, 1), 0.3);
  const SE3 T_obs = SE3::from_xyz_yaw(Vec3(11, 5.5, 1), 0.5);
  Vec4 r = pose_difference(T_obj, T_obs);
  EXPECT_LT((r - Vec4(1.0, 0.5, 0.0, 0.2)).norm(), 1e-12);
  r = pose_difference(T_obj, SE3::from_xyz_yaw(Vec3(11, 5.5, 1), 0.5 + kPi));
  EXPECT_NEAR(r[3], 0.2, 1e-12);  // modulo pi: the flip is not an error
  for (int rep = 0; rep < 100; ++rep) {
    const SE3 A = random_pose(0.2);
    // keep the heading difference away from +-pi/2, where the modulo wraps
    const SE3 B = A * SE3::exp((Vec6() << 1, -0.5, 0.2, 0.05, -0.05, 0.4).finished());
    Mat46 J_a;
    Mat46 J_b;
    const Vec4 r0 = pose_difference(A, B, &J_a, &J_b);
    const auto fa = [&](const Vec6& d) -> Vec4 { return pose_difference(A.plus(d), B) - r0; };
    const auto fb = [&](const Vec6& d) -> Vec4 { return pose_difference(A, B.plus(d)) - r0; };
    EXPECT_LT((numeric_jacobian<6, 4>(fa) - J_a).norm(), 1e-7);
    EXPECT_LT((numeric_jacobian<6, 4>(fb) - J_b).norm(), 1e-7);
  }
}

TEST(Association, PoseDifferenceCovarianceIsTheLinearisedCovariance) {
  // Upright object: H picks dp and the z component of dtheta (hand value).
  Mat6 S6 = Mat6::Zero();
  S6.diagonal() << 0.1, 0.2, 0.3, 0.01, 0.02, 0.05;
  S6(0, 5) = S6(5, 0) = 0.004;
  const Mat4 S4 = pose_difference_covariance(S6, SO3::rot_z(0.7));
  Mat4 expected = Mat4::Zero();
  expected.diagonal() << 0.1, 0.2, 0.3, 0.05;
  expected(0, 3) = expected(3, 0) = 0.004;
  EXPECT_LT((S4 - expected).norm(), 1e-12);
  // Tilted object: H S6 H^T with H the numeric derivative of r_F w.r.t. the decoupled error
  // [dp; dtheta] of the object (p + dp, R Exp(dtheta)).
  const SE3 T = random_pose(0.3);
  const SE3 T_obs = T * SE3::exp((Vec6() << 0.5, 0.2, 0.0, 0.0, 0.0, 0.1).finished());
  const auto f = [&](const Vec6& d) -> Vec4 {
    const SE3 Td(T.so3().plus(d.tail<3>()), T.translation() + d.head<3>());
    return pose_difference(T_obs, Td);  // r as a function of the observed side
  };
  const Mat46 H = numeric_jacobian<6, 4>(f);
  EXPECT_LT((pose_difference_covariance(S6, T.so3()) - H * S6 * H.transpose()).norm(), 1e-6);
}

TEST(Association, MahalanobisHandValues) {
  Mat4 S = Mat4::Identity();
  S.diagonal() << 4.0, 1.0, 1.0, 0.01;
  EXPECT_NEAR(mahalanobis_squared(Vec4(1, 0, 0, 0), S), 0.25, 1e-15);
  EXPECT_NEAR(mahalanobis_squared(Vec4(2, 1, 0, 0.1), S), 1.0 + 1.0 + 1.0, 1e-12);
  EXPECT_THROW((void)mahalanobis_squared(Vec4::Ones(), -S), std::invalid_argument);
}

TEST(Association, NddResidualSquaredIsTheNdd) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int rep = 0; rep < 50; ++rep) {
    Box3 a;
    a.center = Vec3(u(rng()), u(rng()), u(rng())) * 3.0;
    a.size = Vec3(3.5 + u(rng()), 1.6 + 0.4 * u(rng()), 1.4 + 0.3 * u(rng()));
    a.yaw = kPi * (2 * u(rng()) - 1);
    Box3 b = a;
    b.center += Vec3(u(rng()) - 0.5, u(rng()) - 0.5, 0.1 * u(rng()));
    b.size += Vec3(0.3 * u(rng()), 0.1 * u(rng()), 0.0);
    b.yaw += 0.5 * (u(rng()) - 0.5) + (rep % 2 ? kPi : 0.0);
    const double d = ndd(a, b);
    EXPECT_NEAR(ndd_factor_residual(a, b).squaredNorm(), d, 1e-9 * std::max(1.0, d));
  }
}

TEST(Association, FastSlowHysteresis) {
  FastSlowState s;
  // enter 2 m/s, exit 1 m/s
  const double speeds[] = {0.5, 1.5, 2.0, 2.1, 1.5, 1.0, 0.99, 1.5, 2.0, 2.5};
  const bool expected[] = {false, false, false, true, true, true, false, false, false, true};
  for (int i = 0; i < 10; ++i) EXPECT_EQ(s.update(speeds[i], 2.0, 1.0), expected[i]) << i;
}

}  // namespace
}  // namespace liotrack
