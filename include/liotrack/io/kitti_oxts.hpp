#pragma once
// KITTI OXTS RT3003 GPS/IMU packets: 30 space-separated values a frame (dataformat.txt), in
// the tracking layout (training/oxts/SSSS.txt, one line a frame) or the raw layout
// (<drive>/oxts/data/NNNNNNNNNN.txt, one file a frame, plus oxts/timestamps.txt).
//
// Axes: the OXTS/IMU body frame is x forward, y left, z up. ax..az and wx..wz are in that body
// frame; af/al/au and wf/wl/wu are in the level frame (forward and left parallel to the earth
// surface, up along gravity) — measured on the shared data: ay - al = g sin(roll) and
// ax - af = -g sin(pitch) to 0.001 m/s^2 on every sequence (docs/formats.md).

#include <array>
#include <filesystem>
#include <vector>

#include "liotrack/geometry/se3.hpp"
#include "liotrack/io/sensor_data.hpp"

namespace liotrack {

struct OxtsPacket {
  double lat = 0.0, lon = 0.0, alt = 0.0;        ///< deg, deg, m (WGS84)
  double roll = 0.0, pitch = 0.0, yaw = 0.0;     ///< rad; yaw 0 = east, counter-clockwise
  double vn = 0.0, ve = 0.0;                     ///< m/s, north, east
  double vf = 0.0, vl = 0.0, vu = 0.0;           ///< m/s, forward, left (level frame), up
  double ax = 0.0, ay = 0.0, az = 0.0;           ///< m/s^2, body frame
  double af = 0.0, al = 0.0, au = 0.0;           ///< m/s^2, level frame
  double wx = 0.0, wy = 0.0, wz = 0.0;           ///< rad/s, body frame
  double wf = 0.0, wl = 0.0, wu = 0.0;           ///< rad/s, level frame
  double pos_accuracy = 0.0;                     ///< m, north/east position accuracy
  double vel_accuracy = 0.0;                     ///< m/s
  int navstat = 0, numsats = 0, posmode = 0, velmode = 0, orimode = 0;

  /// The 25 real-valued fields in file order (lat .. vel_accuracy).
  [[nodiscard]] std::array<double, 25> values() const;
};

/// The raw layout: packets with their timestamps.
struct OxtsSequence {
  std::vector<OxtsPacket> packets;
  std::vector<double> t;         ///< s, relative to the first timestamp (exact to the ns)
  double t0_unix = 0.0;          ///< s, the first timestamp as seconds since 1970 (the clock of
                                 ///< timestamps.txt, taken as UTC; ~0.2 us resolution)
};

/// One packet a line; blank lines skipped. A wrong value count (must be 30), a value that is not
/// a number (or not finite), or a non-integer status field is an InputError naming line and field.
std::vector<OxtsPacket> read_oxts_tracking(const std::filesystem::path& path);

/// <drive_dir>/oxts/timestamps.txt and <drive_dir>/oxts/data/0000000000.txt, ...: one packet a
/// timestamp. A missing data file, a count mismatch or a non-increasing timestamp is an InputError.
OxtsSequence read_oxts_raw(const std::filesystem::path& drive_dir);

/// Writes packets in the tracking layout (one line each), values that read back exactly.
void write_oxts_tracking(const std::filesystem::path& path, const std::vector<OxtsPacket>& packets);

/// T_world_imu for every packet by the KITTI devkit conversion (convertOxtsToPose): Mercator
/// with scale s = cos(lat_0), x = s R_e lon pi/180, y = s R_e ln(tan(pi (90 + lat) / 360)),
/// z = alt, R_e = 6378137 m; R = Rz(yaw) Ry(pitch) Rx(roll); then every pose is premultiplied by
/// the inverse of the first, so world = the first IMU pose (x forward, y left, z up at frame 0).
std::vector<SE3> oxts_to_poses(const std::vector<OxtsPacket>& packets);

/// The same without normalising: T_mercator_imu in the Mercator frame of `scale_lat` (deg)
/// (x east, y north, z up).
SE3 oxts_to_mercator_pose(const OxtsPacket& packet, double scale_lat);

/// IMU sample in the body frame: acc = (ax, ay, az), gyro = (wx, wy, wz). The body-frame
/// fields are what an IMU measures (specific force and rate in sensor axes); af..au and wf..wu
/// are rotated into the level frame and would bias an IMU model by g sin(roll/pitch).
ImuSample oxts_imu_sample(const OxtsPacket& packet, double t);

/// GNSS fix: lat/lon/alt, position_std = (pos_accuracy, pos_accuracy, pos_accuracy) (the OXTS
/// gives one horizontal value; it is used for up too; a non-positive pos_accuracy keeps the
/// GnssFix default of 1 m), rpy = (roll, pitch, yaw) in EnuFlu,
/// velocity_enu = (ve, vn, vu).
GnssFix oxts_gnss_fix(const OxtsPacket& packet, double t);

}  // namespace liotrack
