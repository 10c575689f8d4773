#include "liotrack/odometry/smoother.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "liotrack/core/stopwatch.hpp"
#include "liotrack/odometry/marginalization.hpp"

namespace liotrack {

void SmootherConfig::validate() const {
  require(max_iterations >= 1 && max_iterations <= 1000, "max_iterations", "must be in [1, 1000]");
  require(std::isfinite(max_solver_time) && max_solver_time > 0.0, "max_solver_time", "must be > 0");
  require(num_threads >= 1 && num_threads <= 256, "num_threads", "must be in [1, 256]");
  require(function_tolerance > 0.0 && function_tolerance < 1.0, "function_tolerance", "must be in (0, 1)");
  require(parameter_tolerance > 0.0 && parameter_tolerance < 1.0, "parameter_tolerance", "must be in (0, 1)");
}

namespace {

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct Block {
  BlockKind kind = BlockKind::Vector;
  int tangent = 0;
  std::vector<double> values;
  bool constant = false;
};

struct Entry {
  std::shared_ptr<const Factor> factor;
  std::vector<std::string> blocks;
  Loss loss;
};

// The pose manifold of factor.hpp. Factors already return tangent Jacobians, so the ambient
// Jacobian handed to Ceres is [J_tangent, 0] and PlusJacobian is [I_6; 0]: their product is
// J_tangent, which is all the solver uses.
class PoseManifold final : public ceres::Manifold {
 public:
  [[nodiscard]] int AmbientSize() const override { return 7; }
  [[nodiscard]] int TangentSize() const override { return 6; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override {
    block_plus(BlockKind::Pose, 6, x, delta, x_plus_delta);
    return true;
  }
  bool PlusJacobian(const double* /*x*/, double* jacobian) const override {
    Eigen::Map<Eigen::Matrix<double, 7, 6, Eigen::RowMajor>> J(jacobian);
    J.setZero();
    J.topRows<6>().setIdentity();
    return true;
  }
  bool Minus(const double* y, const double* x, double* y_minus_x) const override {
    block_minus(BlockKind::Pose, 6, y, x, y_minus_x);
    return true;
  }
  bool MinusJacobian(const double* /*x*/, double* jacobian) const override {
    Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>> J(jacobian);
    J.setZero();
    J.leftCols<6>().setIdentity();
    return true;
  }
};

class CostAdapter final : public ceres::CostFunction {
 public:
  CostAdapter(std::shared_ptr<const Factor> factor, std::vector<BlockKind> kinds)
      : factor_(std::move(factor)), kinds_(std::move(kinds)), tangent_(factor_->block_sizes()) {
    set_num_residuals(factor_->residual_size());
    for (std::size_t i = 0; i < kinds_.size(); ++i) {
      mutable_parameter_block_sizes()->push_back(block_ambient_size(kinds_[i], tangent_[i]));
    }
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    if (!jacobians) return factor_->evaluate(parameters, residuals, nullptr);
    const int r = num_residuals();
    std::vector<RowMat> local(kinds_.size());
    std::vector<double*> ptrs(kinds_.size(), nullptr);
    for (std::size_t i = 0; i < kinds_.size(); ++i) {
      if (!jacobians[i]) continue;
      if (kinds_[i] == BlockKind::Vector) {
        ptrs[i] = jacobians[i];  // tangent == ambient
      } else {
        local[i].resize(r, tangent_[i]);
        ptrs[i] = local[i].data();
      }
    }
    if (!factor_->evaluate(parameters, residuals, ptrs.data())) return false;
    for (std::size_t i = 0; i < kinds_.size(); ++i) {
      if (!jacobians[i] || kinds_[i] == BlockKind::Vector) continue;
      Eigen::Map<RowMat> J(jacobians[i], r, 7);
      J.leftCols(6) = local[i];
      J.col(6).setZero();
    }
    return true;
  }

 private:
  std::shared_ptr<const Factor> factor_;
  std::vector<BlockKind> kinds_;
  std::vector<int> tangent_;
};

ceres::LossFunction* make_loss(const Loss& loss) {
  switch (loss.kind) {
    case LossKind::Huber:
      return new ceres::HuberLoss(loss.scale);
    case LossKind::Cauchy:
      return new ceres::CauchyLoss(loss.scale);
    case LossKind::None:
      break;
  }
  return nullptr;
}

// rho(s) and rho'(s) of the losses above.
std::pair<double, double> loss_value(const Loss& loss, double s) {
  const double c2 = loss.scale * loss.scale;
  switch (loss.kind) {
    case LossKind::Huber:
      if (s <= c2) return {s, 1.0};
      return {2.0 * loss.scale * std::sqrt(s) - c2, loss.scale / std::sqrt(s)};
    case LossKind::Cauchy:
      return {c2 * std::log1p(s / c2), 1.0 / (1.0 + s / c2)};
    case LossKind::None:
      break;
  }
  return {s, 1.0};
}

}  // namespace

struct Smoother::Impl {
  SmootherConfig config;
  std::map<std::string, Block> blocks;
  std::map<FactorId, Entry> factors;
  FactorId next_id = 1;
  PoseManifold pose_manifold;

  Block& get(const std::string& name) {
    auto it = blocks.find(name);
    if (it == blocks.end()) throw std::invalid_argument("Smoother: no block '" + name + "'");
    return it->second;
  }
  const Block& get(const std::string& name) const {
    auto it = blocks.find(name);
    if (it == blocks.end()) throw std::invalid_argument("Smoother: no block '" + name + "'");
    return it->second;
  }
  void add(const std::string& name, Block b) {
    if (blocks.count(name)) throw std::invalid_argument("Smoother: block '" + name + "' exists");
    for (double v : b.values) {
      if (!std::isfinite(v)) throw std::invalid_argument("Smoother: block '" + name + "' not finite");
    }
    blocks.emplace(name, std::move(b));
  }
  std::vector<const double*> pointers(const Entry& e) const {
    std::vector<const double*> p;
    for (const auto& n : e.blocks) p.push_back(get(n).values.data());
    return p;
  }
};

Smoother::Smoother(const SmootherConfig& config) : impl_(std::make_unique<Impl>()) {
  config.validate();
  impl_->config = config;
}
Smoother::~Smoother() = default;
Smoother::Smoother(Smoother&&) noexcept = default;
Smoother& Smoother::operator=(Smoother&&) noexcept = default;

void Smoother::add_pose_block(const std::string& name, const SE3& T) {
  Block b;
  b.kind = BlockKind::Pose;
  b.tangent = 6;
  b.values.resize(7);
  write_pose(T, b.values.data());
  impl_->add(name, std::move(b));
}

void Smoother::add_vector_block(const std::string& name, const Eigen::VectorXd& value) {
  if (value.size() == 0) throw std::invalid_argument("Smoother: empty block '" + name + "'");
  Block b;
  b.tangent = static_cast<int>(value.size());
  b.values.assign(value.data(), value.data() + value.size());
  impl_->add(name, std::move(b));
}

bool Smoother::has_block(const std::string& name) const { return impl_->blocks.count(name) > 0; }
BlockKind Smoother::block_kind(const std::string& name) const { return impl_->get(name).kind; }

SE3 Smoother::pose(const std::string& name) const {
  const Block& b = impl_->get(name);
  if (b.kind != BlockKind::Pose) throw std::invalid_argument("Smoother: '" + name + "' is not a pose");
  return read_pose(b.values.data());
}

Eigen::VectorXd Smoother::vector(const std::string& name) const {
  const Block& b = impl_->get(name);
  return Eigen::Map<const Eigen::VectorXd>(b.values.data(), static_cast<Eigen::Index>(b.values.size()));
}

void Smoother::set_pose(const std::string& name, const SE3& T) {
  Block& b = impl_->get(name);
  if (b.kind != BlockKind::Pose) throw std::invalid_argument("Smoother: '" + name + "' is not a pose");
  write_pose(T, b.values.data());
}

void Smoother::set_vector(const std::string& name, const Eigen::VectorXd& value) {
  Block& b = impl_->get(name);
  if (b.kind != BlockKind::Vector || value.size() != b.tangent || !value.allFinite()) {
    throw std::invalid_argument("Smoother: bad value for '" + name + "'");
  }
  std::copy(value.data(), value.data() + value.size(), b.values.begin());
}

void Smoother::set_constant(const std::string& name, bool constant) { impl_->get(name).constant = constant; }

std::vector<std::string> Smoother::block_names() const {
  std::vector<std::string> out;
  for (const auto& [name, b] : impl_->blocks) out.push_back(name);
  return out;
}

FactorId Smoother::add_factor(std::shared_ptr<const Factor> factor,
                              const std::vector<std::string>& blocks, Loss loss) {
  if (!factor) throw std::invalid_argument("Smoother::add_factor: null factor");
  const std::vector<int> sizes = factor->block_sizes();
  if (sizes.size() != blocks.size()) {
    throw std::invalid_argument("Smoother::add_factor: factor expects " + std::to_string(sizes.size()) +
                                " blocks, got " + std::to_string(blocks.size()));
  }
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const Block& b = impl_->get(blocks[i]);
    if (b.tangent != sizes[i]) {
      throw std::invalid_argument("Smoother::add_factor: block '" + blocks[i] + "' has tangent size " +
                                  std::to_string(b.tangent) + ", factor expects " +
                                  std::to_string(sizes[i]));
    }
  }
  if (factor->residual_size() <= 0) throw std::invalid_argument("Smoother::add_factor: no residuals");
  const FactorId id = impl_->next_id++;
  impl_->factors.emplace(id, Entry{std::move(factor), blocks, loss});
  return id;
}

void Smoother::remove_factor(FactorId id) { impl_->factors.erase(id); }

std::vector<FactorId> Smoother::factors_of(const std::string& block) const {
  std::vector<FactorId> out;
  for (const auto& [id, e] : impl_->factors) {
    if (std::find(e.blocks.begin(), e.blocks.end(), block) != e.blocks.end()) out.push_back(id);
  }
  return out;
}

const Factor& Smoother::factor(FactorId id) const {
  const auto it = impl_->factors.find(id);
  if (it == impl_->factors.end()) throw std::invalid_argument("Smoother: no factor " + std::to_string(id));
  return *it->second.factor;
}

std::size_t Smoother::num_factors() const { return impl_->factors.size(); }
std::size_t Smoother::num_blocks() const { return impl_->blocks.size(); }

void Smoother::remove_block(const std::string& name) {
  (void)impl_->get(name);
  for (FactorId id : factors_of(name)) impl_->factors.erase(id);
  impl_->blocks.erase(name);
}

FactorId Smoother::marginalize(const std::vector<std::string>& names) {
  Impl& m = *impl_;
  const std::set<std::string> marg(names.begin(), names.end());
  for (const auto& n : marg) (void)m.get(n);
  // The factors on the marginalised blocks and the blocks they connect; marginalised first.
  std::vector<FactorId> ids;
  std::vector<std::string> order(marg.begin(), marg.end());
  for (const auto& [id, e] : m.factors) {
    bool touches = false;
    for (const auto& b : e.blocks) touches = touches || marg.count(b) > 0;
    if (!touches) continue;
    ids.push_back(id);
    for (const auto& b : e.blocks) {
      if (std::find(order.begin(), order.end(), b) == order.end()) order.push_back(b);
    }
  }
  std::map<std::string, int> offset;
  int n = 0;
  int n_marg = 0;
  for (const auto& b : order) {
    offset[b] = n;
    n += m.get(b).tangent;
    if (marg.count(b)) n_marg = n;
  }
  // H = sum J^T J, b = sum J^T r, with the robust loss as the IRLS weight rho'(|r|^2).
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
  for (FactorId id : ids) {
    const Entry& e = m.factors.at(id);
    const int r = e.factor->residual_size();
    const std::vector<const double*> params = m.pointers(e);
    Eigen::VectorXd res(r);
    std::vector<RowMat> J(e.blocks.size());
    std::vector<double*> ptrs;
    for (std::size_t i = 0; i < e.blocks.size(); ++i) {
      J[i].resize(r, m.get(e.blocks[i]).tangent);
      ptrs.push_back(J[i].data());
    }
    if (!e.factor->evaluate(params.data(), res.data(), ptrs.data())) continue;
    const double w = std::sqrt(loss_value(e.loss, res.squaredNorm()).second);
    res *= w;
    for (auto& Ji : J) Ji *= w;
    for (std::size_t i = 0; i < e.blocks.size(); ++i) {
      const int oi = offset[e.blocks[i]];
      const int ni = static_cast<int>(J[i].cols());
      g.segment(oi, ni) += J[i].transpose() * res;
      for (std::size_t j = 0; j < e.blocks.size(); ++j) {
        const int oj = offset[e.blocks[j]];
        H.block(oi, oj, ni, J[j].cols()) += J[i].transpose() * J[j];
      }
    }
  }
  std::vector<PriorBlock> kept;
  std::vector<std::string> kept_names;
  for (const auto& b : order) {
    if (marg.count(b)) continue;
    const Block& blk = m.get(b);
    kept.push_back({blk.kind, blk.tangent, blk.values});
    kept_names.push_back(b);
  }
  for (FactorId id : ids) m.factors.erase(id);
  for (const auto& b : marg) m.blocks.erase(b);
  if (kept.empty()) return 0;
  Eigen::MatrixXd Hs;
  Eigen::VectorXd bs;
  schur_complement(H, g, n_marg, Hs, bs);
  auto prior = std::make_shared<MarginalizationPrior>(std::move(kept), Hs, bs);
  if (prior->residual_size() == 0) return 0;
  return add_factor(prior, kept_names);
}

SolveSummary Smoother::solve() {
  Impl& m = *impl_;
  SolveSummary summary;
  const Stopwatch watch;
  ceres::Problem::Options popts;
  popts.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  popts.enable_fast_removal = false;
  ceres::Problem problem(popts);
  std::set<const double*> used;
  for (const auto& [id, e] : m.factors) {
    std::vector<double*> params;
    std::vector<BlockKind> kinds;
    for (const auto& n : e.blocks) {
      Block& b = m.get(n);
      params.push_back(b.values.data());
      kinds.push_back(b.kind);
    }
    problem.AddResidualBlock(new CostAdapter(e.factor, kinds), make_loss(e.loss), params);
  }
  int free_blocks = 0;
  for (auto& [name, b] : m.blocks) {
    if (!problem.HasParameterBlock(b.values.data())) continue;
    if (b.kind == BlockKind::Pose) problem.SetManifold(b.values.data(), &m.pose_manifold);
    if (b.constant) {
      problem.SetParameterBlockConstant(b.values.data());
    } else {
      ++free_blocks;
    }
  }
  if (m.factors.empty() || free_blocks == 0) {
    summary.initial_cost = summary.final_cost = cost();
    summary.usable = true;
    summary.time = watch.elapsed();
    return summary;
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  if (m.config.linear_solver == LinearSolver::Sparse) {
    // Sparse Cholesky with the best library this Ceres has; a Ceres built without any sparse
    // library (not Debian's, which has SuiteSparse) solves dense instead of failing.
    for (const auto lib : {ceres::SUITE_SPARSE, ceres::EIGEN_SPARSE, ceres::ACCELERATE_SPARSE}) {
      if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(lib)) {
        options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
        options.sparse_linear_algebra_library_type = lib;
        break;
      }
    }
    summary.dense_fallback = options.linear_solver_type != ceres::SPARSE_NORMAL_CHOLESKY;
  }
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.max_num_iterations = m.config.max_iterations;
  options.max_solver_time_in_seconds = m.config.max_solver_time;
  options.num_threads = m.config.num_threads;
  options.function_tolerance = m.config.function_tolerance;
  options.parameter_tolerance = m.config.parameter_tolerance;
  options.gradient_tolerance = 1e-4 * m.config.function_tolerance;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary s;
  ceres::Solve(options, &problem, &s);
  summary.iterations = static_cast<int>(s.iterations.size());
  summary.initial_cost = s.initial_cost;
  summary.final_cost = s.final_cost;
  summary.usable = s.IsSolutionUsable();
  summary.time = watch.elapsed();
  return summary;
}

double Smoother::cost() const {
  double total = 0.0;
  for (const auto& [id, e] : impl_->factors) {
    const std::vector<const double*> params = impl_->pointers(e);
    Eigen::VectorXd r(e.factor->residual_size());
    if (!e.factor->evaluate(params.data(), r.data(), nullptr)) continue;
    total += 0.5 * loss_value(e.loss, r.squaredNorm()).first;
  }
  return total;
}

}  // namespace liotrack
