#pragma once
// The KITTI odometry metric (devkit_odometry, evaluate_odometry.cpp): relative errors over all
// sub-sequences of given path lengths, starting every `step` frames.
//
// For every start frame f = 0, step, 2 step, ... and every length L, the end frame is the first
// l with d(l) > d(f) + L, d = path length of the reference from frame 0 (no segment when none).
// With E = (T_est,f^-1 T_est,l)^-1 (T_ref,f^-1 T_ref,l):
//   translation error = ||t(E)|| / L        rotation error = angle(R(E)) / L
// The result averages every segment of every length (translation in %, rotation in deg/m),
// and per length. Frames are the associated pose pairs (trajectory_association.hpp).

#include <cstddef>
#include <limits>
#include <vector>

#include "liotrack/eval/trajectory_association.hpp"

namespace liotrack {

struct KittiOdometryConfig {
  AssociationConfig association;
  /// m, segment lengths; the devkit's 100..800. Short (simulated) runs use e.g. 10..50.
  std::vector<double> lengths = {100.0, 200.0, 300.0, 400.0, 500.0, 600.0, 700.0, 800.0};
  int step = 10;  ///< frames between segment starts (the devkit's step_size)

  template <class V>
  void fields(V& v) {
    v("association", association, "pairing by timestamp");
    v("lengths", lengths, "m, segment lengths");
    v("step", step, "frames between segment starts");
  }
  void validate() const;
};

struct KittiSegment {
  std::size_t first_frame = 0;
  std::size_t last_frame = 0;
  double length = 0.0;             ///< m, the nominal segment length L
  double translation_error = 0.0;  ///< m/m, ||t(E)|| / L
  double rotation_error = 0.0;     ///< rad/m, angle(R(E)) / L
};

struct KittiLengthError {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double length = 0.0;                 ///< m
  std::size_t count = 0;               ///< segments of this length (0: NaN errors)
  double translation_percent = kNaN;   ///< %, mean of 100 ||t(E)|| / L
  double rotation_deg_per_m = kNaN;    ///< deg/m, mean of angle(R(E)) / L
};

struct KittiOdometryResult {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  /// False when the reference is shorter than every length: no segment, no number.
  [[nodiscard]] bool has_segments() const { return !segments.empty(); }
  double translation_percent = kNaN;   ///< %, mean over all segments
  double rotation_deg_per_m = kNaN;    ///< deg/m, mean over all segments
  std::vector<KittiLengthError> per_length;  ///< in the order of config.lengths
  std::vector<KittiSegment> segments;
  double path_length = 0.0;            ///< m, of the associated reference
  std::size_t unmatched_ref = 0;
  std::size_t unmatched_est = 0;
};

[[nodiscard]] KittiOdometryResult evaluate_kitti_odometry(const Trajectory& ref,
                                                          const Trajectory& est,
                                                          const KittiOdometryConfig& config = {});

}  // namespace liotrack
