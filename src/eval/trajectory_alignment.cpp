#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "liotrack/eval/trajectory_association.hpp"
#include "liotrack/geometry/alignment.hpp"

namespace liotrack {

// evo: PoseTrajectory3D.align_origin() and align() (Umeyama on the positions, then
// scale(s) followed by transform(T) of the estimate).
AlignmentTransform align_estimate(AssociatedPoses& poses, Alignment alignment) {
  AlignmentTransform a;
  if (poses.size() == 0) throw std::invalid_argument("align_estimate: no pose pairs");
  switch (alignment) {
    case Alignment::None:
      return a;
    case Alignment::Origin:
      a.T_ref_est = poses.T_world_ref.front() * poses.T_world_est.front().inverse();
      break;
    case Alignment::SE3:
    case Alignment::Sim3: {
      std::vector<Vec3> source;
      std::vector<Vec3> target;
      for (std::size_t i = 0; i < poses.size(); ++i) {
        source.push_back(poses.T_world_est[i].translation());
        target.push_back(poses.T_world_ref[i].translation());
      }
      const AlignmentResult fit =
          alignment == Alignment::SE3 ? align_se3(source, target) : align_sim3(source, target);
      a.T_ref_est = fit.T_target_source;
      a.scale = alignment == Alignment::SE3 ? 1.0 : fit.scale;
      // How well the positions fix the rotation: their spread across the main direction.
      Vec3 mean = Vec3::Zero();
      for (const Vec3& p : target) mean += p;
      mean /= static_cast<double>(target.size());
      Mat3 C = Mat3::Zero();
      for (const Vec3& p : target) C += (p - mean) * (p - mean).transpose();
      C /= static_cast<double>(target.size());
      const Vec3 ev = Eigen::SelfAdjointEigenSolver<Mat3>(C, Eigen::EigenvaluesOnly).eigenvalues();  // ascending
      a.reference_extent = Vec3(std::sqrt(std::max(ev[2], 0.0)), std::sqrt(std::max(ev[1], 0.0)),
                                std::sqrt(std::max(ev[0], 0.0)));
      a.rotation_determined = a.reference_extent[1] >= AlignmentTransform::kMinExtentRatio * a.reference_extent[0] &&
                              a.reference_extent[1] >= AlignmentTransform::kMinExtentOverResidual * fit.rmse;
      break;
    }
  }
  for (auto& T : poses.T_world_est) {
    // evo: scale the positions first, then apply the rigid part.
    T = a.T_ref_est * SE3(T.so3(), a.scale * T.translation());
  }
  return a;
}

}  // namespace liotrack
