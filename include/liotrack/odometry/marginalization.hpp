#pragma once
// Marginalisation of states that leave the window: the Schur complement of the linearised
// factors that touch them (Sibley et al. 2010; Leutenegger et al., OKVIS, 2015), kept as a
// Gaussian prior on the states they were connected to.
//
// With the factors' stacked Jacobian J and residual r at the current estimate x0, ordered
// [marginalised m; kept k]: H = J^T J, b = J^T r, and
//   H* = H_kk - H_km H_mm^+ H_mk,   b* = b_k - H_km H_mm^+ b_m.
// The prior on the kept blocks, dx = x (-) x0 (stacked tangents), is
//   1/2 |r(x)|^2 = 1/2 dx^T H* dx + b*^T dx + const,
//   r(x) = S^(1/2) V^T dx + S^(-1/2) V^T b*     with H* = V S V^T (eigenvalues <= eps dropped)
// and Jacobian S^(1/2) V^T d(x (-) x0)/dx (block_minus_jacobian). The linearisation point
// stays fixed (first-estimate Jacobians are not enforced; the kept states move little).

#include <vector>

#include "liotrack/odometry/factor.hpp"

namespace liotrack {

/// The Schur complement of the first m tangent dimensions of (H, b); H_mm is inverted in the
/// eigen basis, dropping eigenvalues below eps * max (a pseudo-inverse).
void schur_complement(const Eigen::MatrixXd& H, const Eigen::VectorXd& b, int m,
                      Eigen::MatrixXd& H_out, Eigen::VectorXd& b_out, double eps = 1e-10);

/// One block of a prior: its kind, tangent size and linearisation point.
struct PriorBlock {
  BlockKind kind = BlockKind::Vector;
  int tangent_size = 0;
  std::vector<double> x0;  ///< values at the linearisation point (7 for a pose)
};

class MarginalizationPrior final : public Factor {
 public:
  /// H (n x n) and b (n) over the blocks' stacked tangents, n = sum of tangent sizes.
  /// Throws std::invalid_argument for mismatched sizes or non-finite input.
  MarginalizationPrior(std::vector<PriorBlock> blocks, const Eigen::MatrixXd& H,
                       const Eigen::VectorXd& b, double eps = 1e-10);

  [[nodiscard]] int residual_size() const override { return static_cast<int>(J0_.rows()); }
  [[nodiscard]] std::vector<int> block_sizes() const override;
  bool evaluate(const double* const* blocks, double* residuals,
                double* const* jacobians) const override;

  [[nodiscard]] const std::vector<PriorBlock>& blocks() const { return blocks_; }

 private:
  std::vector<PriorBlock> blocks_;
  std::vector<int> offsets_;
  Eigen::MatrixXd J0_;  // S^(1/2) V^T (rank x n)
  Eigen::VectorXd r0_;  // S^(-1/2) V^T b
};

}  // namespace liotrack
