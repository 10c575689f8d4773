// Group laws and every analytic Jacobian of SO3 and SE3 against central differences, on many
// random samples including tiny angles and angles near pi.
#include <gtest/gtest.h>

#include <numbers>

#include "liotrack/geometry/se3.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

using liotrack::testing::numeric_jacobian;
using liotrack::testing::rng;


// Angles that stress the closed forms: zero, tiny, ordinary, and close to pi.
Vec3 random_rotation_vector(int i) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vec3 axis(n(rng()), n(rng()), n(rng()));
  axis.normalize();
  static const double kAngles[] = {0.0, 1e-9, 1e-7, 1e-4, 0.3, 1.0, 2.0, 3.0, kPi - 1e-3, kPi - 1e-6};
  constexpr int kCount = sizeof(kAngles) / sizeof(kAngles[0]);
  if (i < kCount) return kAngles[i] * axis;
  std::uniform_real_distribution<double> u(0.0, kPi - 1e-3);
  return u(rng()) * axis;
}

Vec6 random_twist(int i) {
  std::normal_distribution<double> n(0.0, 2.0);
  Vec6 tau;
  tau.head<3>() = Vec3(n(rng()), n(rng()), n(rng()));
  tau.tail<3>() = random_rotation_vector(i);
  return tau;
}

constexpr int kSamples = 200;

// Group traits for the shared checker.
template <class G>
struct Traits;
template <>
struct Traits<SO3> {
  static constexpr int Dof = 3;
  using Tangent = Vec3;
  using Jac = Mat3;
  static Tangent random(int i) { return random_rotation_vector(i); }
  static bool near(const SO3& a, const SO3& b, double tol) {
    return (a.matrix() - b.matrix()).norm() < tol;
  }
};
template <>
struct Traits<SE3> {
  static constexpr int Dof = 6;
  using Tangent = Vec6;
  using Jac = Mat6;
  static Tangent random(int i) { return random_twist(i); }
  static bool near(const SE3& a, const SE3& b, double tol) {
    return (a.matrix() - b.matrix()).norm() < tol;
  }
};

template <class G>
class LieGroupTest : public ::testing::Test {};
using Groups = ::testing::Types<SO3, SE3>;
TYPED_TEST_SUITE(LieGroupTest, Groups);

TYPED_TEST(LieGroupTest, ExpLogRoundTrip) {
  using G = TypeParam;
  using T = Traits<G>;
  for (int i = 0; i < kSamples; ++i) {
    const typename T::Tangent tau = T::random(i);
    const G X = G::exp(tau);
    EXPECT_TRUE(T::near(G::exp(X.log()), X, 1e-9)) << "sample " << i;
    // Log returns the same vector as long as the angle is below pi.
    EXPECT_LT((X.log() - tau).norm(), 1e-6 * (1.0 + tau.norm())) << "sample " << i;
  }
}

TYPED_TEST(LieGroupTest, InverseAndAssociativity) {
  using G = TypeParam;
  using T = Traits<G>;
  for (int i = 0; i < kSamples; ++i) {
    const G A = G::exp(T::random(i));
    const G B = G::exp(T::random(i + 1));
    const G C = G::exp(T::random(i + 2));
    EXPECT_TRUE(T::near(A * A.inverse(), G::identity(), 1e-12));
    EXPECT_TRUE(T::near((A * B) * C, A * (B * C), 1e-12));
    EXPECT_TRUE(T::near(A.plus(B.minus(A)), B, 1e-8));
  }
}

TYPED_TEST(LieGroupTest, AdjointMovesPerturbations) {
  using G = TypeParam;
  using T = Traits<G>;
  for (int i = 0; i < kSamples; ++i) {
    const G X = G::exp(T::random(i));
    const typename T::Tangent tau = 0.1 * T::random(i + 3);
    // X Exp(tau) = Exp(Ad_X tau) X
    EXPECT_TRUE(T::near(X * G::exp(tau), G::exp(X.adjoint() * tau) * X, 1e-10));
  }
}

// Numeric Jacobian of a group-valued function of a group element, in the right convention:
// J = d( f(X (+) d) (-) f(X) ) / d d.
template <class G, class F>
typename Traits<G>::Jac numeric_group_jacobian(const G& X, F f) {
  constexpr int N = Traits<G>::Dof;
  const G fx = f(X);
  return numeric_jacobian<N, N>(
      [&](const Eigen::Matrix<double, N, 1>& d) -> Eigen::Matrix<double, N, 1> {
        return f(X.plus(d)).minus(fx);
      });
}

TYPED_TEST(LieGroupTest, JacobiansMatchNumeric) {
  using G = TypeParam;
  using T = Traits<G>;
  using Jac = typename T::Jac;
  constexpr int N = T::Dof;
  using Tan = Eigen::Matrix<double, N, 1>;
  for (int i = 0; i < kSamples; ++i) {
    // Stay away from exactly pi where Log jumps; the near-pi samples are still within 1e-3.
    const Tan a = T::random(i);
    const G X = G::exp(a);
    const G Y = G::exp(T::random(i + 5));
    const double tol = 1e-5 * (1.0 + a.norm());

    Jac J_inv;
    (void)X.inverse(&J_inv);
    EXPECT_LT((J_inv - numeric_group_jacobian(X, [](const G& x) { return x.inverse(); })).norm(), tol)
        << "inverse, sample " << i;

    Jac J_a;
    Jac J_b;
    (void)X.compose(Y, &J_a, &J_b);
    EXPECT_LT((J_a - numeric_group_jacobian(X, [&](const G& x) { return x.compose(Y); })).norm(), tol)
        << "compose/this, sample " << i;
    EXPECT_LT((J_b - numeric_group_jacobian(Y, [&](const G& y) { return X.compose(y); })).norm(), tol)
        << "compose/other, sample " << i;

    // Exp: d(Exp(a + d) (-) Exp(a)) / d d = Jr(a). Skip the samples within 1e-3 of pi, where
    // Exp(a + d) wraps the angle and the finite difference is meaningless.
    if (a.template tail<3>().norm() < kPi - 1e-2) {
      Jac J_exp;
      (void)G::exp(a, &J_exp);
      const Jac J_exp_num = numeric_jacobian<N, N>([&](const Tan& d) -> Tan {
        return G::exp(a + d).minus(X);
      });
      EXPECT_LT((J_exp - J_exp_num).norm(), tol) << "exp, sample " << i;

      // Log: d(Log(X (+) d)) / d d = Jr^-1(Log X).
      Jac J_log;
      (void)X.log(&J_log);
      const Jac J_log_num = numeric_jacobian<N, N>([&](const Tan& d) -> Tan { return X.plus(d).log(); });
      EXPECT_LT((J_log - J_log_num).norm(), 1e-4 * (1.0 + J_log.norm())) << "log, sample " << i;
      EXPECT_LT((J_log * J_exp - Jac::Identity()).norm(), 1e-8) << "Jr^-1 Jr, sample " << i;
    }
  }
}

TEST(SO3, ActJacobians) {
  for (int i = 0; i < kSamples; ++i) {
    const SO3 R = SO3::exp(random_rotation_vector(i));
    const Vec3 p(0.3 * i, -1.0, 2.0);
    Mat3 J_R;
    Mat3 J_p;
    (void)R.act(p, &J_R, &J_p);
    EXPECT_LT((J_R - numeric_jacobian<3, 3>([&](const Vec3& d) -> Vec3 { return R.plus(d) * p; })).norm(), 1e-6);
    EXPECT_LT((J_p - numeric_jacobian<3, 3>([&](const Vec3& d) -> Vec3 { return R * (p + d); })).norm(), 1e-6);
  }
}

TEST(SE3, ActAndBetweenJacobians) {
  for (int i = 0; i < kSamples; ++i) {
    const SE3 T = SE3::exp(random_twist(i));
    const SE3 U = SE3::exp(random_twist(i + 7));
    const Vec3 p(1.0, -0.5 * i, 0.25);
    Mat36 J_T;
    Mat3 J_p;
    (void)T.act(p, &J_T, &J_p);
    const Mat36 J_T_num = numeric_jacobian<6, 3>([&](const Vec6& d) -> Vec3 { return T.plus(d) * p; });
    EXPECT_LT((J_T - J_T_num).norm(), 1e-5 * (1.0 + p.norm() + T.translation().norm()));
    EXPECT_LT((J_p - numeric_jacobian<3, 3>([&](const Vec3& d) -> Vec3 { return T * (p + d); })).norm(), 1e-6);

    Mat6 J_a;
    Mat6 J_b;
    (void)T.between(U, &J_a, &J_b);
    EXPECT_LT((J_a - numeric_group_jacobian(T, [&](const SE3& x) { return x.between(U); })).norm(), 1e-5 * (1.0 + U.translation().norm() + T.translation().norm()));
    EXPECT_LT((J_b - numeric_group_jacobian(U, [&](const SE3& y) { return T.between(y); })).norm(), 1e-5);
  }
}

TEST(SO3, RollPitchYawConvention) {
  const double roll = 0.1;
  const double pitch = -0.2;
  const double yaw = 2.5;
  const SO3 R = SO3::from_rpy(roll, pitch, yaw);
  // Hand-built Rz * Ry * Rx.
  Mat3 Rx;
  Rx << 1, 0, 0, 0, std::cos(roll), -std::sin(roll), 0, std::sin(roll), std::cos(roll);
  Mat3 Ry;
  Ry << std::cos(pitch), 0, std::sin(pitch), 0, 1, 0, -std::sin(pitch), 0, std::cos(pitch);
  Mat3 Rz;
  Rz << std::cos(yaw), -std::sin(yaw), 0, std::sin(yaw), std::cos(yaw), 0, 0, 0, 1;
  EXPECT_LT((R.matrix() - Rz * Ry * Rx).norm(), 1e-12);
  EXPECT_LT((R.rpy() - Vec3(roll, pitch, yaw)).norm(), 1e-12);
  EXPECT_NEAR(SO3::rot_z(yaw).yaw(), yaw, 1e-12);
  EXPECT_NEAR(SO3::rot_z(4.0).yaw(), 4.0 - 2.0 * kPi, 1e-12);
}

TEST(SE3, InterpolationEndsAndMidpoint) {
  const SE3 A = SE3::exp((Vec6() << 1, 2, 3, 0.1, 0.2, 0.3).finished());
  const SE3 B = SE3::exp((Vec6() << -1, 0, 5, -0.3, 0.2, 1.0).finished());
  EXPECT_LT((A.interpolate(B, 0.0).matrix() - A.matrix()).norm(), 1e-12);
  EXPECT_LT((A.interpolate(B, 1.0).matrix() - B.matrix()).norm(), 1e-10);
  const SE3 M = A.interpolate(B, 0.5);
  // The midpoint halves the relative motion: (A^-1 M) (A^-1 M) == A^-1 B.
  const SE3 half = A.between(M);
  EXPECT_LT(((half * half).matrix() - A.between(B).matrix()).norm(), 1e-10);
  const SE3 D = A.interpolate_decoupled(B, 0.5);
  EXPECT_LT((D.translation() - 0.5 * (A.translation() + B.translation())).norm(), 1e-12);
}

TEST(Angles, WrapAndModPi) {
  EXPECT_NEAR(wrap_angle(3.0 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(0.5), 0.5, 1e-15);
  EXPECT_NEAR(wrap_angle(-7.0), -7.0 + 2.0 * kPi, 1e-12);
  EXPECT_NEAR(angle_diff_mod_pi(0.1 + kPi, 0.0), 0.1, 1e-12);
  EXPECT_NEAR(angle_diff_mod_pi(-0.1 - kPi, 0.0), -0.1, 1e-12);
  EXPECT_NEAR(angle_diff_mod_pi(1.0, -1.0), 2.0 - kPi, 1e-12);
}

}  // namespace
}  // namespace liotrack
