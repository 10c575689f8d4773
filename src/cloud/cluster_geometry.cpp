#include "liotrack/cloud/cluster_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

namespace liotrack {

void LShapeConfig::validate() const {
  require(std::isfinite(angle_step) && angle_step > 0.0 && angle_step <= 0.5 * std::numbers::pi, "angle_step",
          "must be in (0, pi/2] rad");
  require(std::isfinite(min_distance) && min_distance > 0.0, "min_distance", "must be finite and > 0");
}

namespace {

void check_points(std::span<const Vec2> points, const char* who) {
  if (points.empty()) throw std::invalid_argument(std::string(who) + ": no points");
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      throw std::invalid_argument(std::string(who) + ": point " + std::to_string(i) + " is not finite");
    }
  }
}

// Heading modulo pi in (-pi/2, pi/2].
double heading_mod_pi(double a) {
  double h = std::remainder(a, std::numbers::pi);  // [-pi/2, pi/2]
  if (h <= -0.5 * std::numbers::pi) h += std::numbers::pi;
  return h;
}

// The rectangle spanned by the projections of the points on the axes (cos t, sin t) and
// (-sin t, cos t), with the long side as heading.
OrientedRect rect_on_axes(std::span<const Vec2> points, double theta) {
  const Vec2 e1(std::cos(theta), std::sin(theta));
  const Vec2 e2(-e1.y(), e1.x());
  double lo1 = std::numeric_limits<double>::infinity();
  double hi1 = -lo1;
  double lo2 = lo1;
  double hi2 = -lo1;
  for (const Vec2& p : points) {
    const double c1 = p.dot(e1);
    const double c2 = p.dot(e2);
    lo1 = std::min(lo1, c1);
    hi1 = std::max(hi1, c1);
    lo2 = std::min(lo2, c2);
    hi2 = std::max(hi2, c2);
  }
  OrientedRect r;
  r.center = 0.5 * (lo1 + hi1) * e1 + 0.5 * (lo2 + hi2) * e2;
  const double ext1 = hi1 - lo1;
  const double ext2 = hi2 - lo2;
  if (ext1 >= ext2) {
    r.length = ext1;
    r.width = ext2;
    r.heading = heading_mod_pi(theta);
  } else {
    r.length = ext2;
    r.width = ext1;
    r.heading = heading_mod_pi(theta + 0.5 * std::numbers::pi);
  }
  return r;
}

double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Andrew's monotone chain: hull vertices counter-clockwise, no collinear vertices; 1 or 2
// vertices for identical or collinear points.
std::vector<Vec2> convex_hull(std::span<const Vec2> points) {
  std::vector<Vec2> p(points.begin(), points.end());
  std::sort(p.begin(), p.end(), [](const Vec2& a, const Vec2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<Vec2> hull(2 * p.size());
  std::size_t k = 0;
  for (const Vec2& q : p) {  // lower hull
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], q) <= 0.0) --k;
    hull[k++] = q;
  }
  const std::size_t lower = k + 1;
  for (std::size_t i = p.size() - 1; i-- > 0;) {  // upper hull
    while (k >= lower && cross(hull[k - 2], hull[k - 1], p[i]) <= 0.0) --k;
    hull[k++] = p[i];
  }
  hull.resize(k - 1);  // the last point repeats the first
  return hull;
}

// Zhang et al. 2017, Algorithm 4 (closeness criterion): per axis, the distances to the nearer
// of the two bounding edges, chosen by the norm of the whole distance vector.
double closeness(const std::vector<double>& c1, const std::vector<double>& c2, double d0,
                 std::vector<double>& d1, std::vector<double>& d2) {
  auto edge_distances = [](const std::vector<double>& c, std::vector<double>& d) {
    const auto [lo, hi] = std::minmax_element(c.begin(), c.end());
    double to_lo = 0.0;
    double to_hi = 0.0;
    for (double v : c) {
      to_lo += (v - *lo) * (v - *lo);
      to_hi += (*hi - v) * (*hi - v);
    }
    d.resize(c.size());
    const bool use_lo = to_lo <= to_hi;
    for (std::size_t i = 0; i < c.size(); ++i) d[i] = use_lo ? c[i] - *lo : *hi - c[i];
  };
  edge_distances(c1, d1);
  edge_distances(c2, d2);
  double beta = 0.0;
  for (std::size_t i = 0; i < c1.size(); ++i) beta += 1.0 / std::max(std::min(d1[i], d2[i]), d0);
  return beta;
}

}  // namespace

std::array<Vec2, 4> OrientedRect::corners() const {
  const Vec2 e1(std::cos(heading), std::sin(heading));
  const Vec2 e2(-e1.y(), e1.x());
  const Vec2 a = 0.5 * length * e1;
  const Vec2 b = 0.5 * width * e2;
  return {center + a + b, center - a + b, center - a - b, center + a - b};
}

std::vector<Vec2> bev_points(std::span<const Vec3> points, std::span<const std::size_t> indices) {
  std::vector<Vec2> out;
  if (indices.empty()) {
    out.reserve(points.size());
    for (const Vec3& p : points) out.emplace_back(p.x(), p.y());
    return out;
  }
  out.reserve(indices.size());
  for (std::size_t i : indices) {
    if (i >= points.size()) throw std::invalid_argument("bev_points: index " + std::to_string(i) + " out of range");
    out.emplace_back(points[i].x(), points[i].y());
  }
  return out;
}

Vec2 centroid(std::span<const Vec2> points) {
  check_points(points, "centroid");
  Vec2 sum = Vec2::Zero();
  for (const Vec2& p : points) sum += p;
  return sum / static_cast<double>(points.size());
}

OrientedRect pca_rect(std::span<const Vec2> points) {
  const Vec2 mean = centroid(points);
  Mat2 cov = Mat2::Zero();
  for (const Vec2& p : points) cov += (p - mean) * (p - mean).transpose();
  cov /= static_cast<double>(points.size());
  // Seed 001, Eq. 2: psi = atan(major.y / major.x); eigenvalues come out increasing.
  const Eigen::SelfAdjointEigenSolver<Mat2> eig(cov);
  const Vec2 major = cov.isZero(0.0) ? Vec2(1.0, 0.0) : Vec2(eig.eigenvectors().col(1));
  return rect_on_axes(points, std::atan2(major.y(), major.x()));
}

OrientedRect min_area_rect(std::span<const Vec2> points) {
  check_points(points, "min_area_rect");
  const std::vector<Vec2> hull = convex_hull(points);
  if (hull.size() == 1) return rect_on_axes(points, 0.0);
  if (hull.size() == 2) {
    const Vec2 d = hull[1] - hull[0];
    return rect_on_axes(points, std::atan2(d.y(), d.x()));
  }
  OrientedRect best;
  double best_area = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Vec2 d = hull[(i + 1) % hull.size()] - hull[i];
    const OrientedRect r = rect_on_axes(hull, std::atan2(d.y(), d.x()));
    if (r.area() < best_area) {
      best_area = r.area();
      best = r;
    }
  }
  return best;
}

OrientedRect lshape_fit(std::span<const Vec2> points, const LShapeConfig& config) {
  config.validate();
  check_points(points, "lshape_fit");
  std::vector<double> c1(points.size());
  std::vector<double> c2(points.size());
  std::vector<double> d1;
  std::vector<double> d2;
  double best_theta = 0.0;
  double best_score = -1.0;
  const auto steps = static_cast<int>(std::ceil(0.5 * std::numbers::pi / config.angle_step - 1e-9));
  for (int k = 0; k < steps; ++k) {
    const double theta = k * config.angle_step;
    const double c = std::cos(theta);
    const double s = std::sin(theta);
    for (std::size_t i = 0; i < points.size(); ++i) {
      c1[i] = c * points[i].x() + s * points[i].y();
      c2[i] = -s * points[i].x() + c * points[i].y();
    }
    const double score = closeness(c1, c2, config.min_distance, d1, d2);
    if (score > best_score) {
      best_score = score;
      best_theta = theta;
    }
  }
  return rect_on_axes(points, best_theta);
}

}  // namespace liotrack
