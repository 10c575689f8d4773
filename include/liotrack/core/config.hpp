#pragma once
// How configuration structs expose their fields, so that the CLI can bind every parameter to
// YAML keys and `--set key=value` without the library knowing about YAML.
//
// Every XxxConfig struct has in-class defaults with units in comments, a validate() that throws
// ConfigError naming the bad field, and lists its fields once:
//
//   struct VoxelMapConfig {
//     double voxel_size = 1.0;          ///< m
//     int max_points_per_voxel = 20;
//     Mode mode = Mode::Fast;
//     template <class V> void fields(V& v) {
//       v("voxel_size", voxel_size, "m, edge of a voxel");
//       v("max_points_per_voxel", max_points_per_voxel, "points kept per voxel");
//       v("mode", mode, "fast|exact", kModeNames);          // enums: with a name table
//     }
//     void validate() const;
//   };
//
// A nested config is listed as v("map", map, "the local map") and is visited recursively
// (it must have its own fields()). Supported field types: bool, int, std::size_t, double,
// std::string, Vec3, std::vector<double>, std::vector<std::string>, enums with a name table,
// and nested configs.

#include <array>
#include <string_view>
#include <utility>

#include "liotrack/core/errors.hpp"

namespace liotrack {

/// Name table of an enum used as a config field: {{Enum::A, "a"}, {Enum::B, "b"}}.
template <class E, std::size_t N>
using EnumNames = std::array<std::pair<E, std::string_view>, N>;

/// Throws ConfigError(field, ...) unless `ok`.
inline void require(bool ok, const char* field, const char* what) {
  if (!ok) throw ConfigError(field, what);
}

}  // namespace liotrack
