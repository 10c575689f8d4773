#pragma once
// KITTI Velodyne sweeps (velodyne/NNNNNN.bin): little-endian float32 records (x, y, z,
// reflectance), LiDAR frame (x forward, y left, z up), metres; no per-point time or ring.
//
// The point order of a KITTI sweep (measured on tracking sequence 0000, docs/formats.md):
// 64 blocks, one per laser, from the top laser (elevation about +2.5 deg) down to the bottom
// one (about -23.6 deg); within a block the azimuth atan2(y, x) increases from 0 (forward)
// counter-clockwise through 180 deg (behind) to just under 360 deg. The sweeps are already
// motion-compensated: there is no discontinuity behind the car where the scan started and
// ended (docs/formats.md). derive_kitti_time_ring() adds the time each point was captured
// (for simulation and for data that is not compensated) and its laser index.

#include <cstddef>
#include <filesystem>

#include "liotrack/core/warnings.hpp"
#include "liotrack/geometry/point_cloud.hpp"

namespace liotrack {

/// Reads a sweep with intensity. A file whose size is not a multiple of 16 bytes is an
/// InputError (truncated). Points with a NaN/inf coordinate or reflectance are dropped and
/// their count is reported through `warnings` (one message per file). Points at the origin
/// (the all-zero record KITTI sweeps end with) are kept: see KittiDatasetConfig.
PointCloud read_kitti_bin(const std::filesystem::path& path, const WarningSink& warnings = {});

/// Writes x, y, z (as float32) and the intensity (0 when the cloud has none).
void write_kitti_bin(const std::filesystem::path& path, const PointCloud& cloud);

/// How a KITTI sweep was scanned, for derive_kitti_time_ring().
struct KittiSweepConfig {
  double sweep_period = 0.1;  ///< s, one revolution (10 Hz)
  bool clockwise = true;      ///< spin seen from above (Velodyne HDL-64E: clockwise)
  int num_rings = 64;         ///< lasers
  int min_ring_points = 10;   ///< a block with fewer points is merged into the previous one

  template <class V>
  void fields(V& v) {
    v("sweep_period", sweep_period, "s, duration of one revolution");
    v("clockwise", clockwise, "spin direction seen from above");
    v("num_rings", num_rings, "lasers of the scanner");
    v("min_ring_points", min_ring_points, "smaller laser blocks are merged into the previous");
  }
  void validate() const;
};

/// What derive_kitti_time_ring() found.
struct KittiSweepTiming {
  std::size_t rings_found = 0;      ///< laser blocks in the point order (64 for a full sweep)
  std::size_t origin_points = 0;    ///< points at the origin (no return): time 0, ring of the block
};

/// Sets cloud.time and cloud.ring of a sweep in KITTI point order.
/// time: relative to the frame stamp, when the scanner faces forward (the camera trigger):
///   t = -azimuth / (2 pi) * sweep_period for a clockwise spin (azimuth = atan2(y, x) in
///   (-pi, pi]), so t is in [-T/2, T/2): -T/2 behind on the left, 0 forward, +T/2 behind on
///   the right. Counter-clockwise flips the sign.
/// ring: laser blocks are found where the azimuth wraps back (drops by more than 20 deg);
///   block k of the file (top first) gets ring num_rings - 1 - k (0 = lowest laser); blocks
///   beyond num_rings get ring 0; points at the origin take the ring of their block. A point
///   overrunning 360 deg in the middle of the cloud takes the next laser's ring (rare). A
///   cloud that is not in KITTI order (e.g. after a voxel filter) gives meaningless rings:
///   check rings_found. Do not use `time` to de-skew the KITTI sweeps: they are compensated.
KittiSweepTiming derive_kitti_time_ring(PointCloud& cloud, const KittiSweepConfig& config = {});

}  // namespace liotrack
