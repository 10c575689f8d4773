#pragma once
// One checker for every factor: analytic tangent Jacobians against central differences taken
// through the block's own (+) operation (factor.hpp).

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "liotrack/odometry/factor.hpp"

namespace liotrack::testing {

struct BlockValue {
  BlockKind kind = BlockKind::Vector;
  std::vector<double> x;
};

inline BlockValue pose_block(const SE3& T) {
  BlockValue b{BlockKind::Pose, std::vector<double>(7)};
  write_pose(T, b.x.data());
  return b;
}
inline BlockValue vector_block(const Eigen::VectorXd& v) {
  return {BlockKind::Vector, std::vector<double>(v.data(), v.data() + v.size())};
}

using RowMatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Residual of the factor at the given values.
inline Eigen::VectorXd factor_residual(const Factor& f, const std::vector<BlockValue>& blocks) {
  std::vector<const double*> p;
  for (const auto& b : blocks) p.push_back(b.x.data());
  Eigen::VectorXd r(f.residual_size());
  EXPECT_TRUE(f.evaluate(p.data(), r.data(), nullptr));
  return r;
}

/// Max |J_analytic - J_numeric| over all blocks, each relative to (1 + max|J_numeric|).
inline double max_jacobian_error(const Factor& f, const std::vector<BlockValue>& blocks,
                                 double h = 1e-6) {
  const std::vector<int> sizes = f.block_sizes();
  EXPECT_EQ(sizes.size(), blocks.size());
  const int r = f.residual_size();
  std::vector<const double*> p;
  for (const auto& b : blocks) p.push_back(b.x.data());
  std::vector<RowMatX> J(blocks.size());
  std::vector<double*> jp;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    J[i].resize(r, sizes[i]);
    jp.push_back(J[i].data());
  }
  Eigen::VectorXd r0(r);
  EXPECT_TRUE(f.evaluate(p.data(), r0.data(), jp.data()));
  double worst = 0.0;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    RowMatX Jn(r, sizes[i]);
    for (int k = 0; k < sizes[i]; ++k) {
      std::vector<BlockValue> plus = blocks;
      std::vector<BlockValue> minus = blocks;
      std::vector<double> d(sizes[i], 0.0);
      d[k] = h;
      block_plus(blocks[i].kind, sizes[i], blocks[i].x.data(), d.data(), plus[i].x.data());
      d[k] = -h;
      block_plus(blocks[i].kind, sizes[i], blocks[i].x.data(), d.data(), minus[i].x.data());
      Jn.col(k) = (factor_residual(f, plus) - factor_residual(f, minus)) / (2.0 * h);
    }
    const double scale = 1.0 + Jn.cwiseAbs().maxCoeff();
    worst = std::max(worst, (J[i] - Jn).cwiseAbs().maxCoeff() / scale);
  }
  return worst;
}

}  // namespace liotrack::testing
