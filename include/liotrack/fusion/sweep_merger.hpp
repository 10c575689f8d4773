#pragma once
// Merging of the last M sweeps (seed 001, Sec. IV-B1: M = 2, "a denser cloud"), motion
// compensated with the platform poses: a point p_k of sweep k enters the newest LiDAR frame as
//   p = T_inertial_lidar(now)^-1 * T_inertial_lidar(k) * p_k.
// Static structure lines up; a moving object leaves a trail of its motion over the merged time
// (the merged cluster is longer, which the seed accepts as an overestimate). Each merged point
// keeps the age of its sweep, so that a consumer can move the old points of a tracked object
// by its velocity (ObstacleTracker does).
//
// A sweep whose stamp is not after the previous one (a time jump back) clears the history with
// a warning; sweeps older than max_age (s) are dropped from the merge (a gap).

#include <cstdint>
#include <deque>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/core/warnings.hpp"
#include "liotrack/geometry/se3.hpp"

namespace liotrack {

struct SweepMergerConfig {
  int num_sweeps = 2;      ///< M, sweeps merged including the newest (1 = no merging)
  double max_age = 0.35;   ///< s, older sweeps are not merged

  template <class V>
  void fields(V& v) {
    v("num_sweeps", num_sweeps, "sweeps merged including the newest (seed: 2)");
    v("max_age", max_age, "s, sweeps older than this are not merged");
  }
  void validate() const;
};

struct MergedSweeps {
  std::vector<Vec3> points;       ///< m, in the newest sweep's LiDAR frame
  std::vector<float> age;         ///< s, stamp of the newest sweep minus the point's sweep stamp
  std::vector<std::uint32_t> source;  ///< index of the point in its own sweep
  std::size_t num_sweeps = 0;     ///< sweeps that contributed
};

class SweepMerger {
 public:
  explicit SweepMerger(const SweepMergerConfig& config = {});

  /// Adds a sweep (LiDAR frame) with its pose and stamp (s).
  void add(std::vector<Vec3> points_lidar, const SE3& T_inertial_lidar, double stamp,
           const WarningSink& warn_sink = {});
  /// The stored sweeps merged into the newest one's frame (newest first). Empty before add().
  [[nodiscard]] MergedSweeps merged() const;
  void reset() { sweeps_.clear(); }
  [[nodiscard]] std::size_t size() const { return sweeps_.size(); }

 private:
  struct Sweep {
    std::vector<Vec3> points;
    SE3 T_inertial_lidar;
    double stamp = 0.0;
  };
  SweepMergerConfig config_;
  std::deque<Sweep> sweeps_;  // newest first
};

}  // namespace liotrack
