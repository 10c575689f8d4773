#pragma once
// Ground segmentation by a concentric zone model with one plane per patch, in the spirit of
// Patchwork (Lim et al., "Patchwork: Concentric Zone-based Region-wise Ground Segmentation
// with Ground Likelihood Estimation Using a 3D LiDAR Sensor", RA-L 2021).
//
// The plane around the sensor (frame with z up, origin at the sensor: the LiDAR frame, or the
// LiDAR frame levelled by the pose) is cut into zones of rings and sectors (patches). Per
// patch: the lowest point of each seed_cell cell is taken; seeds are those below the mean of the
// lowest `lowest_points` of them plus seed_margin (the lowest-point representative); a plane is
// fitted to them by PCA and refitted `iterations` times to those within distance_threshold of
// it (region-wise ground plane fitting). The plane must spread (min_spread) to be a plane. The plane is accepted when it is upright (tilt <= max_tilt) and continuous
// with its reference, the plane of the patch one ring inward at the same azimuth (the expected
// ground z = -sensor_height for the innermost ring): the height of the fitted ground's centroid
// above the reference differs by at most max_step + max_slope * dr, dr = radial distance of
// the two rings (of the innermost ring to the sensor). A patch with fewer than
// min_patch_points points, or whose plane is rejected, takes its reference plane. Departures
// from Patchwork (docs/detection.md): no flatness rescue of elevated patches (it turns car
// roofs into ground), and a rejected patch is classified against its reference plane instead of
// being all non-ground (the ground at the foot of a wall stays ground).
//
// A point is ground when it lies less than distance_threshold above its patch's plane
// (points below the plane are ground too). Non-finite points and points outside
// [min range, max range) (zone_edges front and back) are neither ground nor given a height.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/geometry/types.hpp"

namespace liotrack {

struct GroundSegmentationConfig {
  double sensor_height = 1.73;       ///< m, sensor above the ground (expected ground z = -sensor_height)
  std::vector<double> zone_edges{2.0, 12.0, 22.0, 42.0, 80.0};  ///< m, radial zone edges, increasing
  std::vector<double> zone_rings{2, 4, 4, 4};       ///< rings per zone (whole numbers)
  std::vector<double> zone_sectors{16, 32, 54, 32};  ///< sectors per zone (whole numbers)
  double seed_cell = 0.5;            ///< m, planes are fitted to the lowest point per cell of this edge (0: all points)
  int lowest_points = 20;            ///< points averaged for the lowest-point representative
  double seed_margin = 0.2;          ///< m, seeds lie below the representative plus this
  double distance_threshold = 0.15;  ///< m, points less than this above the plane are ground
  int iterations = 3;                ///< plane refits per patch
  int min_patch_points = 10;         ///< points needed to fit a patch's own plane
  double min_spread = 0.2;           ///< m, the fitted ground must spread this much across its long axis
  double max_tilt = 15.0;            ///< deg, largest tilt of an accepted plane (uprightness)
  double max_step = 0.3;             ///< m, allowed height change against the reference plane ...
  double max_slope = 0.15;           ///< m/m, ... plus this per metre between the rings

  template <class V>
  void fields(V& v) {
    v("sensor_height", sensor_height, "m, sensor above the ground");
    v("zone_edges", zone_edges, "m, radial edges of the zones (min range first, max range last)");
    v("zone_rings", zone_rings, "rings per zone");
    v("zone_sectors", zone_sectors, "sectors per zone");
    v("seed_cell", seed_cell, "m, fit planes to the lowest point per cell of this edge (0: all)");
    v("lowest_points", lowest_points, "points of the lowest-point representative");
    v("seed_margin", seed_margin, "m, seeds below the representative plus this");
    v("distance_threshold", distance_threshold, "m, ground: less than this above the plane");
    v("iterations", iterations, "plane refits per patch");
    v("min_patch_points", min_patch_points, "points needed to fit a patch plane");
    v("min_spread", min_spread, "m, least spread of the fitted ground across its long axis");
    v("max_tilt", max_tilt, "deg, largest tilt of a ground plane");
    v("max_step", max_step, "m, allowed height change against the inner ring");
    v("max_slope", max_slope, "m/m, allowed slope between rings");
  }
  /// Throws ConfigError naming the field.
  void validate() const;
};

/// Why a patch has its plane.
enum class PatchStatus : std::uint8_t {
  Fitted,    ///< its own plane, accepted
  Sparse,    ///< fewer than min_patch_points points, or ground on a line: the reference plane
  Tilted,    ///< own plane too steep: the reference plane
  Stepped,   ///< own plane not continuous with the reference: the reference plane
};

/// A patch's plane n . p + d = 0 with n_z > 0 (unit n).
struct PatchPlane {
  Vec3 normal = Vec3::UnitZ();
  double offset = 0.0;
  PatchStatus status = PatchStatus::Sparse;
  std::uint32_t num_points = 0;
  /// Vertical height of p above the plane (m).
  [[nodiscard]] double height(const Vec3& p) const { return (normal.dot(p) + offset) / normal.z(); }
  /// z of the plane at (x, y).
  [[nodiscard]] double z_at(double x, double y) const {
    return -(normal.x() * x + normal.y() * y + offset) / normal.z();
  }
};

struct GroundSegmentation {
  std::vector<std::uint8_t> ground;  ///< per input point: 1 ground, 0 not
  std::vector<float> height;         ///< m above the patch plane; NaN outside the zones or non-finite
  std::vector<PatchPlane> patches;   ///< ring-major (zone by zone, ring by ring, sector by sector)
  std::size_t num_ground = 0;
  std::size_t num_fitted = 0;        ///< patches with status Fitted
  std::size_t num_rejected = 0;      ///< patches with status Tilted or Stepped
};

/// Holds the zone layout and scratch buffers (one segmenter per thread).
class GroundSegmenter {
 public:
  /// Validates the config (ConfigError).
  explicit GroundSegmenter(const GroundSegmentationConfig& config);

  [[nodiscard]] GroundSegmentation segment(std::span<const Vec3> points);

  /// Index into GroundSegmentation::patches of the patch holding (x, y); nullopt outside the zones.
  [[nodiscard]] std::optional<std::size_t> patch_index(double x, double y) const;
  [[nodiscard]] std::size_t num_patches() const { return num_patches_; }
  [[nodiscard]] const GroundSegmentationConfig& config() const { return config_; }

 private:
  struct Zone {
    double r0 = 0.0;
    double inv_ring_width = 0.0;
    int rings = 0;
    int sectors = 0;
    std::size_t first_patch = 0;
  };
  [[nodiscard]] std::optional<std::size_t> locate(double x, double y, double r2) const;
  /// Fills lows_ with the lowest point per seed cell of pts (points more than `band` below ref left out).
  void cell_lows(std::span<const Vec3> pts, const PatchPlane& ref, double band);

  GroundSegmentationConfig config_;
  std::vector<Zone> zones_;
  std::size_t num_patches_ = 0;
  // Scratch, reused between calls.
  std::vector<std::uint32_t> patch_of_;
  std::vector<std::uint32_t> start_;
  std::vector<std::uint32_t> order_;
  std::vector<Vec3> sorted_;
  std::vector<double> z_buffer_;
  std::vector<Vec3> lows_;
  std::vector<std::uint32_t> cell_best_;
};

}  // namespace liotrack
