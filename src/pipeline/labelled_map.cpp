#include "liotrack/pipeline/labelled_map.hpp"

#include <tsl/robin_map.h>

#include <cmath>
#include <stdexcept>

#include "liotrack/cloud/voxel_key.hpp"

namespace liotrack {

void LabelledMapConfig::validate() const {
  require(std::isfinite(voxel) && voxel > 0.0, "voxel", "must be > 0 m");
  require(max_points_per_voxel >= 1 && max_points_per_voxel <= 255, "max_points_per_voxel", "must be in [1, 255]");
  require(std::isfinite(max_range) && max_range > 0.0, "max_range", "must be > 0 m");
}

struct LabelledMap::Grid {
  tsl::robin_map<VoxelKey, std::uint8_t, VoxelKeyHash> count;
};

LabelledMap::~LabelledMap() = default;
LabelledMap::LabelledMap(LabelledMap&&) noexcept = default;
LabelledMap& LabelledMap::operator=(LabelledMap&&) noexcept = default;
LabelledMap::LabelledMap(const LabelledMap& other)
    : config_(other.config_),
      cloud_(other.cloud_),
      times_(other.times_),
      frames_(other.frames_),
      removed_online_(other.removed_online_),
      grid_(std::make_unique<Grid>(*other.grid_)) {}
LabelledMap& LabelledMap::operator=(const LabelledMap& other) {
  if (this != &other) *this = LabelledMap(other);
  return *this;
}

LabelledMap::LabelledMap(const LabelledMapConfig& config) : config_(config), grid_(std::make_unique<Grid>()) {
  config_.validate();
}

void LabelledMap::insert(const PointCloud& sweep, const std::vector<std::uint8_t>& removed_online,
                         const SE3& T_world_lidar, double stamp, std::size_t frame) {
  sweep.check_consistent();
  if (!removed_online.empty() && removed_online.size() != sweep.size()) {
    throw std::logic_error("LabelledMap::insert: " + std::to_string(removed_online.size()) + " flags for " +
                           std::to_string(sweep.size()) + " points");
  }
  const double inv = 1.0 / config_.voxel;
  const double r2 = config_.max_range * config_.max_range;
  std::vector<std::size_t> keep;
  std::vector<Vec3> world;
  keep.reserve(sweep.size() / 4);
  for (std::size_t i = 0; i < sweep.size(); ++i) {
    const Vec3& p = sweep.points[i];
    if (!p.allFinite() || p.squaredNorm() > r2) continue;
    const Vec3 q = T_world_lidar * p;
    VoxelKey key;
    if (!try_voxel_key(q, inv, key)) continue;
    std::uint8_t& n = grid_->count[key];
    if (n >= config_.max_points_per_voxel) continue;
    ++n;
    keep.push_back(i);
    world.push_back(q);
  }
  PointCloud part = sweep.select(keep);
  part.points = std::move(world);
  for (std::size_t j = 0; j < keep.size(); ++j) {
    // A non-finite per-point time (a bad driver field) falls back to the sweep's stamp: the
    // offline corridor filter sorts and searches these times.
    const double dt = sweep.has_time() ? static_cast<double>(sweep.time[keep[j]]) : 0.0;
    times_.push_back(std::isfinite(dt) ? stamp + dt : stamp);
    frames_.push_back(static_cast<std::uint32_t>(frame));
    removed_online_.push_back(removed_online.empty() ? 0 : removed_online[keep[j]]);
  }
  part.time.clear();
  cloud_.append(part);
}

void LabelledMap::mark_removed_online(std::size_t begin, std::span<const std::uint8_t> flags) {
  if (begin > removed_online_.size() || flags.size() > removed_online_.size() - begin) {
    throw std::out_of_range("LabelledMap::mark_removed_online: points [" + std::to_string(begin) + ", " +
                            std::to_string(begin + flags.size()) + ") of a map of " +
                            std::to_string(removed_online_.size()));
  }
  for (std::size_t i = 0; i < flags.size(); ++i) {
    if (flags[i] != 0) removed_online_[begin + i] = 1;
  }
}

void LabelledMap::release(PointCloud& cloud, std::vector<double>& times, std::vector<std::uint8_t>& removed_online) {
  cloud = std::move(cloud_);
  times = std::move(times_);
  removed_online = std::move(removed_online_);
  cloud_ = PointCloud{};
  times_.clear();
  removed_online_.clear();
  frames_.clear();
  frames_.shrink_to_fit();
  grid_ = std::make_unique<Grid>();
}

}  // namespace liotrack
