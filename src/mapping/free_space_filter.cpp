#include "liotrack/mapping/free_space_filter.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tsl/robin_map.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "liotrack/cloud/voxel_key.hpp"

namespace liotrack {

void FreeSpaceConfig::validate() const {
  require(keyframe_step >= 1, "keyframe_step", "must be >= 1");
  image.validate();
  require(window >= 0 && window <= 10, "window", "must be in [0, 10] pixels");
  require(std::isfinite(margin) && margin >= 0.0, "margin", "must be >= 0 m");
  require(std::isfinite(range_margin) && range_margin >= 0.0 && range_margin < 1.0, "range_margin",
          "must be in [0, 1)");
  require(min_free >= 1, "min_free", "must be >= 1");
  require(std::isfinite(min_free_ratio) && min_free_ratio >= 0.0 && min_free_ratio <= 1.0, "min_free_ratio",
          "must be in [0, 1]");
  require(std::isfinite(ground_clearance) && ground_clearance >= 0.0, "ground_clearance", "must be >= 0 m");
  require(std::isfinite(ground_cell) && ground_cell > 0.0, "ground_cell", "must be > 0 m");
  require(std::isfinite(ground_percentile) && ground_percentile >= 0.0 && ground_percentile <= 1.0,
          "ground_percentile", "must be in [0, 1]");
  require(std::isfinite(max_time_offset) && max_time_offset > 0.0, "max_time_offset", "must be > 0 s");
}

namespace {

FreeSpaceVotes votes_with(const Vec3& p, std::span<const RangeView> views, std::span<const SE3> T_sensor_world,
                          const FreeSpaceConfig& c) {
  FreeSpaceVotes v;
  for (std::size_t j = 0; j < views.size(); ++j) {
    const Vec3 q = T_sensor_world[j] * p;
    const double r = q.norm();
    const double m = c.margin + c.range_margin * r;
    if (r - m > views[j].image.max_range()) continue;  // every return nearer: occluded or nothing
    const double R = views[j].image.min_range(q, c.window);
    if (!std::isfinite(R)) continue;
    if (R > r + m) {
      ++v.free;
    } else if (R >= r - m) {
      ++v.occupied;
    }
  }
  return v;
}

std::vector<SE3> inverses(std::span<const RangeView> views) {
  std::vector<SE3> out;
  out.reserve(views.size());
  for (const RangeView& v : views) out.push_back(v.T_world_sensor.inverse());
  return out;
}

}  // namespace

FreeSpaceVotes free_space_votes(const Vec3& p_world, std::span<const RangeView> views, const FreeSpaceConfig& config) {
  config.validate();
  const std::vector<SE3> T = inverses(views);
  return votes_with(p_world, views, T, config);
}

struct GroundHeightGrid::Impl {
  double inv_cell = 1.0;
  double percentile = 0.05;
  struct Cell {
    std::vector<float> z;
    double ground = 0.0;  // the percentile of z
  };
  tsl::robin_map<CellKey, Cell, CellKeyHash> cells;
};

GroundHeightGrid::GroundHeightGrid(double cell, double percentile) : impl_(std::make_unique<Impl>()) {
  if (!(std::isfinite(cell) && cell > 0.0)) throw std::invalid_argument("GroundHeightGrid: cell must be > 0 m");
  if (!(percentile >= 0.0 && percentile <= 1.0)) {
    throw std::invalid_argument("GroundHeightGrid: percentile must be in [0, 1]");
  }
  impl_->inv_cell = 1.0 / cell;
  impl_->percentile = percentile;
}

GroundHeightGrid::GroundHeightGrid(std::span<const Vec3> points, double cell, double percentile)
    : GroundHeightGrid(cell, percentile) {
  add(points);
}

GroundHeightGrid::~GroundHeightGrid() = default;
GroundHeightGrid::GroundHeightGrid(GroundHeightGrid&&) noexcept = default;
GroundHeightGrid& GroundHeightGrid::operator=(GroundHeightGrid&&) noexcept = default;

void GroundHeightGrid::add(std::span<const Vec3> points) {
  std::vector<CellKey> touched;
  for (const Vec3& p : points) {
    CellKey k;
    if (!p.allFinite() || !try_cell_key(p.x(), p.y(), impl_->inv_cell, k)) continue;
    auto it = impl_->cells.find(k);
    if (it == impl_->cells.end()) it = impl_->cells.emplace(k, Impl::Cell{}).first;
    if (touched.empty() || !(touched.back() == k)) touched.push_back(k);
    it.value().z.push_back(static_cast<float>(p.z()));
  }
  std::sort(touched.begin(), touched.end());
  touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
  for (const CellKey& k : touched) {
    Impl::Cell& c = impl_->cells.find(k).value();
    const auto n = static_cast<std::size_t>(impl_->percentile * static_cast<double>(c.z.size() - 1) + 0.5);
    std::nth_element(c.z.begin(), c.z.begin() + static_cast<std::ptrdiff_t>(n), c.z.end());
    c.ground = c.z[n];
  }
}

double GroundHeightGrid::height(const Vec3& p) const {
  CellKey k;
  double g = std::numeric_limits<double>::infinity();
  if (!p.allFinite() || !try_cell_key(p.x(), p.y(), impl_->inv_cell, k)) return g;
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      const auto it = impl_->cells.find(CellKey{k.x + dx, k.y + dy});
      if (it != impl_->cells.end()) g = std::min(g, it->second.ground);
    }
  }
  return g;
}

std::vector<std::uint8_t> free_space_removal(std::span<const Vec3> points, std::span<const double> times,
                                             std::span<const RangeView> views, const GroundHeightGrid& ground,
                                             const FreeSpaceConfig& config, std::span<const std::uint8_t> skip) {
  config.validate();
  if (times.size() != points.size()) {
    throw std::invalid_argument("free_space_removal: " + std::to_string(points.size()) + " points but " +
                                std::to_string(times.size()) + " times");
  }
  if (!skip.empty() && skip.size() != points.size()) {
    throw std::invalid_argument("free_space_removal: " + std::to_string(skip.size()) + " skip flags for " +
                                std::to_string(points.size()) + " points");
  }
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (!std::isfinite(times[i])) {
      throw std::invalid_argument("free_space_removal: the time of point " + std::to_string(i) + " is not finite");
    }
  }
  for (std::size_t j = 1; j < views.size(); ++j) {
    if (!(views[j].stamp >= views[j - 1].stamp)) {
      throw std::invalid_argument("free_space_removal: view " + std::to_string(j) + " is out of stamp order");
    }
  }
  std::vector<std::uint8_t> removed(points.size(), 0);
  if (views.empty() || points.empty()) return removed;
  const std::vector<SE3> T = inverses(views);
  const auto by_stamp = [](const RangeView& v, double t) { return v.stamp < t; };
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 1024), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      if (!skip.empty() && skip[i]) continue;
      const Vec3& p = points[i];
      if (!p.allFinite() || !(p.z() - ground.height(p) >= config.ground_clearance)) continue;
      const auto lo = std::lower_bound(views.begin(), views.end(), times[i] - config.max_time_offset, by_stamp);
      const auto hi = std::upper_bound(lo, views.end(), times[i] + config.max_time_offset,
                                       [](double t, const RangeView& v) { return t < v.stamp; });
      const auto first = static_cast<std::size_t>(lo - views.begin());
      const auto n = static_cast<std::size_t>(hi - lo);
      const FreeSpaceVotes v = votes_with(p, views.subspan(first, n), std::span<const SE3>(T).subspan(first, n), config);
      if (v.free >= config.min_free &&
          static_cast<double>(v.free) >= config.min_free_ratio * static_cast<double>(v.free + v.occupied)) {
        removed[i] = 1;
      }
    }
  });
  return removed;
}

std::vector<std::uint8_t> free_space_removal(std::span<const Vec3> points, std::span<const double> times,
                                             std::span<const RangeView> views, const FreeSpaceConfig& config,
                                             std::span<const std::uint8_t> skip) {
  config.validate();
  const GroundHeightGrid ground(points, config.ground_cell, config.ground_percentile);
  return free_space_removal(points, times, views, ground, config, skip);
}

}  // namespace liotrack
