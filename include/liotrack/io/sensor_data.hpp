#pragma once
// Raw sensor samples other than point clouds.

#include <cstdint>
#include <optional>
#include <string>

#include "liotrack/geometry/box.hpp"
#include "liotrack/geometry/so3.hpp"

namespace liotrack {

/// One IMU sample, in the IMU frame (see Calibration::T_lidar_imu).
struct ImuSample {
  double t = 0.0;             ///< s
  Vec3 acc = Vec3::Zero();    ///< m/s^2, specific force (reads +g upwards at rest)
  Vec3 gyro = Vec3::Zero();   ///< rad/s
};

/// How a telemetry attitude is expressed.
enum class AttitudeConvention : std::uint8_t {
  EnuFlu,  ///< body x forward, y left, z up in East-North-Up (KITTI OXTS: yaw 0 = east, CCW)
  NedFrd,  ///< body x forward, y right, z down in North-East-Down (maritime telemetry)
};

/// A GNSS fix with optional attitude (telemetry of an INS or a vessel's autopilot).
struct GnssFix {
  double t = 0.0;               ///< s
  double latitude = 0.0;        ///< deg, WGS84
  double longitude = 0.0;       ///< deg, WGS84
  double altitude = 0.0;        ///< m
  Vec3 position_std = Vec3::Constant(1.0);  ///< m, 1-sigma east/north/up
  std::optional<Vec3> rpy;      ///< rad, roll pitch yaw of the body (R = Rz Ry Rx)
  AttitudeConvention attitude_convention = AttitudeConvention::EnuFlu;
  Vec3 rpy_std = Vec3::Constant(0.01);      ///< rad, 1-sigma
  std::optional<Vec3> velocity_enu;         ///< m/s
};

/// A 2D detection of a camera detector (COCO-style).
struct Detection2D {
  int image_id = 0;        ///< frame index of the image
  Box2 bbox;               ///< pixels
  double score = 1.0;
  int category_id = 0;
  std::string category;    ///< name, when given
  int track_id = -1;       ///< ground-truth track id when the boxes come from labels
};

}  // namespace liotrack
