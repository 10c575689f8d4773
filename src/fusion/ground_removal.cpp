#include "liotrack/fusion/ground_removal.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <numbers>

namespace liotrack {

namespace {

// Least-squares plane through `pts` by PCA: the normal is the eigenvector of the smallest
// eigenvalue of the scatter matrix, oriented along `up`.
GroundPlane fit_plane(const std::vector<Vec3>& pts, const Vec3& up) {
  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Mat3 C = Mat3::Zero();
  for (const Vec3& p : pts) {
    const Vec3 d = p - mean;
    C += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> es(C);
  Vec3 n = es.eigenvectors().col(0);
  if (n.dot(up) < 0.0) n = -n;
  GroundPlane g;
  g.normal = n;
  g.offset = -n.dot(mean);
  g.fitted = true;
  return g;
}

std::vector<Vec3> within(std::span<const Vec3> points, const GroundPlane& g, double half_width) {
  std::vector<Vec3> out;
  for (const Vec3& p : points) {
    if (std::abs(g.height(p)) <= half_width) out.push_back(p);
  }
  return out;
}

}  // namespace

void GroundRemovalConfig::validate() const {
  require(std::isfinite(sensor_height), "sensor_height", "must be finite");
  require(std::isfinite(margin) && margin >= 0.0, "margin", "must be finite and >= 0");
  require(std::isfinite(max_height), "max_height", "must be finite");
  require(max_height <= 0.0 || max_height > margin, "max_height", "must be <= 0 (off) or > margin");
  require(std::isfinite(band) && band > 0.0, "band", "must be finite and > 0");
  require(min_plane_points >= 3, "min_plane_points", "must be >= 3");
  require(std::isfinite(max_tilt) && max_tilt > 0.0 && max_tilt < 90.0, "max_tilt", "must be in (0, 90) deg");
}

GroundPlane estimate_ground(std::span<const Vec3> points, const Vec3& sensor_position, const Vec3& up,
                            const GroundRemovalConfig& config) {
  GroundPlane expected;
  expected.normal = up.normalized();
  expected.offset = -expected.normal.dot(sensor_position) + config.sensor_height;
  if (config.method != GroundMethod::PlaneFit) return expected;
  const double min_cos = std::cos(config.max_tilt * std::numbers::pi / 180.0);
  std::vector<Vec3> cand = within(points, expected, config.band);
  if (cand.size() < static_cast<std::size_t>(config.min_plane_points)) return expected;
  GroundPlane g = fit_plane(cand, expected.normal);
  if (g.normal.dot(expected.normal) < min_cos) return expected;
  // One trimmed refit: the candidates of the first plane within half the band.
  cand = within(points, g, 0.5 * config.band);
  if (cand.size() < static_cast<std::size_t>(config.min_plane_points)) return expected;
  g = fit_plane(cand, expected.normal);
  if (g.normal.dot(expected.normal) < min_cos) return expected;
  return g;
}

std::vector<std::uint32_t> remove_ground(std::span<const Vec3> points, const GroundPlane& ground,
                                         const GroundRemovalConfig& config) {
  std::vector<std::uint32_t> keep;
  keep.reserve(points.size());
  const bool none = config.method == GroundMethod::None;
  const bool cap = config.max_height > 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!none) {
      const double h = ground.height(points[i]);
      if (!(h > config.margin)) continue;
      if (cap && h > config.max_height) continue;
    }
    keep.push_back(static_cast<std::uint32_t>(i));
  }
  return keep;
}

}  // namespace liotrack
