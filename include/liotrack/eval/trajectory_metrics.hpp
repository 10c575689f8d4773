#pragma once
// Absolute and relative pose errors (APE, RPE) and end drift of an estimated trajectory against
// a reference, with evo's definitions (evo.core.metrics.APE / RPE, docs/metrics.md):
//   APE_i  = ||t_est,i - t_ref,i||                    (m), angle(R_ref,i^T R_est,i)     (deg)
//   RPE_ij = E = (T_ref,i^-1 T_ref,j)^-1 (T_est,i^-1 T_est,j):  ||t(E)|| (m), angle(R(E)) (deg)
// after association by timestamp and the chosen alignment (trajectory_association.hpp).
// The KITTI odometry metric is in kitti_odometry.hpp.

#include <cstddef>
#include <utility>
#include <vector>

#include "liotrack/eval/error_stats.hpp"
#include "liotrack/eval/trajectory_association.hpp"

namespace liotrack {

struct ApeConfig {
  AssociationConfig association;
  Alignment alignment = Alignment::None;

  template <class V>
  void fields(V& v) {
    v("association", association, "pairing by timestamp");
    v("alignment", alignment, "none|origin|se3|sim3", kAlignmentNames);
  }
  void validate() const { association.validate(); }
};

struct ApeResult {
  ErrorStats translation;                 ///< m
  ErrorStats rotation;                    ///< deg
  std::vector<double> stamps;             ///< s, reference stamp of each pair
  std::vector<double> translation_errors; ///< m, per pair
  std::vector<double> rotation_errors;    ///< deg, per pair
  AlignmentTransform alignment;           ///< what was applied to the estimate
  std::size_t unmatched_ref = 0;          ///< reference poses without a partner
  std::size_t unmatched_est = 0;          ///< estimated poses without a partner
};

/// Throws std::invalid_argument when no pose pair exists or the alignment cannot be fitted.
[[nodiscard]] ApeResult evaluate_ape(const Trajectory& ref, const Trajectory& est,
                                     const ApeConfig& config = {});

/// Unit of the RPE step (evo --delta_unit f|m).
enum class DeltaUnit {
  Frames,  ///< j = i + delta (pair indices, after association)
  Meters,  ///< path length from i to j ~ delta (within rel_delta_tol), see docs/metrics.md
};
inline constexpr EnumNames<DeltaUnit, 2> kDeltaUnitNames{{
    {DeltaUnit::Frames, "frames"},
    {DeltaUnit::Meters, "meters"},
}};

struct RpeConfig {
  AssociationConfig association;
  Alignment alignment = Alignment::None;  ///< only Sim3 (its scale) changes relative errors
  double delta = 1.0;                     ///< frames (an integer >= 1) or m (> 0)
  DeltaUnit delta_unit = DeltaUnit::Frames;
  bool all_pairs = true;                  ///< every start i (evo --all_pairs); else consecutive
  double rel_delta_tol = 0.1;             ///< Meters + all_pairs: |path - delta| <= tol * delta
  bool pairs_from_reference = false;      ///< path lengths from the reference (evo default: est)

  template <class V>
  void fields(V& v) {
    v("association", association, "pairing by timestamp");
    v("alignment", alignment, "none|origin|se3|sim3", kAlignmentNames);
    v("delta", delta, "frames or m between the poses of a pair");
    v("delta_unit", delta_unit, "frames|meters", kDeltaUnitNames);
    v("all_pairs", all_pairs, "use every start pose, not only consecutive ones");
    v("rel_delta_tol", rel_delta_tol, "relative tolerance on the path length (meters mode)");
    v("pairs_from_reference", pairs_from_reference, "measure path lengths on the reference");
  }
  void validate() const;
};

struct RpeResult {
  ErrorStats translation;                 ///< m
  ErrorStats rotation;                    ///< deg
  std::vector<std::pair<std::size_t, std::size_t>> pairs;  ///< (i, j) indices into the pairs
  std::vector<double> translation_errors; ///< m, per (i, j)
  std::vector<double> rotation_errors;    ///< deg, per (i, j)
  AlignmentTransform alignment;
  std::size_t unmatched_ref = 0;
  std::size_t unmatched_est = 0;
};

/// An empty `pairs` (stats with count 0) means the trajectory is too short for delta.
[[nodiscard]] RpeResult evaluate_rpe(const Trajectory& ref, const Trajectory& est,
                                     const RpeConfig& config = {});

/// Error of the last associated pose relative to the path length of the reference.
struct EndDriftResult {
  double translation = 0.0;   ///< m, ||t_est,last - t_ref,last|| after alignment
  double rotation = 0.0;      ///< deg, angle(R_ref,last^T R_est,last)
  double path_length = 0.0;   ///< m, reference path over the associated poses
  double percent = 0.0;       ///< 100 * translation / path_length (NaN when path_length == 0)
};

/// End drift; by default the first poses are aligned (the usual "drift after N m").
[[nodiscard]] EndDriftResult evaluate_end_drift(const Trajectory& ref, const Trajectory& est,
                                                const ApeConfig& config = {{}, Alignment::Origin});

/// Rotation angle of R in degrees, in [0, 180].
[[nodiscard]] double rotation_angle_deg(const SO3& R);

}  // namespace liotrack
