// The smoother: named blocks and factors, a solve that reaches the known optimum, and
// marginalisation that leaves the remaining estimate unchanged (exactly for a linear problem).
#include <gtest/gtest.h>

#include "factor_check.hpp"
#include "liotrack/odometry/lidar_factors.hpp"
#include "liotrack/odometry/smoother.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

// r = A_0 x_0 + A_1 x_1 + ... - c (linear, whitened).
class LinearFactor final : public Factor {
 public:
  LinearFactor(std::vector<Eigen::MatrixXd> A, Eigen::VectorXd c) : A_(std::move(A)), c_(std::move(c)) {}
  [[nodiscard]] int residual_size() const override { return static_cast<int>(c_.size()); }
  [[nodiscard]] std::vector<int> block_sizes() const override {
    std::vector<int> s;
    for (const auto& a : A_) s.push_back(static_cast<int>(a.cols()));
    return s;
  }
  bool evaluate(const double* const* blocks, double* residuals, double* const* jacobians) const override {
    Eigen::VectorXd r = -c_;
    for (std::size_t i = 0; i < A_.size(); ++i) {
      r += A_[i] * Eigen::Map<const Eigen::VectorXd>(blocks[i], A_[i].cols());
      if (jacobians && jacobians[i]) {
        Eigen::Map<testing::RowMatX>(jacobians[i], A_[i].rows(), A_[i].cols()) = A_[i];
      }
    }
    Eigen::Map<Eigen::VectorXd>(residuals, r.size()) = r;
    return true;
  }

 private:
  std::vector<Eigen::MatrixXd> A_;
  Eigen::VectorXd c_;
};

std::shared_ptr<LinearFactor> unary(const Eigen::Vector2d& c, double s) {
  return std::make_shared<LinearFactor>(std::vector<Eigen::MatrixXd>{Eigen::Matrix2d::Identity() / s},
                                        c / s);
}
std::shared_ptr<LinearFactor> between(const Eigen::Vector2d& d, double s) {
  return std::make_shared<LinearFactor>(
      std::vector<Eigen::MatrixXd>{-Eigen::Matrix2d::Identity() / s, Eigen::Matrix2d::Identity() / s}, d / s);
}

TEST(Smoother, MarginalizingALinearChainKeepsTheEstimate) {
  // A chain x0 - x1 - x2 - x3 with a prior on x0, odometry between, and measurements on x1, x3.
  const auto build = [](Smoother& s) {
    for (const char* n : {"x0", "x1", "x2", "x3"}) s.add_vector_block(n, Eigen::Vector2d::Zero());
    s.add_factor(unary(Eigen::Vector2d(0, 0), 0.1), {"x0"});
    s.add_factor(between(Eigen::Vector2d(1, 0.5), 0.2), {"x0", "x1"});
    s.add_factor(between(Eigen::Vector2d(1, -0.2), 0.2), {"x1", "x2"});
    s.add_factor(between(Eigen::Vector2d(0.9, 0.1), 0.2), {"x2", "x3"});
    s.add_factor(unary(Eigen::Vector2d(1.2, 0.4), 0.3), {"x1"});
    s.add_factor(unary(Eigen::Vector2d(3.1, 0.3), 0.3), {"x3"});
  };
  // A linear problem: the solver runs to convergence, so both answers are exact to 1e-8.
  SmootherConfig tight;
  tight.max_iterations = 100;
  tight.function_tolerance = 1e-14;
  tight.parameter_tolerance = 1e-14;
  Smoother joint(tight);
  build(joint);
  ASSERT_TRUE(joint.solve().usable);

  Smoother window(tight);
  build(window);
  // Marginalise x0 then x1 at arbitrary (non-optimal) linearisation points: for a linear
  // problem the prior is exact whatever the point.
  window.set_vector("x0", Eigen::Vector2d(0.3, -0.7));
  window.set_vector("x1", Eigen::Vector2d(2.0, 1.0));
  const FactorId prior0 = window.marginalize({"x0"});
  EXPECT_NE(prior0, 0U);
  EXPECT_FALSE(window.has_block("x0"));
  window.marginalize({"x1"});
  EXPECT_EQ(window.num_blocks(), 2U);
  ASSERT_TRUE(window.solve().usable);
  for (const char* n : {"x2", "x3"}) {
    EXPECT_LT((window.vector(n) - joint.vector(n)).norm(), 1e-8) << n;
  }
}

TEST(Smoother, SolvesPosesThroughTheManifoldAndMarginalizesAtTheOptimum) {
  // Three poses with absolute LiDAR-pose measurements and between constraints built from
  // LidarPoseFactors of the differences (T_body_lidar = relative transform).
  const SE3 T0(SO3::exp(Vec3(0.1, -0.2, 0.3)), Vec3(1, 2, 3));
  const SE3 T1 = T0 * SE3(SO3::exp(Vec3(0, 0, 0.2)), Vec3(1, 0, 0));
  Smoother s;
  s.add_pose_block("a", SE3());
  s.add_pose_block("b", SE3());
  s.add_factor(std::make_shared<LidarPoseFactor>(T0, 100.0 * Mat6::Identity(), SE3()), {"a"});
  s.add_factor(std::make_shared<LidarPoseFactor>(T1, 100.0 * Mat6::Identity(), SE3()), {"b"});
  ASSERT_TRUE(s.solve().usable);
  EXPECT_LT((s.pose("a").inverse() * T0).log().norm(), 1e-8);
  EXPECT_LT((s.pose("b").inverse() * T1).log().norm(), 1e-8);
  EXPECT_LT(s.cost(), 1e-12);
  EXPECT_EQ(s.factors_of("a").size(), 1U);
  // Marginalising a block with no neighbours leaves no prior.
  EXPECT_EQ(s.marginalize({"a"}), 0U);
  EXPECT_EQ(s.num_factors(), 1U);
}

TEST(Smoother, SparseAndDenseSolversReachTheSameOptimum) {
  // A chain of 2D states, unary and between factors: the least-squares optimum by hand is the
  // normal equations' solution; both linear solvers reach it.
  Eigen::Vector2d sol[2][6];
  const std::vector<std::string> x_name{"x0", "x1", "x2", "x3", "x4", "x5"};
  for (int pass = 0; pass < 2; ++pass) {
    SmootherConfig cfg;
    cfg.linear_solver = pass == 0 ? LinearSolver::Dense : LinearSolver::Sparse;
    cfg.function_tolerance = 1e-14;  // run LM to the optimum (its damping stops it ~1e-5 short otherwise)
    cfg.parameter_tolerance = 1e-14;
    cfg.max_iterations = 50;
    Smoother s(cfg);
    for (int i = 0; i < 6; ++i) {
      s.add_vector_block(x_name[i], Eigen::Vector2d::Zero());
      s.add_factor(unary(Eigen::Vector2d(i, -i), 2.0), {x_name[i]});
      if (i > 0) s.add_factor(between(Eigen::Vector2d(1.5, -0.5), 0.5), {x_name[i - 1], x_name[i]});
    }
    const SolveSummary sum = s.solve();
    ASSERT_TRUE(sum.usable);
    EXPECT_TRUE(pass == 1 || !sum.dense_fallback);  // only a sparse request can fall back
    for (int i = 0; i < 6; ++i) sol[pass][i] = s.vector(x_name[i]);
  }
  // Normal equations, per axis (the axes decouple): (I/4 + L/0.25) x = c/4 + D^T d / 0.25.
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(6, 6) / 4.0;
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(6, 2);
  for (int i = 0; i < 6; ++i) b.row(i) = Eigen::Vector2d(i, -i).transpose() / 4.0;
  for (int i = 1; i < 6; ++i) {
    H(i, i) += 4.0;
    H(i - 1, i - 1) += 4.0;
    H(i, i - 1) -= 4.0;
    H(i - 1, i) -= 4.0;
    b.row(i) += 4.0 * Eigen::Vector2d(1.5, -0.5).transpose();
    b.row(i - 1) -= 4.0 * Eigen::Vector2d(1.5, -0.5).transpose();
  }
  const Eigen::MatrixXd x = H.ldlt().solve(b);
  for (int i = 0; i < 6; ++i) {
    EXPECT_LT((sol[0][i] - x.row(i).transpose()).norm(), 1e-7) << i;
    EXPECT_LT((sol[1][i] - x.row(i).transpose()).norm(), 1e-7) << i;
  }
}

TEST(Smoother, RejectsMismatchedFactors) {
  Smoother s;
  s.add_vector_block("v", Eigen::Vector3d::Zero());
  EXPECT_THROW(s.add_vector_block("v", Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(s.add_factor(unary(Eigen::Vector2d::Zero(), 1.0), {"v"}), std::invalid_argument);
  EXPECT_THROW(s.add_factor(unary(Eigen::Vector2d::Zero(), 1.0), {"missing"}), std::invalid_argument);
  EXPECT_THROW(s.add_vector_block("nan", Eigen::Vector2d(std::nan(""), 0)), std::invalid_argument);
}

TEST(Smoother, RobustLossDownweightsAnOutlier) {
  Smoother s;
  s.add_vector_block("x", Eigen::Vector2d::Zero());
  for (int k = 0; k < 5; ++k) s.add_factor(unary(Eigen::Vector2d(1.0, 1.0), 0.1), {"x"}, {LossKind::Cauchy, 1.0});
  s.add_factor(unary(Eigen::Vector2d(50.0, -50.0), 0.1), {"x"}, {LossKind::Cauchy, 1.0});
  ASSERT_TRUE(s.solve().usable);
  // Without the loss the mean would be (9.2, -7.5); with Cauchy the outlier barely counts.
  EXPECT_LT((s.vector("x") - Eigen::Vector2d(1.0, 1.0)).norm(), 0.01);
}

}  // namespace
}  // namespace liotrack
