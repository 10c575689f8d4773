// Every factor's analytic Jacobian against central differences through the block (+), at
// random states where the residuals are not zero; and the residuals' zeros where known.
#include <gtest/gtest.h>

#include "factor_check.hpp"
#include "liotrack/odometry/imu_factors.hpp"
#include "liotrack/odometry/lidar_factors.hpp"
#include "liotrack/odometry/marginalization.hpp"
#include "liotrack/odometry/motion_factors.hpp"
#include "synthetic.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

using testing::max_jacobian_error;
using testing::pose_block;
using testing::rng;
using testing::vector_block;

constexpr double kTol = 1e-6;  // relative to (1 + max |J|); central differences with h = 1e-6

Vec3 rand_vec(double s) {
  std::normal_distribution<double> n(0.0, s);
  return {n(rng()), n(rng()), n(rng())};
}
SE3 rand_pose(double rot = 1.0, double trans = 5.0) { return {SO3::exp(rand_vec(rot)), rand_vec(trans)}; }
Vec6 rand_vec6(double s) {
  Vec6 v;
  v << rand_vec(s), rand_vec(s);
  return v;
}

ImuPreintegration some_preintegration(const ImuBiasEstimate& bias) {
  testing::AnalyticTrajectory traj;
  traj.yaw_rate = 0.6;
  ImuPreintegration pre({}, bias);
  for (int k = 0; k < 30; ++k) {
    const ImuSample s = traj.imu(0.005 + 0.01 * k);
    pre.integrate(s.acc, s.gyro, 0.01);
  }
  return pre;
}

TEST(FactorJacobians, ImuFactor) {
  for (int trial = 0; trial < 20; ++trial) {
    const ImuBiasEstimate lin{rand_vec(0.05), rand_vec(0.005)};
    const ImuFactor f(some_preintegration(lin), Vec3(0, 0, -9.81));
    // Bias away from the linearisation point exercises the corrected-delta Jacobians.
    const Vec6 bias = ImuBiasEstimate{lin.acc + rand_vec(0.05), lin.gyro + rand_vec(0.01)}.vector();
    const double err = max_jacobian_error(
        f, {pose_block(rand_pose()), vector_block(rand_vec(3)), vector_block(bias),
            pose_block(rand_pose()), vector_block(rand_vec(3))});
    EXPECT_LT(err, kTol) << "trial " << trial;
  }
}

TEST(FactorJacobians, ImuFactorIsZeroOnTheTrueTrajectory) {
  testing::AnalyticTrajectory traj;
  traj.yaw_rate = 0.6;
  ImuPreintegration pre;
  const double dt = 1e-3;
  for (int k = 0; k < 300; ++k) {
    const ImuSample s = traj.imu((k + 0.5) * dt);
    pre.integrate(s.acc, s.gyro, dt);
  }
  const ImuFactor f(pre, traj.gravity);
  const auto e = f.error(traj.state(0.0), traj.state(0.3));
  EXPECT_LT(e.head<3>().norm(), 1e-6);  // rad
  EXPECT_LT(e.tail<6>().norm(), 1e-5);  // m/s, m (midpoint discretisation)
}

TEST(FactorJacobians, BiasRandomWalk) {
  const BiasRandomWalkFactor f(0.1, {});
  EXPECT_LT(max_jacobian_error(f, {vector_block(rand_vec6(0.1)), vector_block(rand_vec6(0.1))}), kTol);
  // Hand-computed: r = (b_j - b_i) / (sigma sqrt(dt)).
  ImuNoiseConfig noise;
  const Vec6 bi = Vec6::Zero();
  Vec6 bj = Vec6::Zero();
  bj[0] = 1e-3;
  bj[5] = 1e-4;
  const Eigen::VectorXd r = testing::factor_residual(f, {vector_block(bi), vector_block(bj)});
  EXPECT_NEAR(r[0], 1e-3 / (noise.accel_bias_walk * std::sqrt(0.1)), 1e-9);
  EXPECT_NEAR(r[5], 1e-4 / (noise.gyro_bias_walk * std::sqrt(0.1)), 1e-9);
}

TEST(FactorJacobians, PointToPlane) {
  std::vector<PlaneCorrespondence> corr;
  for (int k = 0; k < 30; ++k) {
    PlaneCorrespondence c;
    c.point_lidar = rand_vec(10.0);
    c.normal = rand_vec(1.0).normalized();
    c.d = rand_vec(3.0).x();
    c.weight = 0.2 + 0.8 * std::abs(std::sin(k));
    corr.push_back(c);
  }
  const PointToPlaneFactor f(corr, rand_pose(0.3, 1.0), 0.05);
  for (int trial = 0; trial < 10; ++trial) {
    EXPECT_LT(max_jacobian_error(f, {pose_block(rand_pose())}), kTol);
  }
  // Hand-computed: identity poses, a point at (1, 2, 3) on the plane z = 1 (n = z, d = -1).
  PlaneCorrespondence c;
  c.point_lidar = Vec3(1, 2, 3);
  c.normal = Vec3::UnitZ();
  c.d = -1.0;
  c.weight = 0.25;
  const PointToPlaneFactor g({c}, SE3(), 0.1);
  EXPECT_NEAR(testing::factor_residual(g, {pose_block(SE3())})[0], 0.5 / 0.1 * 2.0, 1e-12);
}

TEST(FactorJacobians, LidarPose) {
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Random();
    const Mat6 info = A * A.transpose() + Mat6::Identity();
    const SE3 T_bl = rand_pose(0.3, 1.0);
    const SE3 meas = rand_pose();
    const LidarPoseFactor f(meas, info, T_bl);
    EXPECT_LT(max_jacobian_error(f, {pose_block(rand_pose())}), kTol) << trial;
    // Zero at the measured pose: T_world_body = meas * T_bl^-1.
    EXPECT_LT(testing::factor_residual(f, {pose_block(meas * T_bl.inverse())}).norm(), 1e-9);
  }
}

TEST(FactorJacobians, Gnss) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Random();
  const GnssPositionFactor f(rand_vec(10), A * A.transpose() + Mat3::Identity(), Vec3(0.3, -0.5, 1.2));
  for (int trial = 0; trial < 10; ++trial) {
    EXPECT_LT(max_jacobian_error(f, {pose_block(rand_pose())}), kTol);
  }
  // Hand-computed: diagonal covariance (0.5 m)^2, lever arm 1 m up, body rotated 90 deg about x.
  const GnssPositionFactor g(Vec3(1, 0, 0), 0.25 * Mat3::Identity(), Vec3(0, 0, 1));
  const SE3 T(SO3::rot_x(std::numbers::pi / 2), Vec3(2, 0, 0));
  const Eigen::VectorXd r = testing::factor_residual(g, {pose_block(T)});
  EXPECT_NEAR(r[0], 2.0, 1e-9);   // (2 - 1) / 0.5
  EXPECT_NEAR(r[1], -2.0, 1e-9);  // lever arm (0,0,1) rotated to (0,-1,0)
  EXPECT_NEAR(r[2], 0.0, 1e-9);
}

TEST(FactorJacobians, GnssWithMapCorrection) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Random();
  const GnssPositionFactor f(rand_vec(10), A * A.transpose() + Mat3::Identity(), Vec3(0.3, -0.5, 1.2), true);
  EXPECT_EQ(f.block_sizes().size(), 2U);
  for (int trial = 0; trial < 10; ++trial) {
    EXPECT_LT(max_jacobian_error(f, {pose_block(rand_pose()), pose_block(rand_pose(0.2, 2.0))}), kTol);
  }
  // Hand-computed: a correction that shifts by (0, 0, 1) explains a fix 1 m higher.
  const GnssPositionFactor g(Vec3(2, 0, 1), Mat3::Identity(), Vec3::Zero(), true);
  const SE3 T(SO3(), Vec3(2, 0, 0));
  EXPECT_LT(testing::factor_residual(g, {pose_block(T), pose_block(SE3(SO3(), Vec3(0, 0, 1)))}).norm(), 1e-12);
}

TEST(FactorJacobians, PoseBetween) {
  Vec6 sig;
  sig << 0.1, 0.2, 0.3, 0.01, 0.02, 0.03;
  const PoseBetweenFactor f(rand_pose(0.5, 2.0), sig);
  for (int trial = 0; trial < 20; ++trial) {
    EXPECT_LT(max_jacobian_error(f, {pose_block(rand_pose()), pose_block(rand_pose())}), kTol) << trial;
  }
  // Zero when T_j = T_i T_ij.
  const SE3 Ti = rand_pose();
  const SE3 Tij = rand_pose(0.5, 2.0);
  const PoseBetweenFactor g(Tij, sig);
  EXPECT_LT(testing::factor_residual(g, {pose_block(Ti), pose_block(Ti * Tij)}).norm(), 1e-9);
}

TEST(FactorJacobians, PoseBetweenWithAnAnchor) {
  Vec6 sig;
  sig << 0.1, 0.2, 0.3, 0.01, 0.02, 0.03;
  const SE3 X(SO3::from_rpy(0.1, -0.2, 1.0), Vec3(1500.0, -300.0, 20.0));
  const PoseBetweenFactor f(rand_pose(0.5, 2.0), sig, X);
  for (int trial = 0; trial < 20; ++trial) {
    EXPECT_LT(max_jacobian_error(f, {pose_block(rand_pose()), pose_block(rand_pose())}), kTol) << trial;
  }
  // Hand-computed: corrections that differ by a yaw of 1 mrad about the origin move a vehicle
  // 1500 m out along x by 1.5 m sideways; the anchored residual sees that, the plain one only
  // the 1 mrad.
  const Vec6 unit = Vec6::Ones();
  const SE3 Ci;
  const SE3 Cj(SO3::rot_z(1e-3), Vec3::Zero());
  const SE3 X0(SO3(), Vec3(1500.0, 0.0, 0.0));
  const Vec6 r_anchor = testing::factor_residual(PoseBetweenFactor(SE3(), unit, X0), {pose_block(Ci), pose_block(Cj)});
  const Vec6 r_plain = testing::factor_residual(PoseBetweenFactor(SE3(), unit), {pose_block(Ci), pose_block(Cj)});
  EXPECT_NEAR(r_anchor[1], 1500.0 * std::sin(1e-3), 1e-9);
  EXPECT_NEAR(r_anchor[0], 1500.0 * (std::cos(1e-3) - 1.0), 1e-9);
  EXPECT_NEAR(r_anchor[5], 1e-3, 1e-12);
  EXPECT_NEAR(r_plain.head<3>().norm(), 0.0, 1e-12);
  EXPECT_NEAR(r_plain[5], 1e-3, 1e-12);
}

TEST(FactorJacobians, ConstantVelocity) {
  const ConstantVelocityFactor f(0.1, 1.0, 0.5);
  for (int trial = 0; trial < 20; ++trial) {
    EXPECT_LT(max_jacobian_error(f, {pose_block(rand_pose()), vector_block(rand_vec6(2.0)),
                                     pose_block(rand_pose()), vector_block(rand_vec6(2.0))}),
              kTol)
        << trial;
  }
  // Zero on a constant-twist motion.
  const SE3 Ti = rand_pose();
  const Vec6 xi = rand_vec6(1.0);
  const SE3 Tj = Ti * SE3::exp(0.1 * xi);
  EXPECT_LT(testing::factor_residual(f, {pose_block(Ti), vector_block(xi), pose_block(Tj), vector_block(xi)})
                .norm(),
            1e-9);
}

TEST(FactorJacobians, MarginalizationPrior) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Random(15, 15);
  const Eigen::MatrixXd H = A * A.transpose() + Eigen::MatrixXd::Identity(15, 15);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(15);
  const SE3 T0 = rand_pose();
  std::vector<PriorBlock> blocks = {{BlockKind::Pose, 6, std::vector<double>(7)},
                                    {BlockKind::Vector, 3, {1.0, 2.0, 3.0}},
                                    {BlockKind::Vector, 6, std::vector<double>(6, 0.1)}};
  write_pose(T0, blocks[0].x0.data());
  const MarginalizationPrior f(blocks, H, b);
  EXPECT_EQ(f.residual_size(), 15);
  for (int trial = 0; trial < 10; ++trial) {
    EXPECT_LT(max_jacobian_error(f, {pose_block(T0 * SE3::exp(rand_vec6(0.3))),
                                     vector_block(rand_vec(1.0)), vector_block(rand_vec6(0.2))}),
              kTol);
  }
  // At the linearisation point: 1/2 |r|^2 - 1/2 |r(x0 + d)|^2 ... the gradient J^T r equals b.
  const std::vector<testing::BlockValue> x0 = {pose_block(T0), vector_block(Vec3(1, 2, 3)),
                                               vector_block(Eigen::VectorXd::Constant(6, 0.1))};
  std::vector<const double*> p;
  for (const auto& v : x0) p.push_back(v.x.data());
  Eigen::VectorXd r(15);
  testing::RowMatX J0(15, 6), J1(15, 3), J2(15, 6);
  double* jp[3] = {J0.data(), J1.data(), J2.data()};
  ASSERT_TRUE(f.evaluate(p.data(), r.data(), jp));
  Eigen::MatrixXd J(15, 15);
  J << J0, J1, J2;
  EXPECT_LT((J.transpose() * r - b).norm(), 1e-9 * (1 + b.norm()));
  EXPECT_LT((J.transpose() * J - H).norm(), 1e-9 * H.norm());
}

TEST(Marginalization, SchurComplementOfAKnownMatrix) {
  // H = [2 1; 1 3], b = [1; 2]: H* = 3 - 1/2 = 2.5, b* = 2 - 1/2 = 1.5.
  Eigen::MatrixXd H(2, 2);
  H << 2, 1, 1, 3;
  Eigen::VectorXd b(2);
  b << 1, 2;
  Eigen::MatrixXd Hs;
  Eigen::VectorXd bs;
  schur_complement(H, b, 1, Hs, bs);
  EXPECT_NEAR(Hs(0, 0), 2.5, 1e-12);
  EXPECT_NEAR(bs[0], 1.5, 1e-12);
}

}  // namespace
}  // namespace liotrack
