#pragma once
// The integer voxel coordinate shared by every voxel structure in liotrack (voxel
// downsampling, the mapping module's voxel hash map, the bird's-eye grid index) and its hash.
//
// Voxel (i, j, k) of edge s covers [i s, (i+1) s) x [j s, (j+1) s) x [k s, (k+1) s): the key
// is floor(p / s) per axis, so voxels are half-open and a point exactly on a face belongs to
// the voxel above it. Keys are int32; coordinates with |p / s| >= kMaxVoxelCoordinate have no
// key (try_voxel_key() returns false, as for NaN/inf).

#include <cmath>
#include <compare>
#include <cstddef>
#include <cstdint>

#include "liotrack/geometry/types.hpp"

namespace liotrack {

struct VoxelKey {
  std::int32_t x = 0;
  std::int32_t y = 0;
  std::int32_t z = 0;

  friend bool operator==(const VoxelKey&, const VoxelKey&) = default;
  friend auto operator<=>(const VoxelKey&, const VoxelKey&) = default;
  [[nodiscard]] VoxelKey operator+(const VoxelKey& o) const { return {x + o.x, y + o.y, z + o.z}; }
};

/// A cell of a 2D (bird's-eye) grid: floor(p.xy / s).
struct CellKey {
  std::int32_t x = 0;
  std::int32_t y = 0;

  friend bool operator==(const CellKey&, const CellKey&) = default;
  friend auto operator<=>(const CellKey&, const CellKey&) = default;
  [[nodiscard]] CellKey operator+(const CellKey& o) const { return {x + o.x, y + o.y}; }
};

/// Keys exist for |coordinate / voxel_size| < 2^30 (leaves room for neighbour offsets).
inline constexpr double kMaxVoxelCoordinate = 1073741824.0;

/// floor(v) as int32, for finite |v| < kMaxVoxelCoordinate (cheaper than std::floor on x86-64
/// without SSE4.1).
inline std::int32_t floor_to_int(double v) {
  const auto i = static_cast<std::int32_t>(v);  // truncates towards zero
  return i - static_cast<std::int32_t>(v < static_cast<double>(i));
}

/// The voxel holding p, for inv_voxel_size = 1 / voxel_size. Precondition: p finite and inside
/// the key range (use try_voxel_key() when that is not known).
inline VoxelKey voxel_key(const Vec3& p, double inv_voxel_size) {
  return {floor_to_int(p.x() * inv_voxel_size), floor_to_int(p.y() * inv_voxel_size),
          floor_to_int(p.z() * inv_voxel_size)};
}

/// The voxel holding p; false (key untouched) for a non-finite p or one outside the key range.
inline bool try_voxel_key(const Vec3& p, double inv_voxel_size, VoxelKey& key) {
  const Vec3 q = p * inv_voxel_size;
  // The negated comparison is also true for NaN.
  if (!(q.cwiseAbs().maxCoeff() < kMaxVoxelCoordinate)) return false;
  key = {floor_to_int(q.x()), floor_to_int(q.y()), floor_to_int(q.z())};
  return true;
}

/// The bird's-eye cell holding (x, y); same contract as try_voxel_key().
inline bool try_cell_key(double x, double y, double inv_cell_size, CellKey& key) {
  const double qx = x * inv_cell_size;
  const double qy = y * inv_cell_size;
  if (!(std::abs(qx) < kMaxVoxelCoordinate && std::abs(qy) < kMaxVoxelCoordinate)) return false;
  key = {floor_to_int(qx), floor_to_int(qy)};
  return true;
}

/// Centre of a voxel of edge voxel_size.
inline Vec3 voxel_center(const VoxelKey& k, double voxel_size) {
  return {(k.x + 0.5) * voxel_size, (k.y + 0.5) * voxel_size, (k.z + 0.5) * voxel_size};
}

/// 64-bit finaliser of MurmurHash3 (fmix64): every input bit affects every output bit, so
/// power-of-two tables (tsl::robin_map) that keep the low bits see well-spread hashes.
inline std::uint64_t mix64(std::uint64_t h) {
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdULL;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ULL;
  h ^= h >> 33;
  return h;
}

/// Hash of a VoxelKey: 21 bits of each coordinate packed into 63 bits, then mixed. Keys that
/// differ by multiples of 2^21 in a coordinate collide (harmless: equality decides).
struct VoxelKeyHash {
  std::size_t operator()(const VoxelKey& k) const noexcept {
    constexpr std::uint64_t kMask = (1ULL << 21) - 1;
    const std::uint64_t packed = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.x)) & kMask) |
                                 ((static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.y)) & kMask) << 21) |
                                 ((static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.z)) & kMask) << 42);
    return static_cast<std::size_t>(mix64(packed));
  }
};

/// Hash of a CellKey: both coordinates packed into 64 bits, then mixed (no collisions).
struct CellKeyHash {
  std::size_t operator()(const CellKey& k) const noexcept {
    const std::uint64_t packed = static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.x)) |
                                 (static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.y)) << 32);
    return static_cast<std::size_t>(mix64(packed));
  }
};

}  // namespace liotrack
