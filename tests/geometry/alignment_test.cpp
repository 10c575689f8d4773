// Umeyama alignment: exact recovery without noise, the least-squares optimum with noise
// (against Gauss-Newton and random perturbations), and degenerate inputs.
#include <gtest/gtest.h>

#include <numbers>
#include <stdexcept>
#include <vector>

#include "liotrack/geometry/alignment.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

using liotrack::testing::rng;

SE3 random_pose() {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> ang(0.0, kPi - 1e-3);
  const Vec3 axis = Vec3(n(rng()), n(rng()), n(rng())).normalized();
  return {SO3::exp(ang(rng()) * axis), 10.0 * Vec3(n(rng()), n(rng()), n(rng()))};
}

std::vector<Vec3> random_points(int n, bool planar = false) {
  std::normal_distribution<double> d(0.0, 5.0);
  std::vector<Vec3> p(n);
  for (Vec3& x : p) x = Vec3(d(rng()), d(rng()), planar ? 0.0 : d(rng()));
  return p;
}

std::vector<Vec3> apply(double s, const SE3& T, const std::vector<Vec3>& p) {
  std::vector<Vec3> out;
  for (const Vec3& x : p) out.push_back(s * (T.so3() * x) + T.translation());
  return out;
}

// Mean squared residual of the similarity (s, R, t).
double cost(double s, const SE3& T, const std::vector<Vec3>& src, const std::vector<Vec3>& dst) {
  double c = 0.0;
  for (std::size_t i = 0; i < src.size(); ++i) {
    c += (dst[i] - (s * (T.so3() * src[i]) + T.translation())).squaredNorm();
  }
  return c / static_cast<double>(src.size());
}

// Gauss-Newton on r_i = y_i - s R x_i - t over [dt; dtheta; dlog s] with R <- R Exp(dtheta),
// t <- t + dt, s <- s exp(dlog s): dr/dt = -I, dr/dtheta = s R hat(x), dr/dlogs = -s R x.
void gauss_newton(const std::vector<Vec3>& src, const std::vector<Vec3>& dst, bool with_scale,
                  SE3& T, double& s) {
  const int dof = with_scale ? 7 : 6;
  for (int it = 0; it < 50; ++it) {
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(dof, dof);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(dof);
    const Mat3 R = T.rotation();
    for (std::size_t i = 0; i < src.size(); ++i) {
      const Vec3 r = dst[i] - (s * (R * src[i]) + T.translation());
      Eigen::MatrixXd J(3, dof);
      J.leftCols<3>() = -Mat3::Identity();
      J.block<3, 3>(0, 3) = s * R * hat(src[i]);
      if (with_scale) J.col(6) = -s * R * src[i];
      H += J.transpose() * J;
      g += J.transpose() * r;
    }
    const Eigen::VectorXd dx = -H.ldlt().solve(g);
    T = SE3(T.so3() * SO3::exp(dx.segment<3>(3)), T.translation() + dx.head<3>());
    if (with_scale) s *= std::exp(dx[6]);
    if (dx.norm() < 1e-14) break;
  }
}

TEST(Alignment, RecoversRigidTransformExactly) {
  for (int i = 0; i < 100; ++i) {
    const SE3 T = random_pose();
    const std::vector<Vec3> src = random_points(3 + i % 20, i % 3 == 0);  // incl. planar sets
    const AlignmentResult r = align_se3(src, apply(1.0, T, src));
    EXPECT_LT((r.T_target_source.matrix() - T.matrix()).norm(), 1e-9) << "sample " << i;
    EXPECT_EQ(r.scale, 1.0);
    EXPECT_LT(r.rmse, 1e-9);
    EXPECT_NEAR(r.T_target_source.rotation().determinant(), 1.0, 1e-12);
  }
}

TEST(Alignment, RecoversSimilarityExactly) {
  std::uniform_real_distribution<double> scale(0.2, 5.0);
  for (int i = 0; i < 100; ++i) {
    const SE3 T = random_pose();
    const double s = scale(rng());
    const std::vector<Vec3> src = random_points(3 + i % 20, i % 3 == 0);
    const std::vector<Vec3> dst = apply(s, T, src);
    const AlignmentResult r = align_sim3(src, dst);
    EXPECT_LT((r.T_target_source.matrix() - T.matrix()).norm(), 1e-9 * s + 1e-9) << "sample " << i;
    EXPECT_NEAR(r.scale, s, 1e-10 * s);
    EXPECT_LT(r.rmse, 1e-9 * s);
    for (std::size_t k = 0; k < src.size(); ++k) EXPECT_LT((r.apply(src[k]) - dst[k]).norm(), 1e-8);
  }
}

TEST(Alignment, WithNoiseIsTheLeastSquaresOptimum) {
  std::normal_distribution<double> noise(0.0, 0.05);
  std::normal_distribution<double> n(0.0, 1.0);
  for (bool with_scale : {false, true}) {
    for (int i = 0; i < 20; ++i) {
      const SE3 T = random_pose();
      const double s_true = with_scale ? 1.7 : 1.0;
      const std::vector<Vec3> src = random_points(30);
      std::vector<Vec3> dst = apply(s_true, T, src);
      for (Vec3& y : dst) y += Vec3(noise(rng()), noise(rng()), noise(rng()));
      const AlignmentResult r = with_scale ? align_sim3(src, dst) : align_se3(src, dst);
      const double c_opt = cost(r.scale, r.T_target_source, src, dst);
      EXPECT_NEAR(r.rmse, std::sqrt(c_opt), 1e-12);
      // Gauss-Newton from a start 0.2 rad / 0.5 m / 10% away converges to the same optimum.
      SE3 T_gn(T.so3() * SO3::exp(0.2 * Vec3(n(rng()), n(rng()), n(rng())).normalized()),
               T.translation() + Vec3(0.5, -0.3, 0.2));
      double s_gn = with_scale ? 1.1 * s_true : 1.0;
      gauss_newton(src, dst, with_scale, T_gn, s_gn);
      EXPECT_LT((T_gn.matrix() - r.T_target_source.matrix()).norm(), 1e-8) << "sample " << i;
      EXPECT_NEAR(s_gn, r.scale, 1e-10);
      // Every perturbation makes the cost worse.
      for (int k = 0; k < 100; ++k) {
        Vec6 tau;
        for (int j = 0; j < 6; ++j) tau[j] = 1e-3 * n(rng());
        const double ds = with_scale ? 1e-3 * n(rng()) : 0.0;
        EXPECT_GT(cost(r.scale * std::exp(ds), r.T_target_source.plus(tau), src, dst), c_opt);
      }
    }
  }
}

TEST(Alignment, ReturnsARotationForMirroredData) {
  // The best orthogonal map for mirrored points is a reflection; Umeyama's S keeps det R = +1
  // and it is still the constrained optimum (checked by perturbation).
  const std::vector<Vec3> src = random_points(20);
  std::vector<Vec3> dst;
  for (const Vec3& x : src) dst.emplace_back(-x.x(), x.y(), x.z());
  const AlignmentResult r = align_se3(src, dst);
  EXPECT_NEAR(r.T_target_source.rotation().determinant(), 1.0, 1e-12);
  const double c_opt = cost(1.0, r.T_target_source, src, dst);
  std::normal_distribution<double> n(0.0, 1e-3);
  for (int k = 0; k < 200; ++k) {
    Vec6 tau;
    for (int j = 0; j < 6; ++j) tau[j] = n(rng());
    EXPECT_GT(cost(1.0, r.T_target_source.plus(tau), src, dst), c_opt);
  }
}

TEST(Alignment, DegenerateInputsThrow) {
  const std::vector<Vec3> two = {Vec3(0, 0, 0), Vec3(1, 0, 0)};
  EXPECT_THROW((void)align_se3(two, two), std::invalid_argument);
  EXPECT_THROW((void)align_sim3({}, {}), std::invalid_argument);
  const std::vector<Vec3> line = {Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(2, 2, 2), Vec3(-3, -3, -3)};
  const std::vector<Vec3> good = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  const std::vector<Vec3> same(4, Vec3(1, 2, 3));
  using Align = AlignmentResult (*)(std::span<const Vec3>, std::span<const Vec3>);
  for (Align f : {Align{&align_se3}, Align{&align_sim3}}) {
    EXPECT_THROW((void)f(line, good), std::invalid_argument);  // collinear source
    EXPECT_THROW((void)f(good, line), std::invalid_argument);  // collinear target
    EXPECT_THROW((void)f(same, good), std::invalid_argument);  // coincident
    EXPECT_THROW((void)f(good, std::vector<Vec3>(good.begin(), good.end() - 1)),
                 std::invalid_argument);
    std::vector<Vec3> nan = good;
    nan[2].y() = std::nan("");
    EXPECT_THROW((void)f(good, nan), std::invalid_argument);
    EXPECT_NO_THROW((void)f(good, good));
  }
}

}  // namespace
}  // namespace liotrack
