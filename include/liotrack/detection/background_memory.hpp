#pragma once
// A memory of how long world voxels have been occupied, to remove the static background
// (walls, trees, poles) before clustering while keeping parked cars.
//
// The odometry's VoxelHashMap keeps points, not occupancy ages, so detection keeps its own:
// world voxels of edge voxel_size (cloud/voxel_key.hpp) grouped by bird's-eye column (a
// tsl::robin_map of CellKey -> the column's voxels sorted by z, behind a pimpl); per voxel the
// sweep it was first seen, the sweep last seen and the number of sweeps that hit it. Time is
// counted in sweeps (calls of update()).
//
// The rule (docs/detection.md, "Background"): a voxel is long-lived when it was first seen at
// least min_age sweeps ago and hit in at least min_hits sweeps. A voxel is background when
//   - it is long-lived and belongs to a tall run: in its column, the points of the long-lived
//     voxels linked with gaps of at most run_gap span at least tall_height vertically (the
//     lowest and highest point of each voxel are kept; building walls,
//     trunks with crowns, poles; a parked car spans about 1.5 m and is never tall, even under
//     a tree whose crown starts more than run_gap above its roof), or
//   - it was marked as structure (mark_structure(): the voxels of a cluster too large to be an
//     object, such as a long wall, hedge or quay) during its current life.
// Occupancy alone is not the rule, since a parked car is as long-lived as a wall.
// A voxel unseen for more than forget_after sweeps is forgotten (a parked car that leaves
// frees its voxels; a re-seen voxel starts a new life); columns farther than max_distance from
// the sensor are dropped, which bounds the memory.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/geometry/types.hpp"

namespace liotrack {

struct BackgroundMemoryConfig {
  double voxel_size = 0.5;      ///< m, edge of a world voxel
  int min_age = 10;             ///< sweeps since the first sighting of a long-lived voxel
  int min_hits = 5;             ///< sweeps in which a long-lived voxel was occupied
  int forget_after = 30;        ///< sweeps unseen after which a voxel is forgotten
  double tall_height = 2.0;     ///< m, vertical span of the points of a long-lived run that is background
  double run_gap = 1.0;         ///< m, largest empty gap inside a vertical run
  double max_distance = 120.0;  ///< m, bird's-eye distance from the sensor beyond which columns are dropped

  template <class V>
  void fields(V& v) {
    v("voxel_size", voxel_size, "m, edge of a memory voxel");
    v("min_age", min_age, "sweeps since first seen for a long-lived voxel");
    v("min_hits", min_hits, "sweeps hit for a long-lived voxel");
    v("forget_after", forget_after, "sweeps unseen before a voxel is forgotten");
    v("tall_height", tall_height, "m, vertical span of a long-lived run that is background");
    v("run_gap", run_gap, "m, largest gap inside a vertical run");
    v("max_distance", max_distance, "m, columns farther from the sensor are dropped");
  }
  /// Throws ConfigError naming the field.
  void validate() const;
};

/// What the memory knows of one voxel.
struct VoxelAge {
  std::uint32_t first_seen = 0;  ///< sweep index
  std::uint32_t last_seen = 0;   ///< sweep index
  std::uint32_t hits = 0;        ///< sweeps in which it was occupied
  bool long_lived = false;       ///< as of the last update()
  bool tall = false;             ///< in a tall run of long-lived voxels, as of the last update()
  bool structure = false;        ///< marked by mark_structure()
};

class BackgroundMemory {
 public:
  /// Validates the config (ConfigError).
  explicit BackgroundMemory(const BackgroundMemoryConfig& config = {});
  ~BackgroundMemory();
  BackgroundMemory(BackgroundMemory&&) noexcept;
  BackgroundMemory& operator=(BackgroundMemory&&) noexcept;

  /// One sweep: records the voxels of these world-frame points as seen now (non-finite points
  /// are ignored), refreshes the long-lived and tall flags of the columns seen, forgets stale
  /// voxels and far columns. `sensor_world` is the sensor position.
  void update(std::span<const Vec3> points_world, const Vec3& sensor_world);
  /// Per point: 1 when its voxel is background by the rule above, else 0 (also for points the
  /// memory has not seen).
  [[nodiscard]] std::vector<std::uint8_t> background(std::span<const Vec3> points_world) const;
  /// Whether the voxel holding p is background by the rule above (false when unknown).
  [[nodiscard]] bool is_background(const Vec3& p_world) const;
  /// Marks the voxels (already seen) of these points as structure.
  void mark_structure(std::span<const Vec3> points_world);

  /// The voxel holding p, if remembered.
  [[nodiscard]] std::optional<VoxelAge> voxel(const Vec3& p_world) const;
  /// Sweeps recorded so far (the index the next update() gets).
  [[nodiscard]] std::uint32_t sweeps() const { return sweeps_; }
  [[nodiscard]] std::size_t num_voxels() const;
  void clear();
  [[nodiscard]] const BackgroundMemoryConfig& config() const { return config_; }

 private:
  struct Impl;
  BackgroundMemoryConfig config_;
  std::uint32_t sweeps_ = 0;
  std::unique_ptr<Impl> impl_;
};

}  // namespace liotrack
