#pragma once
// Scan-to-map registration with point-to-plane residuals (the ICP of LOAM / LIO-SAM's surface
// features and FAST-LIO, without feature extraction): for each sweep point p (LiDAR frame)
// the plane n^T x + d = 0 through its k nearest map points, and
//   min_T  sum_i rho( n_i^T (T p_i) + d_i )
// by Gauss-Newton with the Geman-McClure kernel rho(r) = r^2 c^2 / (c^2 + r^2) (iteratively
// reweighted, w = c^4 / (c^2 + r^2)^2, as KISS-ICP). The update rotates about the sensor with
// world-aligned axes, T <- (Exp(dtheta) R, t + drho), Jacobian [n^T, ((R p) x n)^T].
// With max_neighbors > num_neighbors a plane takes all map points within max_neighbor_distance
// up to max_neighbors (at least num_neighbors). With plane_thickness s > 0 each residual is
// also weighted by s^2 / (s^2 + lambda_min), lambda_min the neighbours' variance along the
// normal (m^2): thick or rough planes count less.
// Correspondences are searched again whenever the pose has moved enough since the last
// search to move a point at 30 m by `reassociation_distance`.
//
// Degeneracy (Zhang, Kaess, Singh, ICRA 2016): the eigenvalues of the Hessian with rotations
// scaled by the RMS point range, per correspondence; directions below degeneracy_threshold
// are reported. They are not frozen (Zhang's solution remapping): their information is small
// in RegistrationResult::information, so in the window the motion prior (IMU or constant
// velocity) holds them, and a false alarm costs nothing.

#include <memory>
#include <span>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/mapping/voxel_hash_map.hpp"
#include "liotrack/odometry/lidar_factors.hpp"

namespace liotrack {

struct RegistrationConfig {
  int max_iterations = 20;
  double convergence = 1e-4;            ///< m and rad, update norm that ends the iterations
  int num_neighbors = 5;                ///< map points per plane (at least this many)
  int max_neighbors = 0;                ///< up to this many within max_neighbor_distance (0: num_neighbors)
  double max_neighbor_distance = 1.0;   ///< m, farthest neighbour of a plane (<= map voxel for exactness)
  double max_plane_rms = 0.1;           ///< m, RMS distance of the neighbours to their plane
  double plane_thickness = 0.0;         ///< m, s of the weight s^2 / (s^2 + lambda_min) (0: off)
  double kernel_scale = 0.1;            ///< m, Geman-McClure scale c (the pipeline's minimum)
  double max_residual = 1.0;            ///< m, larger point-to-plane distances are not used
  double reassociation_distance = 0.03; ///< m, motion (at 30 m) that triggers a new search
  double degeneracy_threshold = 0.005;  ///< scaled eigenvalue per correspondence
  double point_sigma = 0.05;            ///< m, point-to-plane noise of the information matrix
  int min_correspondences = 30;         ///< fewer: the result is not converged
  int num_threads = 1;                  ///< threads of the correspondence search (TBB)

  template <class V>
  void fields(V& v) {
    v("max_iterations", max_iterations, "Gauss-Newton iterations");
    v("convergence", convergence, "m and rad, update norm that ends the iterations");
    v("num_neighbors", num_neighbors, "map points per plane (at least)");
    v("max_neighbors", max_neighbors, "map points per plane at most, within max_neighbor_distance (0: num_neighbors)");
    v("max_neighbor_distance", max_neighbor_distance, "m, farthest neighbour of a plane");
    v("max_plane_rms", max_plane_rms, "m, RMS of the neighbours off their plane");
    v("plane_thickness", plane_thickness, "m, s of the plane weight s^2 / (s^2 + lambda_min); 0: off");
    v("kernel_scale", kernel_scale, "m, Geman-McClure scale");
    v("max_residual", max_residual, "m, larger point-to-plane distances are ignored");
    v("reassociation_distance", reassociation_distance, "m, motion at 30 m that triggers a new search");
    v("degeneracy_threshold", degeneracy_threshold, "scaled Hessian eigenvalue per correspondence");
    v("point_sigma", point_sigma, "m, point-to-plane noise for the information matrix");
    v("min_correspondences", min_correspondences, "fewer correspondences: not converged");
    v("num_threads", num_threads, "threads of the correspondence search");
  }
  void validate() const;
};

struct RegistrationResult {
  SE3 T_world_lidar;
  bool converged = false;          ///< enough correspondences and the update fell below convergence
  int iterations = 0;
  int associations = 0;            ///< correspondence searches run
  std::size_t num_correspondences = 0;
  double rms = 0.0;                ///< m, RMS point-to-plane distance of the correspondences
  /// Information of T_world_lidar in the SE(3) right tangent [rho; theta]: J^T W J / sigma^2.
  Mat6 information = Mat6::Zero();
  Vec6 eigenvalues = Vec6::Zero(); ///< scaled Hessian eigenvalues per correspondence, ascending
  int degenerate_directions = 0;
  [[nodiscard]] bool degenerate() const { return degenerate_directions > 0; }
  /// The final correspondences with their robust weights (only when asked for).
  std::vector<PlaneCorrespondence> correspondences;
};

class Registration {
 public:
  explicit Registration(const RegistrationConfig& config = {});
  ~Registration();
  Registration(Registration&&) noexcept;
  Registration& operator=(Registration&&) noexcept;

  /// Aligns LiDAR-frame points to the map starting from the guess. kernel_scale > 0 (m)
  /// replaces the config's for this call (the pipeline adapts it to the prediction error).
  RegistrationResult align(std::span<const Vec3> points_lidar, const VoxelHashMap& map,
                           const SE3& T_world_lidar_guess, bool keep_correspondences = false,
                           double kernel_scale = 0.0);
  [[nodiscard]] const RegistrationConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace liotrack
