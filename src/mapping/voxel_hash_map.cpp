#include "liotrack/mapping/voxel_hash_map.hpp"

#include <tsl/robin_map.h>

#include "liotrack/cloud/voxel_key.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace liotrack {

void VoxelHashMapConfig::validate() const {
  require(std::isfinite(voxel_size) && voxel_size > 0.0, "voxel_size", "must be > 0");
  require(max_points_per_voxel >= 1 && max_points_per_voxel <= 1000, "max_points_per_voxel",
          "must be in [1, 1000]");
  require(std::isfinite(min_point_distance) && min_point_distance >= 0.0 &&
              min_point_distance < voxel_size,
          "min_point_distance", "must be in [0, voxel_size)");
  require(std::isfinite(max_distance) && max_distance > voxel_size, "max_distance",
          "must be > voxel_size");
}

namespace {

// The 27 voxel offsets ordered own voxel, faces, edges, corners: nearer voxels first, so that
// the k-th distance shrinks early and prunes the far ones.
constexpr std::array<std::array<int, 3>, 27> make_offsets() {
  std::array<std::array<int, 3>, 27> out{};
  int n = 0;
  for (int order = 0; order <= 3; ++order) {
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          if ((dx != 0) + (dy != 0) + (dz != 0) == order) out[n++] = {dx, dy, dz};
        }
      }
    }
  }
  return out;
}
constexpr auto kOffsets = make_offsets();

}  // namespace

struct VoxelHashMap::Impl {
  VoxelHashMapConfig config;
  double inv_size = 1.0;
  std::size_t capacity = 20;
  float min_d2 = 0.0F;
  tsl::robin_map<VoxelKey, std::uint32_t, VoxelKeyHash> table;  // voxel -> slot
  std::vector<Eigen::Vector3f> slot_points;           // slot s holds [s * capacity, + count)
  std::vector<std::uint16_t> slot_count;
  std::vector<VoxelKey> slot_key;
  std::vector<std::uint32_t> free_slots;
  std::size_t num_points = 0;


  std::uint32_t allocate(const VoxelKey& key) {
    std::uint32_t s;
    if (!free_slots.empty()) {
      s = free_slots.back();
      free_slots.pop_back();
    } else {
      s = static_cast<std::uint32_t>(slot_count.size());
      slot_count.push_back(0);
      slot_key.push_back(key);
      slot_points.resize(slot_points.size() + capacity);
    }
    slot_count[s] = 0;
    slot_key[s] = key;
    return s;
  }

  void release(std::uint32_t s) {
    num_points -= slot_count[s];
    slot_count[s] = 0;
    free_slots.push_back(s);
  }
};

VoxelHashMap::VoxelHashMap(const VoxelHashMapConfig& config) : impl_(std::make_unique<Impl>()) {
  config.validate();
  impl_->config = config;
  impl_->inv_size = 1.0 / config.voxel_size;
  impl_->capacity = static_cast<std::size_t>(config.max_points_per_voxel);
  impl_->min_d2 = static_cast<float>(config.min_point_distance * config.min_point_distance);
}

VoxelHashMap::~VoxelHashMap() = default;
VoxelHashMap::VoxelHashMap(VoxelHashMap&&) noexcept = default;
VoxelHashMap& VoxelHashMap::operator=(VoxelHashMap&&) noexcept = default;

void VoxelHashMap::insert(std::span<const Vec3> points_world) {
  Impl& m = *impl_;
  for (const Vec3& p : points_world) {
    VoxelKey key;
    if (!try_voxel_key(p, m.inv_size, key)) continue;  // NaN, inf or out of the key range
    auto it = m.table.find(key);
    std::uint32_t s;
    if (it == m.table.end()) {
      s = m.allocate(key);
      m.table.emplace(key, s);
    } else {
      s = it->second;
    }
    std::uint16_t& count = m.slot_count[s];
    if (count >= m.capacity) continue;
    const Eigen::Vector3f pf = p.cast<float>();
    Eigen::Vector3f* pts = m.slot_points.data() + s * m.capacity;
    if (m.min_d2 > 0.0F) {
      bool close = false;
      for (std::size_t i = 0; i < count && !close; ++i) close = (pts[i] - pf).squaredNorm() < m.min_d2;
      if (close) continue;
    }
    pts[count++] = pf;
    ++m.num_points;
  }
}

void VoxelHashMap::remove_far(const Vec3& origin) {
  Impl& m = *impl_;
  const double size = m.config.voxel_size;
  const double max_d2 = m.config.max_distance * m.config.max_distance;
  for (auto it = m.table.begin(); it != m.table.end();) {
    if ((voxel_center(it->first, size) - origin).squaredNorm() > max_d2) {
      m.release(it->second);
      it = m.table.erase(it);
    } else {
      ++it;
    }
  }
}

void VoxelHashMap::update(std::span<const Vec3> points_world, const Vec3& origin) {
  insert(points_world);
  remove_far(origin);
}

void VoxelHashMap::clear() {
  Impl& m = *impl_;
  m.table.clear();
  m.slot_points.clear();
  m.slot_count.clear();
  m.slot_key.clear();
  m.free_slots.clear();
  m.num_points = 0;
}

std::size_t VoxelHashMap::knn(const Vec3& query, std::size_t k, double max_range,
                              std::span<MapNeighbor> out) const {
  const Impl& m = *impl_;
  k = std::min(k, out.size());
  VoxelKey key;
  if (k == 0 || m.table.empty() || !try_voxel_key(query, m.inv_size, key)) return 0;
  const double size = m.config.voxel_size;
  // Distance of the query to the lower and upper faces of its voxel along each axis: the
  // squared distance to a neighbouring voxel's box is the sum over the axes it is offset in.
  std::array<double, 3> below{};
  std::array<double, 3> above{};
  const std::array<std::int32_t, 3> kk = {key.x, key.y, key.z};
  for (int a = 0; a < 3; ++a) {
    below[a] = query[a] - kk[a] * size;
    above[a] = (kk[a] + 1) * size - query[a];
    below[a] *= below[a];
    above[a] *= above[a];
  }
  const Eigen::Vector3f qf = query.cast<float>();
  double worst = max_range * max_range;  // current pruning radius^2
  std::size_t n = 0;
  for (const auto& o : kOffsets) {
    double box_d2 = 0.0;
    for (int a = 0; a < 3; ++a) box_d2 += o[a] < 0 ? below[a] : (o[a] > 0 ? above[a] : 0.0);
    if (box_d2 > worst) continue;
    const auto it = m.table.find(VoxelKey{key.x + o[0], key.y + o[1], key.z + o[2]});
    if (it == m.table.end()) continue;
    const std::uint32_t s = it->second;
    const Eigen::Vector3f* pts = m.slot_points.data() + s * m.capacity;
    for (std::size_t i = 0; i < m.slot_count[s]; ++i) {
      const double d2 = static_cast<double>((pts[i] - qf).squaredNorm());
      if (d2 > worst) continue;
      // Insertion into the sorted list out[0, n).
      std::size_t j = n < k ? n++ : k - 1;
      while (j > 0 && out[j - 1].distance2 > d2) {
        out[j] = out[j - 1];
        --j;
      }
      out[j].point = pts[i].cast<double>();
      out[j].distance2 = d2;
      if (n == k) worst = out[k - 1].distance2;
    }
  }
  return n;
}

std::size_t VoxelHashMap::num_voxels() const { return impl_->table.size(); }
std::size_t VoxelHashMap::num_points() const { return impl_->num_points; }

std::size_t VoxelHashMap::memory_bytes() const {
  const Impl& m = *impl_;
  // robin_map buckets hold the value plus a distance field and padding.
  const std::size_t bucket = sizeof(std::pair<VoxelKey, std::uint32_t>) + 8;
  return m.table.bucket_count() * bucket + m.slot_points.capacity() * sizeof(Eigen::Vector3f) +
         m.slot_count.capacity() * sizeof(std::uint16_t) + m.slot_key.capacity() * sizeof(VoxelKey) +
         m.free_slots.capacity() * sizeof(std::uint32_t);
}

std::vector<Vec3> VoxelHashMap::points() const {
  const Impl& m = *impl_;
  std::vector<Vec3> out;
  out.reserve(m.num_points);
  for (const auto& [key, s] : m.table) {
    const Eigen::Vector3f* pts = m.slot_points.data() + s * m.capacity;
    for (std::size_t i = 0; i < m.slot_count[s]; ++i) out.push_back(pts[i].cast<double>());
  }
  return out;
}

PointCloud VoxelHashMap::point_cloud() const {
  PointCloud cloud;
  cloud.points = points();
  return cloud;
}

const VoxelHashMapConfig& VoxelHashMap::config() const { return impl_->config; }

}  // namespace liotrack
