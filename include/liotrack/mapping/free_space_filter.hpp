#pragma once
// Free-space check of an accumulated map: a map point is removed when other sweeps saw through
// it (LioTrack runs it offline and, with `online`, in the map's latency check). For each kept
// view (a sweep's range image at its pose), the point is moved into the view's sensor frame at
// range r; the view's nearest return in its direction
// (range_image.hpp, within `window` pixels) at range R votes
//   free      R > r + margin + range_margin * r   (the beam passed where the point was),
//   occupied  |R - r| <= that margin               (the view saw something there),
//   nothing   R nearer (occluded) or no return (sky, out of range, outside the image).
// A point is removed with at least min_free free votes that are at least min_free_ratio of its
// free + occupied votes. This is the visibility principle of Removert / ERASOR-style map
// cleaning (not in seed 000): it needs no detection, so it catches the movers that the
// corridors miss (never detected, or too rarely to be tracked), but it cannot see an object
// that never left, and it is blind where views graze a surface. Hence points within
// ground_clearance above the local ground (the map's own ground height: per cell of
// ground_cell, the ground_percentile of the z of the map points in the cell and its 8
// neighbours, smallest of the nine) are never removed. The map's z axis must point up.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/geometry/se3.hpp"
#include "liotrack/mapping/range_image.hpp"

namespace liotrack {

struct FreeSpaceConfig {
  bool enabled = true;
  int keyframe_step = 5;          ///< pipeline: every n-th sweep is kept as a view
  RangeImageConfig image;
  int window = 1;                 ///< pixels around the point's direction whose returns count (1: 3 x 3)
  double margin = 1.0;            ///< m, a return this much beyond the point (plus range_margin * r) sees through it
  double range_margin = 0.02;     ///< share of the point's range added to margin
  int min_free = 2;               ///< free votes before a point is removed
  double min_free_ratio = 0.5;    ///< share of free among free + occupied votes
  double ground_clearance = 0.3;  ///< m above the local ground within which points stay
  double ground_cell = 1.0;       ///< m, cell of the ground-height grid
  double ground_percentile = 0.05;  ///< of the z of a cell's points: its ground height
  double max_time_offset = 30.0;  ///< s, views farther in time from a point do not vote
  /// pipeline: also in the online map's latency check (corridor.map_latency after capture),
  /// with the views captured until then.
  bool online = true;

  template <class V>
  void fields(V& v) {
    v("enabled", enabled, "remove map points that other sweeps saw through (offline; online too with online)");
    v("keyframe_step", keyframe_step, "sweeps: every n-th sweep is kept as a range image");
    v("image", image, "range image of a kept sweep");
    v("window", window, "pixels around a point's direction whose returns count");
    v("margin", margin, "m, a return this far beyond a point sees through it");
    v("range_margin", range_margin, "share of the point's range added to the margin");
    v("min_free", min_free, "views that saw through a point before it is removed");
    v("min_free_ratio", min_free_ratio, "share of those views among all that saw it or through it");
    v("ground_clearance", ground_clearance, "m above the local ground within which points are never removed");
    v("ground_cell", ground_cell, "m, cell of the ground-height grid");
    v("ground_percentile", ground_percentile, "percentile of a cell's z taken as its ground height");
    v("max_time_offset", max_time_offset, "s, views farther in time from a point do not vote");
    v("online", online, "pipeline: also in the online map's latency check, with the views known then");
  }
  /// Throws ConfigError naming the field.
  void validate() const;
};

/// One kept sweep: its range image and the pose of its sensor.
struct RangeView {
  SE3 T_world_sensor;
  RangeImage image;
  double stamp = 0.0;  ///< s
};

/// Votes of one point.
struct FreeSpaceVotes {
  int free = 0;
  int occupied = 0;
};

/// The votes of every view for a point (world frame).
[[nodiscard]] FreeSpaceVotes free_space_votes(const Vec3& p_world, std::span<const RangeView> views,
                                              const FreeSpaceConfig& config);

/// Ground heights of world points, per cell of `cell` m: the `percentile` of the z of the points in
/// the cell, and as the height of a place the smallest of its cell's and the 8 neighbours'.
/// Points can be added as they come (the online check); height() reads the current state.
class GroundHeightGrid {
 public:
  /// Throws std::invalid_argument for cell <= 0 or a percentile outside [0, 1].
  GroundHeightGrid(double cell, double percentile);
  GroundHeightGrid(std::span<const Vec3> points_world, double cell, double percentile);
  ~GroundHeightGrid();
  GroundHeightGrid(GroundHeightGrid&&) noexcept;
  GroundHeightGrid& operator=(GroundHeightGrid&&) noexcept;

  /// Adds points (non-finite ones are ignored) and updates the cells they fall in.
  void add(std::span<const Vec3> points_world);
  /// Ground height at p; +infinity where neither p's cell nor a neighbour holds a point.
  [[nodiscard]] double height(const Vec3& p_world) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Flags (1 removed) for world points captured at `times` (s). A point is tested against the
/// views whose stamps lie within max_time_offset of its time; `views` must be in stamp
/// order. Points with skip[i] != 0 (skip empty or one flag per point; e.g. those already
/// removed) are not tested and get 0. The ground heights come from `ground` (the overload
/// without it builds them from `points_world`). Throws ConfigError for an invalid config and
/// std::invalid_argument for lengths that differ, a non-finite time or views out of order.
[[nodiscard]] std::vector<std::uint8_t> free_space_removal(std::span<const Vec3> points_world,
                                                           std::span<const double> times,
                                                           std::span<const RangeView> views,
                                                           const GroundHeightGrid& ground,
                                                           const FreeSpaceConfig& config,
                                                           std::span<const std::uint8_t> skip = {});
[[nodiscard]] std::vector<std::uint8_t> free_space_removal(std::span<const Vec3> points_world,
                                                           std::span<const double> times,
                                                           std::span<const RangeView> views,
                                                           const FreeSpaceConfig& config,
                                                           std::span<const std::uint8_t> skip = {});

}  // namespace liotrack
