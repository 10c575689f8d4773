#pragma once
// Sensor extrinsics and intrinsics of one platform.

#include <optional>

#include "liotrack/geometry/box.hpp"

namespace liotrack {

/// A pinhole camera: P projects points of the camera frame `cam` to pixels,
/// (u, v, 1) ~ P * (x, y, z, 1). For KITTI, cam is the rectified reference camera and P = P2.
struct Camera {
  Eigen::Matrix<double, 3, 4> P = Eigen::Matrix<double, 3, 4>::Identity();
  SE3 T_cam_lidar;        ///< LiDAR points into the camera frame (KITTI: R0_rect * Tr_velo_to_cam)
  int width = 1242;       ///< px
  int height = 375;       ///< px

  /// Pixel of a camera-frame point; nullopt behind the camera (z <= 1e-6).
  [[nodiscard]] std::optional<Vec2> project(const Vec3& p_cam) const;
  /// Camera-frame position of the optical centre of P (non-zero when P has a baseline term).
  [[nodiscard]] Vec3 optical_center() const;
};

struct Calibration {
  SE3 T_lidar_imu;                  ///< IMU-frame points into the LiDAR frame
  std::optional<Camera> camera;     ///< the camera of the 2D detections and image boxes
};

}  // namespace liotrack
