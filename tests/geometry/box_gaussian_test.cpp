// Box Gaussians and the NDD (seed 000, Eqs. 15-17) against hand values, the matrix form, a
// Monte-Carlo estimate of the symmetric KL divergence, and the residual form.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "liotrack/geometry/box_gaussian.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

using liotrack::testing::rng;
constexpr BoxCovariance kAll[] = {BoxCovariance::Printed, BoxCovariance::ThreeSigma,
                                  BoxCovariance::Uniform};

BoxGaussianConfig config_of(BoxCovariance c, double scale = 1.0) {
  BoxGaussianConfig cfg;
  cfg.covariance = c;
  cfg.scale = scale;
  return cfg;
}

Box3 random_box(double spread = 3.0) {
  std::uniform_real_distribution<double> pos(-spread, spread);
  std::uniform_real_distribution<double> ext(0.5, 5.0);
  std::uniform_real_distribution<double> ang(-kPi, kPi);
  return {Vec3(pos(rng()), pos(rng()), 0.3 * pos(rng())), Vec3(ext(rng()), ext(rng()), ext(rng())),
          ang(rng())};
}

// A random SPD matrix with eigenvalues in [lo, hi] and a random orientation (not only about z).
Mat3 random_spd(double lo, double hi) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(lo, hi);
  Mat3 M;
  for (int i = 0; i < 9; ++i) M.data()[i] = n(rng());
  const Mat3 Q = Eigen::HouseholderQR<Mat3>(M).householderQ();
  return Q * Vec3(u(rng()), u(rng()), u(rng())).asDiagonal() * Q.transpose();
}

double rel_err(double a, double b) { return std::abs(a - b) / std::max({1.0, std::abs(a), std::abs(b)}); }

// Log-density of N(mean, cov) up to the shared constant -3/2 log(2 pi), computed directly.
struct LogDensity {
  explicit LogDensity(const Gaussian3& g) : mean(g.mean), L_inv(Eigen::LLT<Mat3>(g.cov).matrixL().solve(Mat3::Identity())) {
    log_det = 2.0 * Eigen::LLT<Mat3>(g.cov).matrixLLT().diagonal().array().log().sum();
  }
  [[nodiscard]] double operator()(const Vec3& x) const {
    return -0.5 * (L_inv * (x - mean)).squaredNorm() - 0.5 * log_det;
  }
  Vec3 mean;
  Mat3 L_inv;
  double log_det = 0.0;
};

TEST(BoxGaussian, CovarianceHandValues) {
  // The 4.5 x 1.8 x 1.5 m car of docs/geometry.md; variances along (l, w, h).
  const Vec3 size(4.5, 1.8, 1.5);
  const Vec3 printed(1.5, 0.6, 0.5);
  const Vec3 three_sigma(0.5625, 0.09, 0.0625);
  const Vec3 uniform(1.6875, 0.27, 0.1875);
  const Vec3 expected[3] = {printed, three_sigma, uniform};
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT((box_variances(size, config_of(kAll[k])) - expected[k]).norm(), 1e-15);
    EXPECT_LT((box_variances(size, config_of(kAll[k], 2.0)) - 2.0 * expected[k]).norm(), 1e-15);
    const Vec3 v = expected[k];
    const Gaussian3 g0 = box_gaussian({Vec3(1, 2, 3), size, 0.0}, config_of(kAll[k]));
    EXPECT_EQ(g0.mean, Vec3(1, 2, 3));
    EXPECT_LT((g0.cov - Mat3(v.asDiagonal())).norm(), 1e-15);
    // 90 degrees swaps the x and y variances; 45 degrees mixes them: ((a+b)/2, (a-b)/2).
    const Gaussian3 g90 = box_gaussian({Vec3::Zero(), size, kPi / 2}, config_of(kAll[k]));
    EXPECT_LT((g90.cov - Mat3(Vec3(v.y(), v.x(), v.z()).asDiagonal())).norm(), 1e-15);
    const Gaussian3 g45 = box_gaussian({Vec3::Zero(), size, kPi / 4}, config_of(kAll[k]));
    Mat3 e45;
    e45 << (v.x() + v.y()) / 2, (v.x() - v.y()) / 2, 0, (v.x() - v.y()) / 2, (v.x() + v.y()) / 2, 0, 0, 0, v.z();
    EXPECT_LT((g45.cov - e45).norm(), 1e-15);
  }
}

TEST(BoxGaussian, UniformMatchesSampleMomentsOfTheBox) {
  // Uniform: the covariance of points drawn uniformly in the box. 200k samples; tolerance 5
  // standard errors of each sample moment (estimated from the samples).
  const Box3 box{Vec3(2.0, -1.0, 0.5), Vec3(4.0, 1.5, 2.0), 0.7};
  const Gaussian3 g = box_gaussian(box, config_of(BoxCovariance::Uniform));
  const SE3 T = box.pose();
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  constexpr int kN = 200000;
  std::vector<Vec3> pts(kN);
  Vec3 mean = Vec3::Zero();
  for (Vec3& p : pts) {
    p = T * Vec3(u(rng()), u(rng()), u(rng())).cwiseProduct(box.size);
    mean += p / kN;
  }
  Mat3 cov = Mat3::Zero();
  Mat3 cov_sq = Mat3::Zero();  // second moment of the products, for the standard error
  for (const Vec3& p : pts) {
    const Mat3 o = (p - box.center) * (p - box.center).transpose();
    cov += o / kN;
    cov_sq += o.cwiseAbs2() / kN;
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double se = std::sqrt((cov_sq(i, j) - cov(i, j) * cov(i, j)) / kN);
      EXPECT_NEAR(cov(i, j), g.cov(i, j), 5.0 * se) << i << "," << j;
    }
  }
  EXPECT_LT((mean - box.center).norm(), 0.02);
}

TEST(Ndd, ZeroForIdenticalBoxes) {
  for (BoxCovariance c : kAll) {
    for (int i = 0; i < 50; ++i) {
      const Box3 b = random_box();
      EXPECT_LT(std::abs(ndd(b, b, config_of(c))), 1e-12);
      const Gaussian3 g = box_gaussian(b, config_of(c));
      EXPECT_LT(std::abs(normal_distribution_divergence(g, g)), 1e-12);
      EXPECT_LT(ndd_residual(g, g).norm(), 1e-9);
    }
  }
}

TEST(Ndd, ClosedFormEqualsMatrixForm) {
  for (BoxCovariance c : kAll) {
    for (int i = 0; i < 200; ++i) {
      const Box3 a = random_box();
      const Box3 b = random_box();
      const BoxGaussianConfig cfg = config_of(c, i % 2 ? 1.0 : 0.37);
      const double closed = ndd(a, b, cfg);
      const double matrix = normal_distribution_divergence(box_gaussian(a, cfg), box_gaussian(b, cfg));
      EXPECT_LT(rel_err(closed, matrix), 1e-10) << closed << " vs " << matrix;
      EXPECT_GT(closed, 0.0);
    }
  }
}

TEST(Ndd, SymmetricAndInvariantToHeadingFlips) {
  for (BoxCovariance c : kAll) {
    for (int i = 0; i < 200; ++i) {
      const Box3 a = random_box();
      const Box3 b = random_box();
      const double d = ndd(a, b, config_of(c));
      EXPECT_LT(rel_err(ndd(b, a, config_of(c)), d), 1e-12);
      Box3 b_minus = b;
      b_minus.yaw -= kPi;
      EXPECT_LT(rel_err(ndd(a.flipped(), b, config_of(c)), d), 1e-12);
      EXPECT_LT(rel_err(ndd(a, b.flipped(), config_of(c)), d), 1e-12);
      EXPECT_LT(rel_err(ndd(a, b_minus, config_of(c)), d), 1e-12);
      EXPECT_LT(rel_err(ndd(a.flipped(), b_minus, config_of(c)), d), 1e-12);
    }
  }
}

TEST(Ndd, GrowsMonotonicallyWithCentreOffset) {
  for (BoxCovariance c : kAll) {
    for (int i = 0; i < 30; ++i) {
      const Box3 a = random_box();
      Box3 b = random_box();
      b.center = a.center;
      const Vec3 axes[4] = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ(),
                            Vec3(std::cos(a.yaw), std::sin(a.yaw), 0.0)};
      for (const Vec3& axis : axes) {
        for (double sign : {-1.0, 1.0}) {
          double prev = ndd(a, b, config_of(c));
          for (int k = 1; k <= 40; ++k) {
            Box3 m = b;
            m.center = a.center + sign * 0.1 * k * axis;
            const double cur = ndd(a, m, config_of(c));
            EXPECT_GT(cur, prev) << "step " << k;
            prev = cur;
          }
        }
      }
    }
  }
}

TEST(Ndd, MatchesMonteCarloSymmetricKl) {
  // KL(p||q) = E_p[log p - log q]; 200k samples from each Gaussian; tolerance 5 standard errors
  // of the sum of the two sample means.
  constexpr int kN = 200000;
  std::normal_distribution<double> n(0.0, 1.0);
  int pairs = 0;
  for (int i = 0; i < 24; ++i) {
    const BoxCovariance c = kAll[i % 3];
    const Box3 a = random_box(1.5);
    const Box3 b = random_box(1.5);
    const Gaussian3 ga = box_gaussian(a, config_of(c));
    const Gaussian3 gb = box_gaussian(b, config_of(c));
    const LogDensity la(ga);
    const LogDensity lb(gb);
    double estimate = 0.0;
    double variance = 0.0;
    for (const auto* from : {&ga, &gb}) {
      const Mat3 L = Eigen::LLT<Mat3>(from->cov).matrixL();
      double sum = 0.0;
      double sum_sq = 0.0;
      for (int k = 0; k < kN; ++k) {
        const Vec3 x = from->mean + L * Vec3(n(rng()), n(rng()), n(rng()));
        const double r = from == &ga ? la(x) - lb(x) : lb(x) - la(x);
        sum += r;
        sum_sq += r * r;
      }
      const double mean = sum / kN;
      estimate += mean;
      variance += (sum_sq / kN - mean * mean) / kN;
    }
    const double exact = ndd(a, b, config_of(c));
    const double se = std::sqrt(variance);
    EXPECT_NEAR(estimate, exact, 5.0 * se) << "pair " << i << " se " << se;
    EXPECT_LT(se, 0.05 * exact + 0.01) << "the estimate must be informative";
    ++pairs;
  }
  EXPECT_GE(pairs, 20);
}

TEST(Ndd, ResidualSquaredNormEqualsDivergence) {
  for (int i = 0; i < 300; ++i) {
    Gaussian3 p;
    Gaussian3 q;
    if (i % 2 == 0) {  // general orientations
      std::normal_distribution<double> n(0.0, 2.0);
      p = {Vec3(n(rng()), n(rng()), n(rng())), random_spd(0.05, 4.0)};
      q = {Vec3(n(rng()), n(rng()), n(rng())), random_spd(0.05, 4.0)};
    } else {
      const BoxGaussianConfig cfg = config_of(kAll[(i / 2) % 3]);
      p = box_gaussian(random_box(), cfg);
      q = box_gaussian(random_box(), cfg);
    }
    const double div = normal_distribution_divergence(p, q);
    const Vec6 r = ndd_residual(p, q);
    EXPECT_LT(std::abs(r.squaredNorm() - div) / div, 1e-9) << "sample " << i;
    // The first three components carry the Mahalanobis term alone.
    const Vec3 d = p.mean - q.mean;
    const double mahalanobis = 0.5 * d.dot((p.cov.inverse() + q.cov.inverse()) * d);
    EXPECT_LT(std::abs(r.head<3>().squaredNorm() - mahalanobis) / std::max(1e-12, div), 1e-9);
  }
}

TEST(Ndd, CarOffsetsAndTurnsHandValues) {
  // The numbers quoted in docs/geometry.md: identical cars, offset d along the length gives
  // d^2 / v_l (Eq. 17 with Sigma1 = Sigma2), along the width d^2 / v_w; a 90-degree turn gives
  // v_w / v_l + v_l / v_w - 2; a 180-degree flip gives 0.
  const Box3 car{Vec3(10.0, 5.0, 0.8), Vec3(4.5, 1.8, 1.5), 0.4};
  const Vec3 fwd(std::cos(car.yaw), std::sin(car.yaw), 0.0);
  const Vec3 left(-std::sin(car.yaw), std::cos(car.yaw), 0.0);
  for (BoxCovariance c : kAll) {
    const Vec3 v = box_variances(car.size, config_of(c));
    for (double d : {0.5, 1.0, 2.0}) {
      Box3 m = car;
      m.center = car.center + d * fwd;
      EXPECT_NEAR(ndd(car, m, config_of(c)), d * d / v.x(), 1e-12);
      m.center = car.center + d * left;
      EXPECT_NEAR(ndd(car, m, config_of(c)), d * d / v.y(), 1e-12);
    }
    Box3 turned = car;
    turned.yaw += kPi / 2;
    EXPECT_NEAR(ndd(car, turned, config_of(c)), v.y() / v.x() + v.x() / v.y() - 2.0, 1e-12);
    EXPECT_NEAR(ndd(car, car.flipped(), config_of(c)), 0.0, 1e-12);
  }
  // Printed: 0.6/1.5 + 1.5/0.6 - 2 = 0.9; the squared fits: 0.16 + 6.25 - 2 = 4.41.
  Box3 turned = car;
  turned.yaw += kPi / 2;
  EXPECT_NEAR(ndd(car, turned), 0.9, 1e-12);
  EXPECT_NEAR(ndd(car, turned, config_of(BoxCovariance::Uniform)), 4.41, 1e-12);
}

TEST(Ndd, PrintedCovarianceDependsOnUnits) {
  // Printed variances are lengths: expressing the same pair in millimetres multiplies the
  // Mahalanobis term by 1000. The squared fits are unit-free.
  const Box3 a{Vec3::Zero(), Vec3(4.5, 1.8, 1.5), 0.0};
  const Box3 b{Vec3(1.0, 0.0, 0.0), Vec3(4.5, 1.8, 1.5), 0.0};
  const Box3 a_mm{a.center * 1000.0, a.size * 1000.0, a.yaw};
  const Box3 b_mm{b.center * 1000.0, b.size * 1000.0, b.yaw};
  EXPECT_NEAR(ndd(a_mm, b_mm) / ndd(a, b), 1000.0, 1e-9);
  for (BoxCovariance c : {BoxCovariance::ThreeSigma, BoxCovariance::Uniform}) {
    EXPECT_NEAR(ndd(a_mm, b_mm, config_of(c)), ndd(a, b, config_of(c)), 1e-9);
  }
}

TEST(Ndd, BadInputThrows) {
  const Box3 ok{Vec3::Zero(), Vec3(4, 2, 1.5), 0.0};
  Box3 flat = ok;
  flat.size.z() = 0.0;
  Box3 nan_centre = ok;
  nan_centre.center.x() = std::nan("");
  Box3 inf_yaw = ok;
  inf_yaw.yaw = INFINITY;
  for (const Box3& bad : {flat, nan_centre, inf_yaw}) {
    EXPECT_THROW((void)ndd(ok, bad), std::invalid_argument);
    EXPECT_THROW((void)ndd(bad, ok), std::invalid_argument);
    EXPECT_THROW((void)box_gaussian(bad), std::invalid_argument);
  }
  const Gaussian3 g = box_gaussian(ok);
  Gaussian3 indefinite = g;
  indefinite.cov(1, 1) = -1.0;
  Gaussian3 nan_cov = g;
  nan_cov.cov(0, 1) = std::nan("");
  for (const Gaussian3& bad : {indefinite, nan_cov}) {
    EXPECT_THROW((void)normal_distribution_divergence(g, bad), std::invalid_argument);
    EXPECT_THROW((void)normal_distribution_divergence(bad, g), std::invalid_argument);
    EXPECT_THROW((void)ndd_residual(g, bad), std::invalid_argument);
  }
}

TEST(BoxGaussianConfig, ValidateAndFields) {
  BoxGaussianConfig cfg;
  EXPECT_NO_THROW(cfg.validate());
  for (double bad : {0.0, -1.0, std::nan(""), static_cast<double>(INFINITY)}) {
    cfg.scale = bad;
    try {
      cfg.validate();
      ADD_FAILURE() << "scale " << bad << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.field(), "scale");
    }
  }
  std::vector<std::string> names;
  struct Visitor {
    std::vector<std::string>* names;
    void operator()(const char* name, double&, const char*) { names->push_back(name); }
    void operator()(const char* name, BoxCovariance&, const char*, const EnumNames<BoxCovariance, 3>& t) {
      names->push_back(name);
      EXPECT_EQ(t[1].second, "three_sigma");
    }
  } visitor{&names};
  BoxGaussianConfig().fields(visitor);
  EXPECT_EQ(names, (std::vector<std::string>{"covariance", "scale"}));
}

}  // namespace
}  // namespace liotrack
