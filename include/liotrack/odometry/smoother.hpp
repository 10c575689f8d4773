#pragma once
// The sliding-window smoother: named parameter blocks and factors in one non-linear least
// squares problem, solved by Ceres (Levenberg-Marquardt, dense normal equations), with
// Schur-complement marginalisation of blocks that leave the window.
//
// The odometry keeps its states here under the names "x<k>/pose", "x<k>/vel", "x<k>/bias"
// (LIO) or "x<k>/pose", "x<k>/twist" (LiDAR-only), k the sweep index. Other components add
// their own blocks and factors to the same window between sweeps (the joint ego-object graph
// of seed 000, Eq. 18: "obj<id>/pose@<k>", motion and detection factors touching "x<k>/pose")
// and remove or marginalise them when they leave. The Ceres problem is rebuilt at every
// solve, so adding and removing is cheap and has no hidden state.

#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/odometry/factor.hpp"

namespace liotrack {

/// How the normal equations are solved: dense Cholesky (small windows: the odometry alone) or
/// sparse Cholesky (SuiteSparse/Eigen; windows with many object states, seed 000 Eq. 18).
enum class LinearSolver : std::uint8_t { Dense, Sparse };
inline constexpr EnumNames<LinearSolver, 2> kLinearSolverNames{
    {{LinearSolver::Dense, "dense"}, {LinearSolver::Sparse, "sparse"}}};

struct SmootherConfig {
  int max_iterations = 10;       ///< Levenberg-Marquardt iterations per solve
  double max_solver_time = 0.1;  ///< s, wall-clock cap per solve
  int num_threads = 1;           ///< Ceres threads (Jacobian evaluation)
  double function_tolerance = 1e-6;  ///< relative cost change that ends a solve
  double parameter_tolerance = 1e-8; ///< relative step size that ends a solve
  LinearSolver linear_solver = LinearSolver::Dense;

  template <class V>
  void fields(V& v) {
    v("max_iterations", max_iterations, "Levenberg-Marquardt iterations per solve");
    v("max_solver_time", max_solver_time, "s, wall-clock cap per solve");
    v("num_threads", num_threads, "threads of the solver");
    v("function_tolerance", function_tolerance, "relative cost change that ends a solve");
    v("parameter_tolerance", parameter_tolerance, "relative step that ends a solve");
    v("linear_solver", linear_solver, "dense|sparse normal equations", kLinearSolverNames);
  }
  void validate() const;
};

/// Robust loss applied to a factor's squared norm s = |r|^2: Huber rho(s) = s for s <= c^2,
/// 2c sqrt(s) - c^2 otherwise; Cauchy rho(s) = c^2 log(1 + s / c^2).
enum class LossKind : std::uint8_t { None, Huber, Cauchy };
struct Loss {
  LossKind kind = LossKind::None;
  double scale = 1.0;  ///< c, in units of the whitened residual
};

using FactorId = std::uint64_t;

struct SolveSummary {
  int iterations = 0;
  double initial_cost = 0.0;  ///< 1/2 sum rho(|r|^2)
  double final_cost = 0.0;
  bool usable = false;        ///< Ceres returned a usable solution
  bool dense_fallback = false;  ///< sparse asked for, but this Ceres has no sparse library
  double time = 0.0;          ///< s
};

class Smoother {
 public:
  explicit Smoother(const SmootherConfig& config = {});
  ~Smoother();
  Smoother(Smoother&&) noexcept;
  Smoother& operator=(Smoother&&) noexcept;

  // Blocks. add_* throw std::invalid_argument when the name exists or values are not finite.
  void add_pose_block(const std::string& name, const SE3& T_world_body);
  void add_vector_block(const std::string& name, const Eigen::VectorXd& value);
  [[nodiscard]] bool has_block(const std::string& name) const;
  [[nodiscard]] BlockKind block_kind(const std::string& name) const;
  [[nodiscard]] SE3 pose(const std::string& name) const;
  [[nodiscard]] Eigen::VectorXd vector(const std::string& name) const;
  void set_pose(const std::string& name, const SE3& T);
  void set_vector(const std::string& name, const Eigen::VectorXd& value);
  /// A constant block is not optimised (its factors still count).
  void set_constant(const std::string& name, bool constant);
  [[nodiscard]] std::vector<std::string> block_names() const;

  // Factors. The block names must exist and match the factor's block_sizes().
  FactorId add_factor(std::shared_ptr<const Factor> factor, const std::vector<std::string>& blocks,
                      Loss loss = {});
  void remove_factor(FactorId id);
  [[nodiscard]] std::vector<FactorId> factors_of(const std::string& block) const;
  [[nodiscard]] const Factor& factor(FactorId id) const;
  [[nodiscard]] std::size_t num_factors() const;
  [[nodiscard]] std::size_t num_blocks() const;

  /// Removes a block and every factor that touches it (their information is dropped).
  void remove_block(const std::string& name);
  /// Marginalises the named blocks: the factors that touch them become one
  /// MarginalizationPrior on their remaining neighbours; returns the prior's id (0 when no
  /// neighbour remains).
  FactorId marginalize(const std::vector<std::string>& names);

  /// Optimises every non-constant block.
  SolveSummary solve();
  /// 1/2 sum rho(|r|^2) at the current values.
  [[nodiscard]] double cost() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace liotrack
