#pragma once
// Pairing an estimated trajectory with a reference: association by timestamp and the optional
// alignment of the estimate onto the reference, as evo does before APE/RPE
// (evo.core.sync.associate_trajectories, PoseTrajectory3D.align / align_origin).

#include <cstddef>
#include <string_view>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/geometry/trajectory.hpp"

namespace liotrack {

struct AssociationConfig {
  double max_time_diff = 0.01;  ///< s, largest |t_ref - t_est| of a pair (evo --t_max_diff)
  double time_offset = 0.0;     ///< s, added to the estimate's stamps (evo --t_offset)

  template <class V>
  void fields(V& v) {
    v("max_time_diff", max_time_diff, "s, largest stamp difference of an associated pair");
    v("time_offset", time_offset, "s, added to the estimate's stamps");
  }
  void validate() const;
};

/// Pose pairs with (nearly) equal stamps. evo's rule: every stamp of the shorter trajectory
/// (the estimate when both have the same length) takes the nearest stamp of the other (the
/// earlier one on a tie) and the pair is kept when the difference is <= max_time_diff. A pose
/// of the longer trajectory can therefore serve two pairs.
struct AssociatedPoses {
  std::vector<double> stamps;           ///< s, reference stamps of the pairs
  std::vector<SE3> T_world_ref;         ///< reference poses
  std::vector<SE3> T_world_est;         ///< estimated poses (aligned by align_estimate())
  std::vector<std::size_t> ref_index;   ///< index of each pair's pose in the reference
  std::vector<std::size_t> est_index;   ///< index of each pair's pose in the estimate
  std::size_t unmatched_ref = 0;        ///< reference poses in no pair
  std::size_t unmatched_est = 0;        ///< estimated poses in no pair

  [[nodiscard]] std::size_t size() const { return stamps.size(); }
};

/// Throws std::invalid_argument when no pair exists (evo: "found no matching timestamps").
[[nodiscard]] AssociatedPoses associate(const Trajectory& ref, const Trajectory& est,
                                        const AssociationConfig& config = {});

/// How the estimate is mapped onto the reference before absolute errors are taken.
enum class Alignment {
  None,    ///< as given
  Origin,  ///< T = T_world_ref[0] * T_world_est[0]^-1 (evo --align_origin)
  SE3,     ///< Umeyama rigid fit of the positions (evo --align)
  Sim3,    ///< Umeyama similarity fit, with scale (evo --align --correct_scale)
};

inline constexpr EnumNames<Alignment, 4> kAlignmentNames{{
    {Alignment::None, "none"},
    {Alignment::Origin, "origin"},
    {Alignment::SE3, "se3"},
    {Alignment::Sim3, "sim3"},
}};

/// The transform applied to the estimate: p -> scale * R p + t, R_est -> R R_est.
struct AlignmentTransform {
  SE3 T_ref_est;        ///< rotation and translation of the fit
  double scale = 1.0;   ///< 1 unless Sim3
  /// se3 / sim3: principal extents of the reference positions of the fit (m, the square roots
  /// of their covariance's eigenvalues, largest first); zero otherwise.
  Vec3 reference_extent = Vec3::Zero();
  /// False for se3 / sim3 fits whose positions do not fix the rotation: nearly collinear ones
  /// (second extent below kMinExtentRatio of the first: the roll about the line is fitted to
  /// noise; a straight drive shows degrees that are not there), or a reference that hardly
  /// moves (second extent below kMinExtentOverResidual times the fit's RMS residual).
  bool rotation_determined = true;
  static constexpr double kMinExtentRatio = 0.01;
  static constexpr double kMinExtentOverResidual = 3.0;
};

/// Fits the alignment on the pairs and applies it to poses.T_world_est. Umeyama needs >= 3
/// pairs (std::invalid_argument otherwise, as it does for degenerate positions).
AlignmentTransform align_estimate(AssociatedPoses& poses, Alignment alignment);

}  // namespace liotrack
