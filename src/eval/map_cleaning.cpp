#include "liotrack/eval/map_cleaning.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "liotrack/cloud/voxel_key.hpp"

namespace liotrack {
namespace {

void finish(MapCleaningResult& r) {
  if (r.static_total > 0) {
    r.preservation_rate = static_cast<double>(r.static_kept) / static_cast<double>(r.static_total);
  }
  if (r.dynamic_total > 0) {
    r.rejection_rate = static_cast<double>(r.dynamic_removed) / static_cast<double>(r.dynamic_total);
  }
}

void check_labels(std::span<const std::int32_t> labels, std::size_t n_kept) {
  if (labels.size() != n_kept) {
    throw std::invalid_argument("map cleaning: " + std::to_string(labels.size()) + " labels but " +
                                std::to_string(n_kept) + " keep flags");
  }
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] < kUnlabelled) {
      throw std::invalid_argument("map cleaning: label of point " + std::to_string(i) + " is " +
                                  std::to_string(labels[i]) + " (kUnlabelled -1 is the only negative label)");
    }
  }
}

}  // namespace

MapCleaningResult evaluate_map_cleaning(std::span<const std::int32_t> labels,
                                        const std::vector<bool>& kept) {
  check_labels(labels, kept.size());
  MapCleaningResult r;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] == kUnlabelled) continue;
    if (labels[i] == kStaticLabel) {
      ++r.static_total;
      if (kept[i]) ++r.static_kept;
    } else {
      ++r.dynamic_total;
      if (!kept[i]) ++r.dynamic_removed;
    }
  }
  finish(r);
  return r;
}

MapCleaningResult evaluate_map_cleaning_voxels(const PointCloud& cloud, const std::vector<bool>& kept,
                                               double voxel_size, const WarningSink& warnings) {
  if (!(std::isfinite(voxel_size) && voxel_size > 0.0)) {
    throw std::invalid_argument("map cleaning: voxel_size must be finite and > 0");
  }
  if (!cloud.has_label()) throw std::invalid_argument("map cleaning: the cloud has no label field");
  if (cloud.label.size() != cloud.size()) {
    throw std::invalid_argument("map cleaning: label length differs from the number of points");
  }
  check_labels(cloud.label, kept.size());
  // Per voxel: bit 0 has static, bit 1 static kept, bit 2 has dynamic, bit 3 dynamic kept.
  std::unordered_map<VoxelKey, std::uint8_t, VoxelKeyHash> voxels;
  MapCleaningResult r;
  const double inv = 1.0 / voxel_size;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (cloud.label[i] == kUnlabelled) continue;
    VoxelKey key;
    if (!try_voxel_key(cloud.points[i], inv, key)) {
      ++r.skipped_points;
      continue;
    }
    std::uint8_t& flags = voxels[key];
    if (cloud.label[i] == kStaticLabel) {
      flags |= kept[i] ? 0b0011 : 0b0001;
    } else {
      flags |= kept[i] ? 0b1100 : 0b0100;
    }
  }
  if (r.skipped_points > 0) {
    warn(warnings, "map cleaning: skipped " + std::to_string(r.skipped_points) +
                       " points with a non-finite position");
  }
  for (const auto& [key, flags] : voxels) {
    if (flags & 0b0001) {
      ++r.static_total;
      if (flags & 0b0010) ++r.static_kept;
    }
    if (flags & 0b0100) {
      ++r.dynamic_total;
      if (!(flags & 0b1000)) ++r.dynamic_removed;
    }
  }
  finish(r);
  return r;
}

}  // namespace liotrack
