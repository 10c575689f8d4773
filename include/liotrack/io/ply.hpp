#pragma once
// PLY point cloud files (the vertex element only).
//
// Writing: binary_little_endian 1.0, one vertex element with the properties x y z (float, or
// double when asked) and whichever of intensity (float), time (float), ring (ushort), label
// (int), semantic (uchar) the cloud has. Reading: ascii, binary_little_endian and
// binary_big_endian; every scalar type (char/int8 .. double/float64); elements before the
// vertex element are skipped (list properties included); the vertex properties named as above
// fill the cloud, others are skipped.

#include <filesystem>

#include "liotrack/geometry/point_cloud.hpp"

namespace liotrack {

struct PlyWriteOptions {
  bool double_xyz = false;  ///< x y z as double instead of float
};

void write_ply(const std::filesystem::path& path, const PointCloud& cloud, const PlyWriteOptions& options = {});

/// InputError for a missing file, a malformed header, a vertex element without x/y/z, or
/// truncated data.
PointCloud read_ply(const std::filesystem::path& path);

}  // namespace liotrack
