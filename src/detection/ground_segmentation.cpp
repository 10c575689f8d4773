#include "liotrack/detection/ground_segmentation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace liotrack {

namespace {

constexpr std::uint32_t kNoPatch = std::numeric_limits<std::uint32_t>::max();
constexpr double kTwoPi = 2.0 * std::numbers::pi;

bool whole_in(const std::vector<double>& v, double lo, double hi) {
  return std::all_of(v.begin(), v.end(), [&](double x) { return std::isfinite(x) && x == std::round(x) && x >= lo && x <= hi; });
}

// Azimuth atan2(y, x) in [0, 2 pi), by a polynomial atan on [0, 1] (|error| < 1e-5 rad):
// a sector lookup per point does not need libm's full precision, and atan2 is the largest
// cost of binning a sweep.
double fast_azimuth(double y, double x) {
  const double ax = std::abs(x);
  const double ay = std::abs(y);
  const double mx = std::max(ax, ay);
  if (mx == 0.0) return 0.0;
  const double a = std::min(ax, ay) / mx;
  const double s = a * a;
  double r = ((-0.0464964749 * s + 0.15931422) * s - 0.327622764) * s * a + a;
  if (ay > ax) r = 0.5 * std::numbers::pi - r;
  if (x < 0.0) r = std::numbers::pi - r;
  if (y < 0.0) r = -r;
  if (r < 0.0) r += kTwoPi;
  return r >= kTwoPi ? 0.0 : r;
}

// Running sums of a point set, for a PCA plane.
struct PlaneSums {
  Vec3 sum = Vec3::Zero();
  Mat3 outer = Mat3::Zero();
  std::size_t count = 0;
  void add(const Vec3& p) {
    sum += p;
    outer.noalias() += p * p.transpose();
    ++count;
  }
  [[nodiscard]] Vec3 mean() const { return sum / static_cast<double>(count); }
};

// Plane through the mean along the eigenvector of the smallest eigenvalue of the covariance,
// normal pointing up (Patchwork's region-wise ground plane fitting, Sec. III-C).
PatchPlane fit_plane(const PlaneSums& s, double* spread) {
  const Vec3 m = s.mean();
  const Mat3 cov = s.outer / static_cast<double>(s.count) - m * m.transpose();
  Eigen::SelfAdjointEigenSolver<Mat3> eig;
  eig.computeDirect(cov);
  Vec3 n = eig.eigenvectors().col(0).normalized();
  *spread = std::sqrt(std::max(0.0, eig.eigenvalues()(1)));
  if (n.z() < 0.0) n = -n;
  PatchPlane plane;
  plane.normal = n;
  plane.offset = -n.dot(m);
  return plane;
}

}  // namespace

void GroundSegmentationConfig::validate() const {
  require(std::isfinite(sensor_height) && sensor_height > 0.0, "sensor_height", "must be finite and > 0");
  require(zone_edges.size() >= 2, "zone_edges", "needs at least two edges (one zone)");
  require(std::isfinite(zone_edges.front()) && zone_edges.front() >= 0.0, "zone_edges", "must start at a finite radius >= 0");
  for (std::size_t i = 1; i < zone_edges.size(); ++i) {
    require(std::isfinite(zone_edges[i]) && zone_edges[i] > zone_edges[i - 1], "zone_edges", "must be finite and increasing");
  }
  require(zone_rings.size() + 1 == zone_edges.size(), "zone_rings", "needs one entry per zone");
  require(whole_in(zone_rings, 1.0, 1000.0), "zone_rings", "must be whole numbers in [1, 1000]");
  require(zone_sectors.size() + 1 == zone_edges.size(), "zone_sectors", "needs one entry per zone");
  require(whole_in(zone_sectors, 1.0, 4096.0), "zone_sectors", "must be whole numbers in [1, 4096]");
  require(lowest_points >= 1, "lowest_points", "must be >= 1");
  require(std::isfinite(seed_margin) && seed_margin >= 0.0, "seed_margin", "must be finite and >= 0");
  require(std::isfinite(distance_threshold) && distance_threshold > 0.0, "distance_threshold", "must be finite and > 0");
  require(std::isfinite(seed_cell) && seed_cell >= 0.0, "seed_cell", "must be finite and >= 0");
  require(iterations >= 1, "iterations", "must be >= 1");
  require(min_patch_points >= 3, "min_patch_points", "must be >= 3 (a plane needs three points)");
  require(std::isfinite(min_spread) && min_spread >= 0.0, "min_spread", "must be finite and >= 0");
  require(std::isfinite(max_tilt) && max_tilt > 0.0 && max_tilt < 90.0, "max_tilt", "must be in (0, 90) deg");
  require(std::isfinite(max_step) && max_step >= 0.0, "max_step", "must be finite and >= 0");
  require(std::isfinite(max_slope) && max_slope >= 0.0, "max_slope", "must be finite and >= 0");
}

GroundSegmenter::GroundSegmenter(const GroundSegmentationConfig& config) : config_(config) {
  config_.validate();
  for (std::size_t z = 0; z + 1 < config_.zone_edges.size(); ++z) {
    Zone zone;
    zone.r0 = config_.zone_edges[z];
    zone.rings = static_cast<int>(config_.zone_rings[z]);
    zone.sectors = static_cast<int>(config_.zone_sectors[z]);
    zone.inv_ring_width = zone.rings / (config_.zone_edges[z + 1] - zone.r0);
    zone.first_patch = num_patches_;
    num_patches_ += static_cast<std::size_t>(zone.rings) * static_cast<std::size_t>(zone.sectors);
    zones_.push_back(zone);
  }
}

std::optional<std::size_t> GroundSegmenter::locate(double x, double y, double r2) const {
  const double r_min = config_.zone_edges.front();
  const double r_max = config_.zone_edges.back();
  if (!(r2 >= r_min * r_min && r2 < r_max * r_max)) return std::nullopt;
  const double r = std::sqrt(r2);
  std::size_t z = 0;
  while (z + 1 < zones_.size() && r >= config_.zone_edges[z + 1]) ++z;
  const Zone& zone = zones_[z];
  const int ring = std::min(static_cast<int>((r - zone.r0) * zone.inv_ring_width), zone.rings - 1);
  const int sector = std::min(static_cast<int>(fast_azimuth(y, x) * (zone.sectors / kTwoPi)), zone.sectors - 1);
  return zone.first_patch + static_cast<std::size_t>(ring) * static_cast<std::size_t>(zone.sectors) +
         static_cast<std::size_t>(sector);
}

void GroundSegmenter::cell_lows(std::span<const Vec3> pts, const PatchPlane& ref, double band) {
  lows_.clear();
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity());
  Vec2 hi = -lo;
  for (const Vec3& p : pts) {
    if (ref.height(p) <= -band) continue;
    lo = lo.cwiseMin(p.head<2>());
    hi = hi.cwiseMax(p.head<2>());
  }
  if (!(lo.x() <= hi.x())) return;
  if (config_.seed_cell <= 0.0) {
    for (const Vec3& p : pts) {
      if (ref.height(p) > -band) lows_.push_back(p);
    }
    return;
  }
  // A patch spans at most a few hundred cells; coarsen the cells if it is unusually large.
  double cell = config_.seed_cell;
  while (((hi.x() - lo.x()) / cell + 1.0) * ((hi.y() - lo.y()) / cell + 1.0) > 16384.0) cell *= 2.0;
  const auto nx = static_cast<std::size_t>((hi.x() - lo.x()) / cell) + 1;
  const auto ny = static_cast<std::size_t>((hi.y() - lo.y()) / cell) + 1;
  cell_best_.assign(nx * ny, kNoPatch);
  for (std::size_t j = 0; j < pts.size(); ++j) {
    const Vec3& p = pts[j];
    if (ref.height(p) <= -band) continue;
    const std::size_t c = static_cast<std::size_t>((p.x() - lo.x()) / cell) * ny + static_cast<std::size_t>((p.y() - lo.y()) / cell);
    if (cell_best_[c] == kNoPatch || p.z() < pts[cell_best_[c]].z()) cell_best_[c] = static_cast<std::uint32_t>(j);
  }
  for (const std::uint32_t j : cell_best_) {
    if (j != kNoPatch) lows_.push_back(pts[j]);
  }
}

std::optional<std::size_t> GroundSegmenter::patch_index(double x, double y) const {
  if (!std::isfinite(x) || !std::isfinite(y)) return std::nullopt;
  return locate(x, y, x * x + y * y);
}

GroundSegmentation GroundSegmenter::segment(std::span<const Vec3> points) {
  const std::size_t n = points.size();
  if (n >= kNoPatch) throw std::invalid_argument("GroundSegmenter::segment: too many points");
  GroundSegmentation out;
  out.ground.assign(n, 0);
  out.height.assign(n, std::numeric_limits<float>::quiet_NaN());
  out.patches.assign(num_patches_, PatchPlane{});

  // Bin the points by patch (counting sort, points copied in patch order for locality).
  patch_of_.assign(n, kNoPatch);
  start_.assign(num_patches_ + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = points[i];
    if (!p.allFinite()) continue;
    const auto patch = locate(p.x(), p.y(), p.x() * p.x() + p.y() * p.y());
    if (!patch) continue;
    patch_of_[i] = static_cast<std::uint32_t>(*patch);
    ++start_[*patch + 1];
  }
  for (std::size_t c = 0; c < num_patches_; ++c) start_[c + 1] += start_[c];
  order_.resize(start_.back());
  sorted_.resize(start_.back());
  {
    std::vector<std::uint32_t> cursor(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) {
      if (patch_of_[i] == kNoPatch) continue;
      const std::uint32_t slot = cursor[patch_of_[i]]++;
      order_[slot] = static_cast<std::uint32_t>(i);
      sorted_[slot] = points[i];
    }
  }

  PatchPlane expected;  // z = -sensor_height
  expected.offset = config_.sensor_height;
  const double cos_tilt = std::cos(config_.max_tilt * std::numbers::pi / 180.0);
  const double thr = config_.distance_threshold;

  for (std::size_t z = 0; z < zones_.size(); ++z) {
    const Zone& zone = zones_[z];
    const double ring_width = 1.0 / zone.inv_ring_width;
    for (int ring = 0; ring < zone.rings; ++ring) {
      const double r_mid = zone.r0 + (ring + 0.5) * ring_width;
      for (int sector = 0; sector < zone.sectors; ++sector) {
        const std::size_t id = zone.first_patch + static_cast<std::size_t>(ring * zone.sectors + sector);
        // Reference: the patch one ring inward at the same azimuth, or the expected ground.
        const PatchPlane* ref = &expected;
        double dr = r_mid;
        if (ring > 0) {
          ref = &out.patches[id - static_cast<std::size_t>(zone.sectors)];
          dr = ring_width;
        } else if (z > 0) {
          const Zone& inner = zones_[z - 1];
          const int s = std::min(static_cast<int>((sector + 0.5) * inner.sectors / zone.sectors), inner.sectors - 1);
          ref = &out.patches[inner.first_patch + static_cast<std::size_t>((inner.rings - 1) * inner.sectors + s)];
          const double inner_mid = config_.zone_edges[z] - 0.5 / inner.inv_ring_width;
          dr = r_mid - inner_mid;
        }

        const std::span<const Vec3> pts(sorted_.data() + start_[id], sorted_.data() + start_[id + 1]);
        PatchPlane plane = *ref;
        plane.status = PatchStatus::Sparse;
        plane.num_points = static_cast<std::uint32_t>(pts.size());
        if (pts.size() >= static_cast<std::size_t>(config_.min_patch_points)) {
          // The plane is fitted to the lowest point of each seed_cell x seed_cell cell (a
          // departure from Patchwork, which fits all points: the foot of a wall or the underside
          // of a car is never the lowest return of a cell that also sees the ground, so it no
          // longer lifts the plane), among the points not far below the reference: returns far
          // below the ground are reflections (multipath off shiny cars, Patchwork++'s "reflected
          // noise") and would pull the seeds under the ground.
          const double band = config_.max_step + config_.max_slope * dr;
          cell_lows(pts, *ref, band);
          // Lowest-point representative and seeds (Patchwork Sec. III-C).
          z_buffer_.clear();
          for (const Vec3& p : lows_) z_buffer_.push_back(p.z());
          const std::size_t k = std::min(z_buffer_.size(), static_cast<std::size_t>(config_.lowest_points));
          double lpr = 0.0;
          if (k > 0) {
            std::nth_element(z_buffer_.begin(), z_buffer_.begin() + static_cast<std::ptrdiff_t>(k - 1), z_buffer_.end());
            for (std::size_t j = 0; j < k; ++j) lpr += z_buffer_[j];
            lpr /= static_cast<double>(k);
          }
          PlaneSums sums;
          for (const Vec3& p : lows_) {
            if (p.z() < lpr + config_.seed_margin) sums.add(p);
          }
          if (k > 0 && sums.count >= 3) {
            PatchPlane fit;
            double spread = 0.0;
            for (int it = 0; it < config_.iterations; ++it) {
              fit = fit_plane(sums, &spread);
              PlaneSums next;
              for (const Vec3& p : lows_) {
                if (std::abs(fit.normal.dot(p) + fit.offset) < thr) next.add(p);
              }
              if (next.count < 3) break;
              sums = next;
            }
            fit.num_points = plane.num_points;
            // Ground likelihood: a plane at all (points on a line, such as one scan arc or the
            // foot of a wall, leave its tilt about the line free), uprightness, continuity.
            if (spread < config_.min_spread) {
              plane.status = PatchStatus::Sparse;
            } else if (fit.normal.z() < cos_tilt) {
              plane.status = PatchStatus::Tilted;
            } else if (std::abs(ref->height(sums.mean())) > band) {
              plane.status = PatchStatus::Stepped;
            } else {
              plane = fit;
              plane.status = PatchStatus::Fitted;
            }
          }
        }
        if (plane.status == PatchStatus::Fitted) {
          ++out.num_fitted;
        } else if (plane.status != PatchStatus::Sparse) {
          ++out.num_rejected;
        }
        out.patches[id] = plane;
        for (std::size_t j = 0; j < pts.size(); ++j) {
          const double h = plane.height(pts[j]);
          const std::uint32_t i = order_[start_[id] + j];
          out.height[i] = static_cast<float>(h);
          if (h < thr) {
            out.ground[i] = 1;
            ++out.num_ground;
          }
        }
      }
    }
  }
  return out;
}

}  // namespace liotrack
