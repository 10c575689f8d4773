#pragma once
// KITTI calibration files (training/calib/SSSS.txt, object and tracking benchmarks): one
// matrix a line, "KEY: v1 v2 ...", row-major.
//
//   P0..P3          3x4  projection of rectified camera-0 coordinates to the pixels of camera i
//   R0_rect         3x3  rectifying rotation (camera 0 -> rectified camera 0); "R_rect" in the
//                        tracking download
//   Tr_velo_to_cam  3x4  LiDAR -> (unrectified) camera 0; "Tr_velo_cam" in the tracking download
//   Tr_imu_to_velo  3x4  IMU (OXTS) -> LiDAR; "Tr_imu_velo" in the tracking download
//
// A LiDAR point goes to image_02 pixels as P2 * R0_rect * Tr_velo_to_cam * (x, y, z, 1).

#include <filesystem>

#include "liotrack/io/calibration.hpp"

namespace liotrack {

using Mat34 = Eigen::Matrix<double, 3, 4>;

struct KittiCalib {
  Mat34 P0 = Mat34::Identity();
  Mat34 P1 = Mat34::Identity();
  Mat34 P2 = Mat34::Identity();
  Mat34 P3 = Mat34::Identity();
  Mat3 R0_rect = Mat3::Identity();
  Mat34 Tr_velo_to_cam = Mat34::Identity();
  Mat34 Tr_imu_to_velo = Mat34::Identity();

  /// LiDAR -> rectified camera: R0_rect * Tr_velo_to_cam (as a rigid transform).
  [[nodiscard]] SE3 T_rect_lidar() const;
  /// IMU -> LiDAR: Tr_imu_to_velo.
  [[nodiscard]] SE3 T_lidar_imu() const;
};

/// Reads either spelling of every key (R0_rect | R_rect, Tr_velo_to_cam | Tr_velo_cam,
/// Tr_imu_to_velo | Tr_imu_velo). Unknown keys are ignored. A missing key, a key given twice,
/// a wrong number of values or a value that is not a finite number is an InputError (naming
/// the key, and the line where there is one).
KittiCalib read_kitti_calib(const std::filesystem::path& path);

/// Writes the object/raw spelling (P0..P3, R0_rect, Tr_velo_to_cam, Tr_imu_to_velo) with
/// values that read back exactly.
void write_kitti_calib(const std::filesystem::path& path, const KittiCalib& calib);

/// The camera of the labels and detections: P = P2, T_cam_lidar = R0_rect * Tr_velo_to_cam,
/// image 1242 x 375 px; T_lidar_imu = Tr_imu_to_velo.
Calibration to_calibration(const KittiCalib& calib, int image_width = 1242, int image_height = 375);

/// A rigid transform from a 3x4 [R | t] (R orthonormalised through its quaternion).
SE3 se3_from_3x4(const Mat34& T);
/// [R | t] of a rigid transform.
Mat34 se3_to_3x4(const SE3& T);

}  // namespace liotrack
