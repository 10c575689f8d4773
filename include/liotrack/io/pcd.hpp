#pragma once
// PCD point cloud files (Point Cloud Library, format versions 0.6 and 0.7).
//
// Reading: DATA ascii, binary and binary_compressed (LZF, see lzf.hpp); FIELDS, SIZE, TYPE
// (F 4/8, I and U 1/2/4/8) and COUNT are honoured; WIDTH x HEIGHT organised clouds are read
// row by row. The fields x y z (required), intensity, time, ring, label and semantic fill the
// PointCloud fields of the same name (the first element when COUNT > 1); every other field is
// skipped. Writing: DATA binary with x y z (float32) and whichever of intensity (F4), time (F4),
// ring (U2), label (I4), semantic (U1) the cloud has. PLY files: ply.hpp.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "liotrack/core/warnings.hpp"
#include "liotrack/geometry/point_cloud.hpp"
#include "liotrack/io/ply.hpp"

namespace liotrack {

struct PcdField {
  std::string name;
  int size = 4;      ///< bytes of one element
  char type = 'F';   ///< 'F' float, 'I' signed, 'U' unsigned
  int count = 1;     ///< elements
};

struct PcdHeader {
  std::string version;
  std::vector<PcdField> fields;
  std::size_t width = 0;
  std::size_t height = 1;
  std::size_t points = 0;
  std::string data;  ///< "ascii", "binary" or "binary_compressed"
};

struct PcdReadOptions {
  /// Drop points with a non-finite x, y or z (organised clouds mark missing returns with NaN);
  /// their count is reported through the WarningSink. When false they are kept, so an
  /// organised cloud keeps its WIDTH x HEIGHT layout.
  bool drop_non_finite = true;
};

/// The header of a PCD file; InputError (path, line) when it is malformed.
PcdHeader read_pcd_header(const std::filesystem::path& path);

/// A cloud; InputError for a missing file, a malformed header, missing x/y/z, truncated or
/// corrupt data (naming the line for ascii, the point otherwise), or a ring/label/semantic value
/// outside its type.
PointCloud read_pcd(const std::filesystem::path& path, const PcdReadOptions& options = {},
                    const WarningSink& warnings = {});

struct PcdWriteOptions {
  bool double_xyz = false;  ///< x y z as F8 instead of F4 (exact doubles; PCL point types use F4)
};

/// Writes DATA binary (unorganised: WIDTH = size, HEIGHT = 1).
void write_pcd(const std::filesystem::path& path, const PointCloud& cloud, const PcdWriteOptions& options = {});

}  // namespace liotrack
