#include "liotrack/odometry/registration.hpp"

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>

namespace liotrack {

void RegistrationConfig::validate() const {
  require(max_iterations >= 1 && max_iterations <= 1000, "max_iterations", "must be in [1, 1000]");
  require(std::isfinite(convergence) && convergence > 0.0, "convergence", "must be > 0");
  require(num_neighbors >= 3 && num_neighbors <= 32, "num_neighbors", "must be in [3, 32]");
  require(max_neighbors == 0 || (max_neighbors >= num_neighbors && max_neighbors <= 32), "max_neighbors",
          "must be 0 or in [num_neighbors, 32]");
  require(std::isfinite(max_neighbor_distance) && max_neighbor_distance > 0.0, "max_neighbor_distance",
          "must be > 0");
  require(std::isfinite(max_plane_rms) && max_plane_rms > 0.0, "max_plane_rms", "must be > 0");
  require(std::isfinite(plane_thickness) && plane_thickness >= 0.0, "plane_thickness", "must be >= 0");
  require(std::isfinite(kernel_scale) && kernel_scale > 0.0, "kernel_scale", "must be > 0");
  require(std::isfinite(max_residual) && max_residual > 0.0, "max_residual", "must be > 0");
  require(std::isfinite(reassociation_distance) && reassociation_distance >= 0.0,
          "reassociation_distance", "must be >= 0");
  require(std::isfinite(degeneracy_threshold) && degeneracy_threshold >= 0.0, "degeneracy_threshold",
          "must be >= 0");
  require(std::isfinite(point_sigma) && point_sigma > 0.0, "point_sigma", "must be > 0");
  require(min_correspondences >= 6, "min_correspondences", "must be >= 6");
  require(num_threads >= 1 && num_threads <= 256, "num_threads", "must be in [1, 256]");
}

namespace {

constexpr int kChunks = 64;         // fixed split: sums are identical for any thread count
constexpr double kLeverArm = 30.0;  // m, range at which reassociation_distance is measured
// Neighbours must spread in two directions: the middle eigenvalue at least this fraction of
// the largest (an extent ratio of 0.22). One scan ring gives an arc whose points are nearly
// collinear; with range noise its "plane" would get a normal along the ray, which pulls the
// pose back to the previous sweep (a sparse 16-beam LiDAR then stops moving).
constexpr double kMinSpreadRatio = 0.15;

struct Plane {
  Vec3 n = Vec3::Zero();
  double d = 0.0;
  double weight = 1.0;  // s^2 / (s^2 + lambda_min), 1 without plane_thickness
  bool valid = false;
};

struct Normal6 {
  Mat6 H = Mat6::Zero();
  Vec6 b = Vec6::Zero();
  double sq = 0.0;     // sum of squared residuals
  double range2 = 0.0; // sum of |R p|^2
  std::size_t n = 0;
  void add(const Normal6& o) {
    H += o.H;
    b += o.b;
    sq += o.sq;
    range2 += o.range2;
    n += o.n;
  }
};

// The plane through the k nearest map points: centroid and the eigenvector of the smallest
// eigenvalue of their covariance; rejected when the points are not flat (RMS off the plane)
// or nearly collinear (spread across their main line below three times the RMS off the plane,
// or below kMinSpreadRatio of their length). Known limitation: where one scan ring crosses an edge, the points of both
// faces can lie in one plane across the edge; the robust kernel bounds their influence.
// thickness s > 0 gives the plane the weight s^2 / (s^2 + lambda_min).
Plane fit_plane(std::span<const MapNeighbor> nb, double max_rms, double thickness) {
  Plane pl;
  Vec3 c = Vec3::Zero();
  for (const auto& m : nb) c += m.point;
  c /= static_cast<double>(nb.size());
  Mat3 C = Mat3::Zero();
  for (const auto& m : nb) {
    const Vec3 e = m.point - c;
    C += e * e.transpose();
  }
  C /= static_cast<double>(nb.size());
  Eigen::SelfAdjointEigenSolver<Mat3> es;
  es.computeDirect(C);
  const Vec3 ev = es.eigenvalues();  // ascending
  if (!(ev[0] <= max_rms * max_rms) || !(ev[1] > 9.0 * ev[0]) || !(ev[1] > kMinSpreadRatio * ev[2])) return pl;
  pl.n = es.eigenvectors().col(0).normalized();
  pl.d = -pl.n.dot(c);
  if (thickness > 0.0) pl.weight = thickness * thickness / (thickness * thickness + std::max(ev[0], 0.0));
  pl.valid = true;
  return pl;
}

}  // namespace

struct Registration::Impl {
  RegistrationConfig config;
  std::unique_ptr<oneapi::tbb::task_arena> arena;
  std::vector<Plane> planes;

  template <class F>
  void for_chunks(std::size_t n, F&& f) {
    const auto body = [&](int c) {
      const std::size_t begin = n * static_cast<std::size_t>(c) / kChunks;
      const std::size_t end = n * static_cast<std::size_t>(c + 1) / kChunks;
      f(c, begin, end);
    };
    if (!arena) {
      for (int c = 0; c < kChunks; ++c) body(c);
      return;
    }
    arena->execute([&] { oneapi::tbb::parallel_for(0, kChunks, body); });
  }
};

Registration::Registration(const RegistrationConfig& config) : impl_(std::make_unique<Impl>()) {
  config.validate();
  impl_->config = config;
  if (config.num_threads > 1) impl_->arena = std::make_unique<oneapi::tbb::task_arena>(config.num_threads);
}
Registration::~Registration() = default;
Registration::Registration(Registration&&) noexcept = default;
Registration& Registration::operator=(Registration&&) noexcept = default;
const RegistrationConfig& Registration::config() const { return impl_->config; }

RegistrationResult Registration::align(std::span<const Vec3> points, const VoxelHashMap& map,
                                       const SE3& guess, bool keep_correspondences, double kernel_scale) {
  Impl& m = *impl_;
  const RegistrationConfig& cfg = m.config;
  RegistrationResult result;
  result.T_world_lidar = guess;
  const std::size_t n = points.size();
  m.planes.assign(n, Plane{});
  if (n == 0 || map.empty()) return result;

  const std::size_t k_min = static_cast<std::size_t>(cfg.num_neighbors);
  const std::size_t k = static_cast<std::size_t>(std::max(cfg.max_neighbors, cfg.num_neighbors));
  const double c = kernel_scale > 0.0 ? kernel_scale : cfg.kernel_scale;
  const double c2 = c * c;
  SE3 T = guess;
  SE3 T_assoc;
  bool have_assoc = false;
  std::array<Normal6, kChunks> parts;
  Normal6 total;

  const auto associate = [&] {
    const Mat3 R = T.rotation();
    const Vec3 t = T.translation();
    m.for_chunks(n, [&](int, std::size_t begin, std::size_t end) {
      std::array<MapNeighbor, 32> buf;
      for (std::size_t i = begin; i < end; ++i) {
        const Vec3 q = R * points[i] + t;
        const std::size_t found = map.knn(q, k, cfg.max_neighbor_distance, std::span(buf.data(), k));
        m.planes[i] = found >= k_min ? fit_plane(std::span<const MapNeighbor>(buf.data(), found),
                                                 cfg.max_plane_rms, cfg.plane_thickness)
                                     : Plane{};
      }
    });
    T_assoc = T;
    have_assoc = true;
    ++result.associations;
  };

  const auto accumulate = [&] {
    const Mat3 R = T.rotation();
    const Vec3 t = T.translation();
    m.for_chunks(n, [&](int c, std::size_t begin, std::size_t end) {
      Normal6 acc;
      for (std::size_t i = begin; i < end; ++i) {
        const Plane& pl = m.planes[i];
        if (!pl.valid) continue;
        const Vec3 Rp = R * points[i];
        const double r = pl.n.dot(Rp + t) + pl.d;
        if (std::abs(r) > cfg.max_residual) continue;
        const double den = c2 + r * r;
        const double w = pl.weight * c2 * c2 / (den * den);
        Vec6 J;
        J << pl.n, Rp.cross(pl.n);
        acc.H.noalias() += w * J * J.transpose();
        acc.b.noalias() += w * r * J;
        acc.sq += r * r;
        acc.range2 += Rp.squaredNorm();
        ++acc.n;
      }
      parts[c] = acc;
    });
    total = Normal6{};
    for (const auto& p : parts) total.add(p);
  };

  // Eigen-decomposition of the scaled Hessian per correspondence: rotations times the RMS
  // range so that both halves are in metres.
  const auto scaled_eigen = [&](Eigen::SelfAdjointEigenSolver<Mat6>& es, Mat6& S) {
    const double L = std::sqrt(total.range2 / static_cast<double>(std::max<std::size_t>(total.n, 1)));
    S = Mat6::Identity();
    S.bottomRightCorner<3, 3>() *= 1.0 / std::max(L, 1.0);
    es.compute(S * total.H * S / static_cast<double>(std::max<std::size_t>(total.n, 1)));
  };

  for (int it = 0; it < cfg.max_iterations; ++it) {
    if (!have_assoc) {
      associate();
    } else {
      const SE3 D = T * T_assoc.inverse();
      const double moved = (T.translation() - T_assoc.translation()).norm() + D.so3().log().norm() * kLeverArm;
      if (moved > cfg.reassociation_distance) associate();
    }
    accumulate();
    result.iterations = it + 1;
    if (total.n < static_cast<std::size_t>(cfg.min_correspondences)) break;
    // Solve in the eigenbasis; only numerically null directions are dropped (a degenerate
    // direction keeps its small information, and the window's motion prior outweighs it).
    Eigen::SelfAdjointEigenSolver<Mat6> es;
    Mat6 S;
    scaled_eigen(es, S);
    const Vec6 g = S * total.b / static_cast<double>(total.n);
    Vec6 y = Vec6::Zero();
    for (int j = 0; j < 6; ++j) {
      const double ev = es.eigenvalues()[j];
      if (ev > 1e-9 * es.eigenvalues()[5] && ev > 1e-12) y[j] = -es.eigenvectors().col(j).dot(g) / ev;
    }
    const Vec6 delta = S * (es.eigenvectors() * y);  // [drho; dtheta]
    T = SE3(SO3::exp(delta.tail<3>()) * T.so3(), T.translation() + delta.head<3>());
    if (delta.norm() < cfg.convergence) {
      result.converged = true;
      break;
    }
  }

  result.T_world_lidar = T;
  result.num_correspondences = total.n;
  if (total.n > 0) {
    result.rms = std::sqrt(total.sq / static_cast<double>(total.n));
    Eigen::SelfAdjointEigenSolver<Mat6> es;
    Mat6 S;
    scaled_eigen(es, S);
    result.eigenvalues = es.eigenvalues();
    for (int j = 0; j < 6; ++j) result.degenerate_directions += es.eigenvalues()[j] <= cfg.degeneracy_threshold;
    // From the world-aligned perturbation [drho; dtheta] to the right tangent of T:
    // drho = R rho_r, dtheta = R theta_r, so Omega = B^T H B / sigma^2 with B = diag(R, R).
    Mat6 B = Mat6::Zero();
    B.topLeftCorner<3, 3>() = T.rotation();
    B.bottomRightCorner<3, 3>() = T.rotation();
    result.information = B.transpose() * total.H * B / (cfg.point_sigma * cfg.point_sigma);
  }
  if (total.n < static_cast<std::size_t>(cfg.min_correspondences)) result.converged = false;
  if (keep_correspondences) {
    const Mat3 R = T.rotation();
    const Vec3 t = T.translation();
    for (std::size_t i = 0; i < n; ++i) {
      const Plane& pl = m.planes[i];
      if (!pl.valid) continue;
      const double r = pl.n.dot(R * points[i] + t) + pl.d;
      if (std::abs(r) > cfg.max_residual) continue;
      const double den = c2 + r * r;
      result.correspondences.push_back({points[i], pl.n, pl.d, pl.weight * c2 * c2 / (den * den)});
    }
  }
  return result;
}

}  // namespace liotrack
