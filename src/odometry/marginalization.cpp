#include "liotrack/odometry/marginalization.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>

namespace liotrack {

void schur_complement(const Eigen::MatrixXd& H, const Eigen::VectorXd& b, int m,
                      Eigen::MatrixXd& H_out, Eigen::VectorXd& b_out, double eps) {
  const int n = static_cast<int>(H.rows());
  if (H.cols() != n || b.size() != n || m < 0 || m > n) {
    throw std::invalid_argument("schur_complement: size mismatch");
  }
  const int k = n - m;
  const Eigen::MatrixXd Hmm = 0.5 * (H.topLeftCorner(m, m) + H.topLeftCorner(m, m).transpose());
  Eigen::MatrixXd Hmm_inv = Eigen::MatrixXd::Zero(m, m);
  if (m > 0) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Hmm);
    const Eigen::VectorXd ev = es.eigenvalues();
    const double max_ev = ev.maxCoeff();
    Eigen::VectorXd inv = Eigen::VectorXd::Zero(m);
    for (int i = 0; i < m; ++i) {
      if (ev[i] > eps * max_ev && ev[i] > 0.0) inv[i] = 1.0 / ev[i];
    }
    Hmm_inv = es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose();
  }
  const Eigen::MatrixXd Hkm = H.bottomLeftCorner(k, m);
  H_out = H.bottomRightCorner(k, k) - Hkm * Hmm_inv * Hkm.transpose();
  H_out = 0.5 * (H_out + H_out.transpose());
  b_out = b.tail(k) - Hkm * Hmm_inv * b.head(m);
}

MarginalizationPrior::MarginalizationPrior(std::vector<PriorBlock> blocks,
                                           const Eigen::MatrixXd& H, const Eigen::VectorXd& b,
                                           double eps)
    : blocks_(std::move(blocks)) {
  int n = 0;
  for (const PriorBlock& blk : blocks_) {
    const int ambient = block_ambient_size(blk.kind, blk.tangent_size);
    if (blk.tangent_size <= 0 || static_cast<int>(blk.x0.size()) != ambient ||
        (blk.kind == BlockKind::Pose && blk.tangent_size != 6)) {
      throw std::invalid_argument("MarginalizationPrior: bad block layout");
    }
    offsets_.push_back(n);
    n += blk.tangent_size;
  }
  if (H.rows() != n || H.cols() != n || b.size() != n || !H.allFinite() || !b.allFinite()) {
    throw std::invalid_argument("MarginalizationPrior: H, b do not match the blocks");
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (H + H.transpose()));
  const Eigen::VectorXd ev = es.eigenvalues();
  const double max_ev = n > 0 ? ev.maxCoeff() : 0.0;
  std::vector<int> keep;
  for (int i = 0; i < n; ++i) {
    if (ev[i] > eps * max_ev && ev[i] > 0.0) keep.push_back(i);
  }
  const int rank = static_cast<int>(keep.size());
  J0_.resize(rank, n);
  r0_.resize(rank);
  for (int r = 0; r < rank; ++r) {
    const int i = keep[r];
    const double s = std::sqrt(ev[i]);
    J0_.row(r) = s * es.eigenvectors().col(i).transpose();
    r0_[r] = es.eigenvectors().col(i).dot(b) / s;
  }
}

std::vector<int> MarginalizationPrior::block_sizes() const {
  std::vector<int> sizes;
  for (const PriorBlock& blk : blocks_) sizes.push_back(blk.tangent_size);
  return sizes;
}

bool MarginalizationPrior::evaluate(const double* const* blocks, double* residuals,
                                    double* const* jacobians) const {
  const int n = static_cast<int>(J0_.cols());
  Eigen::VectorXd dx(n);
  for (std::size_t i = 0; i < blocks_.size(); ++i) {
    const PriorBlock& blk = blocks_[i];
    block_minus(blk.kind, blk.tangent_size, blocks[i], blk.x0.data(), dx.data() + offsets_[i]);
  }
  Eigen::Map<Eigen::VectorXd>(residuals, J0_.rows()) = r0_ + J0_ * dx;
  if (!jacobians) return true;
  using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  for (std::size_t i = 0; i < blocks_.size(); ++i) {
    if (!jacobians[i]) continue;
    const PriorBlock& blk = blocks_[i];
    RowMat Jm(blk.tangent_size, blk.tangent_size);
    block_minus_jacobian(blk.kind, blk.tangent_size, blocks[i], blk.x0.data(), Jm.data());
    Eigen::Map<RowMat>(jacobians[i], J0_.rows(), blk.tangent_size) =
        J0_.middleCols(offsets_[i], blk.tangent_size) * Jm;
  }
  return true;
}

}  // namespace liotrack
