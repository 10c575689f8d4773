#include "liotrack/detection/background_memory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tsl/robin_map.h>

#include "liotrack/cloud/voxel_key.hpp"

namespace liotrack {

namespace {

constexpr std::uint32_t kNever = std::numeric_limits<std::uint32_t>::max();
// Columns are scanned for stale voxels and distance every this many sweeps (the columns seen
// in a sweep are cleaned at once).
constexpr std::uint32_t kPurgeInterval = 10;

struct Cell {
  std::int32_t z = 0;
  float z_lo = 0.0f;  // m, lowest and highest point seen in the voxel during its current life
  float z_hi = 0.0f;
  VoxelAge age;
};

struct Column {
  std::vector<Cell> cells;  // sorted by z
  std::uint32_t touched = kNever;
};

}  // namespace

struct BackgroundMemory::Impl {
  tsl::robin_map<CellKey, Column, CellKeyHash> columns;
  std::vector<CellKey> touched;
};

void BackgroundMemoryConfig::validate() const {
  require(std::isfinite(voxel_size) && voxel_size > 0.0, "voxel_size", "must be finite and > 0");
  require(min_age >= 0, "min_age", "must be >= 0");
  require(min_hits >= 1, "min_hits", "must be >= 1");
  require(forget_after >= 1, "forget_after", "must be >= 1");
  require(std::isfinite(tall_height) && tall_height > 0.0, "tall_height", "must be finite and > 0");
  require(std::isfinite(run_gap) && run_gap >= 0.0, "run_gap", "must be finite and >= 0");
  require(std::isfinite(max_distance) && max_distance > 0.0, "max_distance", "must be finite and > 0");
}

BackgroundMemory::BackgroundMemory(const BackgroundMemoryConfig& config)
    : config_(config), impl_(std::make_unique<Impl>()) {
  config_.validate();
}
BackgroundMemory::~BackgroundMemory() = default;
BackgroundMemory::BackgroundMemory(BackgroundMemory&&) noexcept = default;
BackgroundMemory& BackgroundMemory::operator=(BackgroundMemory&&) noexcept = default;

void BackgroundMemory::update(std::span<const Vec3> points_world, const Vec3& sensor_world) {
  const std::uint32_t now = sweeps_;
  const double inv = 1.0 / config_.voxel_size;
  const auto forget = static_cast<std::uint32_t>(config_.forget_after);
  auto stale = [&](const VoxelAge& a) { return now - a.last_seen > forget; };
  impl_->touched.clear();

  // Record the voxels seen now.
  for (const Vec3& p : points_world) {
    VoxelKey key;
    if (!try_voxel_key(p, inv, key)) continue;
    const CellKey ck{key.x, key.y};
    auto it = impl_->columns.find(ck);
    if (it == impl_->columns.end()) it = impl_->columns.emplace(ck, Column{}).first;
    Column& column = it.value();
    if (column.touched != now) {
      column.touched = now;
      impl_->touched.push_back(ck);
    }
    auto cell = std::lower_bound(column.cells.begin(), column.cells.end(), key.z,
                                 [](const Cell& c, std::int32_t z) { return c.z < z; });
    if (cell != column.cells.end() && cell->z == key.z) {
      VoxelAge& a = cell->age;
      const auto z = static_cast<float>(p.z());
      if (stale(a)) {  // a new life
        a = VoxelAge{now, now, 0, false, false, false};
        cell->z_lo = cell->z_hi = z;
      }
      cell->z_lo = std::min(cell->z_lo, z);
      cell->z_hi = std::max(cell->z_hi, z);
      if (a.last_seen == now && a.hits > 0) continue;
      a.last_seen = now;
      ++a.hits;
    } else {
      const auto z = static_cast<float>(p.z());
      column.cells.insert(cell, Cell{key.z, z, z, VoxelAge{now, now, 1, false, false, false}});
    }
  }

  // Refresh the flags of the columns seen: long-lived voxels, then their vertical runs.
  const auto min_age = static_cast<std::uint32_t>(config_.min_age);
  const auto min_hits = static_cast<std::uint32_t>(config_.min_hits);
  const auto gap = static_cast<std::int32_t>(std::floor(config_.run_gap * inv + 1e-9));
  for (const CellKey& ck : impl_->touched) {
    Column& column = impl_->columns.find(ck).value();
    std::erase_if(column.cells, [&](const Cell& c) { return stale(c.age); });
    for (Cell& c : column.cells) {
      c.age.long_lived = now - c.age.first_seen >= min_age && c.age.hits >= min_hits;
      c.age.tall = false;
    }
    // Runs of long-lived voxels whose successive z differ by at most gap + 1.
    std::size_t begin = 0;
    while (begin < column.cells.size()) {
      if (!column.cells[begin].age.long_lived) {
        ++begin;
        continue;
      }
      std::size_t last = begin;
      for (std::size_t j = begin + 1; j < column.cells.size(); ++j) {
        if (!column.cells[j].age.long_lived) continue;
        if (column.cells[j].z - column.cells[last].z - 1 > gap) break;
        last = j;
      }
      // Vertical extent of the points of the run (not of its voxels: a 1.9 m van must not
      // span 2.5 m because its roof crosses a voxel face).
      double lo = column.cells[begin].z_lo;
      double hi = column.cells[begin].z_hi;
      for (std::size_t j = begin; j <= last; ++j) {
        if (!column.cells[j].age.long_lived) continue;
        lo = std::min(lo, static_cast<double>(column.cells[j].z_lo));
        hi = std::max(hi, static_cast<double>(column.cells[j].z_hi));
      }
      const double span = hi - lo;
      if (span >= config_.tall_height - 1e-9) {
        for (std::size_t j = begin; j <= last; ++j) column.cells[j].age.tall = column.cells[j].age.long_lived;
      }
      begin = last + 1;
    }
  }

  // Forget stale voxels and far columns everywhere, now and then.
  if (now % kPurgeInterval == 0) {
    const double r2 = config_.max_distance * config_.max_distance;
    for (auto it = impl_->columns.begin(); it != impl_->columns.end();) {
      Column& column = it.value();
      std::erase_if(column.cells, [&](const Cell& c) { return stale(c.age); });
      const Vec2 center((it->first.x + 0.5) * config_.voxel_size, (it->first.y + 0.5) * config_.voxel_size);
      if (column.cells.empty() || (center - sensor_world.head<2>()).squaredNorm() > r2) {
        it = impl_->columns.erase(it);
      } else {
        ++it;
      }
    }
  }
  ++sweeps_;
}

std::vector<std::uint8_t> BackgroundMemory::background(std::span<const Vec3> points_world) const {
  std::vector<std::uint8_t> out(points_world.size(), 0);
  const double inv = 1.0 / config_.voxel_size;
  for (std::size_t i = 0; i < points_world.size(); ++i) {
    VoxelKey key;
    if (!try_voxel_key(points_world[i], inv, key)) continue;
    const auto it = impl_->columns.find(CellKey{key.x, key.y});
    if (it == impl_->columns.end()) continue;
    const auto& cells = it->second.cells;
    const auto cell = std::lower_bound(cells.begin(), cells.end(), key.z,
                                       [](const Cell& c, std::int32_t z) { return c.z < z; });
    if (cell == cells.end() || cell->z != key.z) continue;
    const VoxelAge& a = cell->age;
    out[i] = a.structure || (a.long_lived && a.tall) ? 1 : 0;  // keep in step with is_background()
  }
  return out;
}

void BackgroundMemory::mark_structure(std::span<const Vec3> points_world) {
  const double inv = 1.0 / config_.voxel_size;
  for (const Vec3& p : points_world) {
    VoxelKey key;
    if (!try_voxel_key(p, inv, key)) continue;
    auto it = impl_->columns.find(CellKey{key.x, key.y});
    if (it == impl_->columns.end()) continue;
    auto& cells = it.value().cells;
    auto cell = std::lower_bound(cells.begin(), cells.end(), key.z,
                                 [](const Cell& c, std::int32_t z) { return c.z < z; });
    if (cell != cells.end() && cell->z == key.z) cell->age.structure = true;
  }
}

bool BackgroundMemory::is_background(const Vec3& p_world) const {
  const auto a = voxel(p_world);
  return a && (a->structure || (a->long_lived && a->tall));
}

std::optional<VoxelAge> BackgroundMemory::voxel(const Vec3& p_world) const {
  VoxelKey key;
  if (!try_voxel_key(p_world, 1.0 / config_.voxel_size, key)) return std::nullopt;
  const auto it = impl_->columns.find(CellKey{key.x, key.y});
  if (it == impl_->columns.end()) return std::nullopt;
  for (const Cell& c : it->second.cells) {
    if (c.z == key.z) return c.age;
  }
  return std::nullopt;
}

std::size_t BackgroundMemory::num_voxels() const {
  std::size_t n = 0;
  for (const auto& [key, column] : impl_->columns) n += column.cells.size();
  return n;
}

void BackgroundMemory::clear() {
  impl_->columns.clear();
  impl_->touched.clear();
  sweeps_ = 0;
}

}  // namespace liotrack
