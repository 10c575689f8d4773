#include "liotrack/cloud/voxel_downsample.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include <tsl/robin_map.h>

#include "liotrack/cloud/voxel_key.hpp"

namespace liotrack {

namespace {

using VoxelIds = tsl::robin_map<VoxelKey, std::uint32_t, VoxelKeyHash>;

void check_voxel_size(double voxel_size) {
  if (!(std::isfinite(voxel_size) && voxel_size > 0.0)) {
    throw std::invalid_argument("voxel_downsample: voxel_size must be finite and > 0, got " +
                                std::to_string(voxel_size));
  }
}

// Voxel ids in first-occupied order. LiDAR points arrive in scan order, so consecutive points
// often share a voxel: the last key is cached, which saves about 15 % of the look-ups' time on
// a KITTI sweep. The table starts sized for ~4 points per voxel (measured: fewer rehashes at
// small voxels, a table that still fits the cache at large ones).
class VoxelTable {
 public:
  explicit VoxelTable(std::size_t num_points) { ids_.reserve(num_points / 4 + 16); }

  /// The voxel's id (0, 1, 2, ... in order of first occupation); `inserted` tells a new voxel.
  std::uint32_t find_or_insert(const VoxelKey& key, bool& inserted) {
    if (has_last_ && key == last_key_) {
      inserted = false;
      return last_id_;
    }
    const auto [it, is_new] = ids_.try_emplace(key, static_cast<std::uint32_t>(ids_.size()));
    inserted = is_new;
    has_last_ = true;
    last_key_ = key;
    last_id_ = it->second;
    return last_id_;
  }

 private:
  VoxelIds ids_;
  bool has_last_ = false;
  VoxelKey last_key_;
  std::uint32_t last_id_ = 0;
};

// KISS-ICP's VoxelDownsample: the first point that falls into each voxel.
std::vector<std::size_t> select_first(std::span<const Vec3> points, double inv) {
  VoxelTable table(points.size());
  std::vector<std::size_t> out;
  out.reserve(points.size() / 4 + 16);
  VoxelKey key;
  bool inserted = false;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!try_voxel_key(points[i], inv, key)) continue;
    table.find_or_insert(key, inserted);
    if (inserted) out.push_back(i);
  }
  return out;
}

// The point nearest the centre of its voxel; strict < keeps the earlier point on ties.
std::vector<std::size_t> select_nearest_center(std::span<const Vec3> points, double voxel_size) {
  const double inv = 1.0 / voxel_size;
  VoxelTable table(points.size());
  std::vector<std::size_t> out;
  std::vector<double> best_d2;
  VoxelKey key;
  bool inserted = false;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!try_voxel_key(points[i], inv, key)) continue;
    const double d2 = (points[i] - voxel_center(key, voxel_size)).squaredNorm();
    const std::uint32_t v = table.find_or_insert(key, inserted);
    if (inserted) {
      out.push_back(i);
      best_d2.push_back(d2);
    } else if (d2 < best_d2[v]) {
      out[v] = i;
      best_d2[v] = d2;
    }
  }
  return out;
}

struct CentroidResult {
  std::vector<std::size_t> nearest;  // per voxel: the point nearest the mean
  std::vector<Vec3> mean;            // per voxel
  std::vector<std::uint32_t> voxel_of;  // per point, kNoVoxel when skipped
};

constexpr std::uint32_t kNoVoxel = std::numeric_limits<std::uint32_t>::max();

CentroidResult select_centroid(std::span<const Vec3> points, double inv) {
  VoxelTable table(points.size());
  CentroidResult r;
  r.voxel_of.assign(points.size(), kNoVoxel);
  std::vector<std::uint32_t> count;
  VoxelKey key;
  bool inserted = false;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!try_voxel_key(points[i], inv, key)) continue;
    const std::uint32_t v = table.find_or_insert(key, inserted);
    if (inserted) {
      r.mean.push_back(Vec3::Zero());
      count.push_back(0);
    }
    r.mean[v] += points[i];
    ++count[v];
    r.voxel_of[i] = v;
  }
  for (std::size_t v = 0; v < r.mean.size(); ++v) r.mean[v] /= static_cast<double>(count[v]);
  r.nearest.assign(r.mean.size(), 0);
  std::vector<double> best_d2(r.mean.size(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::uint32_t v = r.voxel_of[i];
    if (v == kNoVoxel) continue;
    const double d2 = (points[i] - r.mean[v]).squaredNorm();
    if (d2 < best_d2[v]) {
      best_d2[v] = d2;
      r.nearest[v] = i;
    }
  }
  return r;
}

}  // namespace

std::vector<std::size_t> voxel_downsample_indices(std::span<const Vec3> points, double voxel_size,
                                                  VoxelSelect select) {
  check_voxel_size(voxel_size);
  if (points.size() >= kNoVoxel) throw std::invalid_argument("voxel_downsample: too many points");
  switch (select) {
    case VoxelSelect::First:
      return select_first(points, 1.0 / voxel_size);
    case VoxelSelect::NearestCenter:
      return select_nearest_center(points, voxel_size);
    case VoxelSelect::Centroid:
      return select_centroid(points, 1.0 / voxel_size).nearest;
  }
  throw std::invalid_argument("voxel_downsample: unknown VoxelSelect");
}

PointCloud voxel_downsample(const PointCloud& cloud, double voxel_size, VoxelSelect select) {
  check_voxel_size(voxel_size);
  cloud.check_consistent();
  if (select != VoxelSelect::Centroid) {
    return cloud.select(voxel_downsample_indices(cloud.points, voxel_size, select));
  }
  if (cloud.size() >= kNoVoxel) throw std::invalid_argument("voxel_downsample: too many points");
  CentroidResult r = select_centroid(cloud.points, 1.0 / voxel_size);
  PointCloud out = cloud.select(r.nearest);
  out.points = std::move(r.mean);
  if (cloud.has_intensity()) {
    std::vector<double> sum(out.size(), 0.0);
    std::vector<std::uint32_t> count(out.size(), 0);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const std::uint32_t v = r.voxel_of[i];
      if (v == kNoVoxel) continue;
      sum[v] += cloud.intensity[i];
      ++count[v];
    }
    for (std::size_t v = 0; v < out.size(); ++v) {
      out.intensity[v] = static_cast<float>(sum[v] / count[v]);
    }
  }
  return out;
}

std::vector<Vec3> voxel_downsample(std::span<const Vec3> points, double voxel_size,
                                   VoxelSelect select) {
  if (select == VoxelSelect::Centroid) {
    check_voxel_size(voxel_size);
    if (points.size() >= kNoVoxel) throw std::invalid_argument("voxel_downsample: too many points");
    return select_centroid(points, 1.0 / voxel_size).mean;
  }
  const std::vector<std::size_t> idx = voxel_downsample_indices(points, voxel_size, select);
  std::vector<Vec3> out;
  out.reserve(idx.size());
  for (std::size_t i : idx) out.push_back(points[i]);
  return out;
}

}  // namespace liotrack
