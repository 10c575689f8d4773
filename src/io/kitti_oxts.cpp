#include "liotrack/io/kitti_oxts.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "liotrack/core/errors.hpp"
#include "liotrack/io/timestamps.hpp"
#include "text_io.hpp"

namespace liotrack {

namespace {

constexpr std::size_t kReal = 25;
constexpr std::size_t kFields = 30;
constexpr const char* kOxtsNames[kFields] = {
    "lat", "lon", "alt", "roll", "pitch", "yaw", "vn", "ve", "vf", "vl", "vu", "ax", "ay", "az", "af",
    "al", "au", "wx", "wy", "wz", "wf", "wl", "wu", "pos_accuracy", "vel_accuracy", "navstat", "numsats",
    "posmode", "velmode", "orimode"};
constexpr double kEarthRadius = 6378137.0;  // m, WGS84 equatorial radius (the devkit's er)

// One packet from the tokens of a line.
OxtsPacket parse_packet(std::string_view line, const std::string& path, std::size_t line_no) {
  const auto t = io_detail::split_ws(line);
  if (t.size() != kFields) {
    throw InputError(path, line_no, "expected 30 OXTS values (lat lon alt roll pitch yaw vn ve vf vl vu ax ay az af "
                                    "al au wx wy wz wf wl wu pos_accuracy vel_accuracy navstat numsats posmode "
                                    "velmode orimode), found " + std::to_string(t.size()));
  }
  const io_detail::Where at{path, line_no};
  double v[kReal];
  for (std::size_t i = 0; i < kReal; ++i) v[i] = io_detail::parse_double(t[i], at, kOxtsNames[i]);
  int s[5];
  for (std::size_t i = 0; i < 5; ++i) {
    // Status fields are integers, sometimes written as "4.0"; anything with a fraction is wrong.
    const double d = io_detail::parse_double(t[kReal + i], at, kOxtsNames[kReal + i]);
    if (d != std::floor(d) || std::abs(d) > 1e9) {
      throw InputError(path, line_no, "field '" + std::string(kOxtsNames[kReal + i]) + "': '" +
                                          std::string(t[kReal + i]) + "' is not an integer");
    }
    s[i] = static_cast<int>(d);
  }
  OxtsPacket p;
  double* dst[kReal] = {&p.lat, &p.lon, &p.alt, &p.roll, &p.pitch, &p.yaw, &p.vn, &p.ve, &p.vf,
                        &p.vl,  &p.vu,  &p.ax,  &p.ay,   &p.az,    &p.af,  &p.al, &p.au, &p.wx,
                        &p.wy,  &p.wz,  &p.wf,  &p.wl,   &p.wu,    &p.pos_accuracy, &p.vel_accuracy};
  for (std::size_t i = 0; i < kReal; ++i) *dst[i] = v[i];
  if (std::abs(p.lat) > 90.0) throw InputError(path, line_no, "field 'lat': outside [-90, 90] deg");
  p.navstat = s[0];
  p.numsats = s[1];
  p.posmode = s[2];
  p.velmode = s[3];
  p.orimode = s[4];
  return p;
}

}  // namespace

std::array<double, 25> OxtsPacket::values() const {
  return {lat, lon, alt, roll, pitch, yaw, vn, ve, vf, vl, vu, ax, ay, az, af, al, au,
          wx, wy, wz, wf, wl, wu, pos_accuracy, vel_accuracy};
}

std::vector<OxtsPacket> read_oxts_tracking(const std::filesystem::path& path) {
  const std::string p = path.string();
  const std::string text = io_detail::read_file(path);
  const auto lines = io_detail::split_lines(text);
  std::vector<OxtsPacket> packets;
  packets.reserve(lines.size());
  for (std::size_t li = 0; li < lines.size(); ++li) {
    if (io_detail::trim(lines[li]).empty()) continue;
    packets.push_back(parse_packet(lines[li], p, li + 1));
  }
  return packets;
}

OxtsSequence read_oxts_raw(const std::filesystem::path& drive_dir) {
  const auto stamps_path = drive_dir / "oxts" / "timestamps.txt";
  const auto stamps = read_kitti_timestamps(stamps_path);
  OxtsSequence seq;
  seq.t = relative_seconds(stamps);
  if (!stamps.empty()) seq.t0_unix = stamps.front().to_seconds();
  seq.packets.reserve(stamps.size());
  for (std::size_t i = 0; i < stamps.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "%010zu.txt", i);
    const auto file = drive_dir / "oxts" / "data" / name;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) {
      throw InputError(file.string(), "missing OXTS packet for timestamp " + std::to_string(i + 1) + " of " +
                                          stamps_path.string());
    }
    const std::string text = io_detail::read_file(file);
    const auto lines = io_detail::split_lines(text);
    std::size_t used = 0;
    for (std::size_t li = 0; li < lines.size(); ++li) {
      if (io_detail::trim(lines[li]).empty()) continue;
      if (used++ > 0) throw InputError(file.string(), li + 1, "more than one OXTS packet in a raw data file");
      seq.packets.push_back(parse_packet(lines[li], file.string(), li + 1));
    }
    if (used == 0) throw InputError(file.string(), "empty OXTS data file");
  }
  // More data files than stamps means the two do not belong together.
  char name[32];
  std::snprintf(name, sizeof(name), "%010zu.txt", stamps.size());
  std::error_code ec;
  if (std::filesystem::exists(drive_dir / "oxts" / "data" / name, ec)) {
    throw InputError(stamps_path.string(), "has " + std::to_string(stamps.size()) +
                                               " stamps but oxts/data has more packet files");
  }
  return seq;
}

void write_oxts_tracking(const std::filesystem::path& path, const std::vector<OxtsPacket>& packets) {
  std::string out;
  for (const OxtsPacket& p : packets) {
    const auto v = p.values();
    io_detail::append_values(out, v.data(), v.size());
    for (int s : {p.navstat, p.numsats, p.posmode, p.velmode, p.orimode}) out += ' ' + std::to_string(s);
    out += '\n';
  }
  io_detail::write_file(path, out);
}

SE3 oxts_to_mercator_pose(const OxtsPacket& p, double scale_lat) {
  // KITTI devkit (convertOxtsToPose / latlonToMercator): a Mercator projection whose scale is
  // the cosine of a reference latitude, so that distances are true near that latitude.
  const double deg = std::numbers::pi / 180.0;
  const double s = std::cos(scale_lat * deg);
  const double x = s * kEarthRadius * p.lon * deg;
  const double y = s * kEarthRadius * std::log(std::tan(std::numbers::pi * (90.0 + p.lat) / 360.0));
  return {SO3::from_rpy(p.roll, p.pitch, p.yaw), Vec3(x, y, p.alt)};
}

std::vector<SE3> oxts_to_poses(const std::vector<OxtsPacket>& packets) {
  std::vector<SE3> poses;
  if (packets.empty()) return poses;
  poses.reserve(packets.size());
  const double scale_lat = packets.front().lat;
  const SE3 T_imu0_mercator = oxts_to_mercator_pose(packets.front(), scale_lat).inverse();
  for (const OxtsPacket& p : packets) poses.push_back(T_imu0_mercator * oxts_to_mercator_pose(p, scale_lat));
  return poses;
}

ImuSample oxts_imu_sample(const OxtsPacket& p, double t) {
  ImuSample s;
  s.t = t;
  s.acc = {p.ax, p.ay, p.az};
  s.gyro = {p.wx, p.wy, p.wz};
  return s;
}

GnssFix oxts_gnss_fix(const OxtsPacket& p, double t) {
  GnssFix f;
  f.t = t;
  f.latitude = p.lat;
  f.longitude = p.lon;
  f.altitude = p.alt;
  if (p.pos_accuracy > 0.0) f.position_std = Vec3::Constant(p.pos_accuracy);
  f.rpy = Vec3(p.roll, p.pitch, p.yaw);
  f.attitude_convention = AttitudeConvention::EnuFlu;
  f.velocity_enu = Vec3(p.ve, p.vn, p.vu);
  return f;
}

}  // namespace liotrack
