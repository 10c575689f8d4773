#include "liotrack/io/sim_layout.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "liotrack/core/errors.hpp"
#include "liotrack/io/coco_json.hpp"
#include "liotrack/io/kitti_calib.hpp"
#include "liotrack/io/pcd.hpp"
#include "liotrack/io/trajectory_io.hpp"
#include "text_io.hpp"

namespace liotrack {

namespace fs = std::filesystem;
using io_detail::format_double;
using io_detail::parse_double;
using io_detail::parse_int;
using io_detail::Where;
using nlohmann::json;

namespace {

/// The data lines of a CSV file with their 1-based numbers; the first line must be `header`.
std::vector<std::pair<std::size_t, std::vector<std::string_view>>> csv_rows(const std::string& text,
                                                                            const std::string& path,
                                                                            std::string_view header,
                                                                            std::size_t columns) {
  std::vector<std::pair<std::size_t, std::vector<std::string_view>>> rows;
  const auto lines = io_detail::split_lines(text);
  if (lines.empty() || io_detail::trim(lines[0]) != header) {
    throw InputError(path, 1, "expected the header '" + std::string(header) + "'");
  }
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const auto line = io_detail::trim(lines[k]);
    if (line.empty()) continue;
    auto tokens = io_detail::split_on(line, ',');
    if (tokens.size() != columns) {
      throw InputError(path, k + 1, "expected " + std::to_string(columns) + " comma-separated values, found " +
                                        std::to_string(tokens.size()));
    }
    rows.emplace_back(k + 1, std::move(tokens));
  }
  return rows;
}

void append_row(std::string& out, const std::vector<std::string>& values) {
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (k) out += ',';
    out += values[k];
  }
  out += '\n';
}

std::string numbered(std::size_t i) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%06zu.pcd", i);
  return buf;
}

constexpr std::string_view kImuHeader = "t,ax,ay,az,gx,gy,gz";
constexpr std::string_view kGnssHeader =
    "t,lat,lon,alt,std_e,std_n,std_u,roll,pitch,yaw,std_roll,std_pitch,std_yaw,convention,ve,vn,vu";
constexpr std::string_view kObjectsHeader =
    "frame,id,class,x,y,z,l,w,h,yaw,score,vx,vy,vz,truncation,occlusion,alpha,x1,y1,x2,y2";

}  // namespace

void write_sim_meta(const fs::path& path, const SimLayoutMeta& m) {
  json j;
  j["name"] = m.name;
  j["scene"] = m.scene;
  j["seed"] = m.seed;
  j["num_frames"] = m.num_frames;
  j["lidar_rate"] = m.lidar_rate;
  j["imu_rate"] = m.imu_rate;
  j["gnss_rate"] = m.gnss_rate;
  j["lidar_model"] = m.lidar_model;
  j["has_detections"] = m.has_detections;
  j["has_detections_2d"] = m.has_detections_2d;
  j["has_camera"] = m.has_camera;
  j["image_width"] = m.image_width;
  j["image_height"] = m.image_height;
  json config = json::object();
  for (const auto& [k, v] : m.config) config[k] = v;
  j["config"] = config;
  io_detail::write_file(path, j.dump(2) + "\n");
}

SimLayoutMeta read_sim_meta(const fs::path& path) {
  const std::string p = path.string();
  const std::string text = io_detail::read_file(path);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    // Line of the byte offset of the error.
    const auto upto = text.substr(0, std::min<std::size_t>(e.byte, text.size()));
    throw InputError(p, static_cast<std::size_t>(std::count(upto.begin(), upto.end(), '\n')) + 1,
                     std::string("invalid JSON: ") + e.what());
  } catch (const json::exception& e) {
    throw InputError(p, std::string("invalid JSON: ") + e.what());
  }
  auto get = [&](const char* key, auto& out) {
    if (!j.contains(key)) throw InputError(p, std::string("missing field '") + key + "'");
    try {
      j.at(key).get_to(out);
    } catch (const json::exception&) {
      throw InputError(p, std::string("field '") + key + "' has the wrong type");
    }
  };
  SimLayoutMeta m;
  get("name", m.name);
  get("scene", m.scene);
  get("seed", m.seed);
  // Read signed: a negative count would wrap around as an unsigned one.
  long long num_frames = 0;
  get("num_frames", num_frames);
  if (num_frames < 0) throw InputError(p, "field 'num_frames': " + std::to_string(num_frames) + " is negative");
  m.num_frames = static_cast<std::size_t>(num_frames);
  get("lidar_rate", m.lidar_rate);
  get("imu_rate", m.imu_rate);
  get("gnss_rate", m.gnss_rate);
  get("lidar_model", m.lidar_model);
  get("has_detections", m.has_detections);
  get("has_detections_2d", m.has_detections_2d);
  get("has_camera", m.has_camera);
  get("image_width", m.image_width);
  get("image_height", m.image_height);
  if (!(m.lidar_rate > 0.0) || !std::isfinite(m.lidar_rate)) throw InputError(p, "field 'lidar_rate' must be positive");
  if (j.contains("config") && j["config"].is_object()) {
    for (const auto& [k, v] : j["config"].items()) m.config.emplace_back(k, v.is_string() ? v.get<std::string>() : v.dump());
  }
  return m;
}

void write_imu_csv(const fs::path& path, const std::vector<ImuSample>& samples) {
  std::string out(kImuHeader);
  out += '\n';
  for (const auto& s : samples) {
    append_row(out, {format_double(s.t), format_double(s.acc.x()), format_double(s.acc.y()), format_double(s.acc.z()),
                     format_double(s.gyro.x()), format_double(s.gyro.y()), format_double(s.gyro.z())});
  }
  io_detail::write_file(path, out);
}

std::vector<ImuSample> read_imu_csv(const fs::path& path) {
  const std::string p = path.string();
  static const char* kFields[] = {"t", "ax", "ay", "az", "gx", "gy", "gz"};
  std::vector<ImuSample> out;
  const std::string text = io_detail::read_file(path);  // the rows are views into it
  for (const auto& [line, tok] : csv_rows(text, p, kImuHeader, 7)) {
    const Where w{p, line};
    double v[7];
    for (int k = 0; k < 7; ++k) v[k] = parse_double(tok[static_cast<std::size_t>(k)], w, kFields[k]);
    if (!out.empty() && !(v[0] > out.back().t)) throw InputError(p, line, "field 't': time does not increase");
    out.push_back({v[0], Vec3(v[1], v[2], v[3]), Vec3(v[4], v[5], v[6])});
  }
  return out;
}

void write_gnss_csv(const fs::path& path, const std::vector<GnssFix>& fixes) {
  std::string out(kGnssHeader);
  out += '\n';
  for (const auto& f : fixes) {
    const Vec3 rpy = f.rpy.value_or(Vec3::Constant(std::nan("")));
    const Vec3 v = f.velocity_enu.value_or(Vec3::Constant(std::nan("")));
    append_row(out, {format_double(f.t), format_double(f.latitude), format_double(f.longitude), format_double(f.altitude),
                     format_double(f.position_std.x()), format_double(f.position_std.y()),
                     format_double(f.position_std.z()), f.rpy ? format_double(rpy.x()) : "",
                     f.rpy ? format_double(rpy.y()) : "", f.rpy ? format_double(rpy.z()) : "",
                     format_double(f.rpy_std.x()), format_double(f.rpy_std.y()), format_double(f.rpy_std.z()),
                     f.attitude_convention == AttitudeConvention::NedFrd ? "ned" : "enu",
                     f.velocity_enu ? format_double(v.x()) : "", f.velocity_enu ? format_double(v.y()) : "",
                     f.velocity_enu ? format_double(v.z()) : ""});
  }
  io_detail::write_file(path, out);
}

std::vector<GnssFix> read_gnss_csv(const fs::path& path) {
  const std::string p = path.string();
  const auto fields = io_detail::split_on(kGnssHeader, ',');
  std::vector<GnssFix> out;
  const std::string text = io_detail::read_file(path);
  for (const auto& [line, tok] : csv_rows(text, p, kGnssHeader, 17)) {
    const Where w{p, line};
    auto num = [&](std::size_t k) { return parse_double(tok[k], w, fields[k]); };
    auto optional3 = [&](std::size_t k) -> std::optional<Vec3> {
      if (tok[k].empty() && tok[k + 1].empty() && tok[k + 2].empty()) return std::nullopt;
      return Vec3(num(k), num(k + 1), num(k + 2));
    };
    GnssFix f;
    f.t = num(0);
    f.latitude = num(1);
    f.longitude = num(2);
    f.altitude = num(3);
    if (std::abs(f.latitude) > 90.0) throw InputError(p, line, "field 'lat': outside [-90, 90] deg");
    if (std::abs(f.longitude) > 180.0) throw InputError(p, line, "field 'lon': outside [-180, 180] deg");
    f.position_std = Vec3(num(4), num(5), num(6));
    f.rpy = optional3(7);
    f.rpy_std = Vec3(num(10), num(11), num(12));
    if (tok[13] == "ned") {
      f.attitude_convention = AttitudeConvention::NedFrd;
    } else if (tok[13] == "enu") {
      f.attitude_convention = AttitudeConvention::EnuFlu;
    } else {
      throw InputError(p, line, "field 'convention': expected 'enu' or 'ned'");
    }
    f.velocity_enu = optional3(14);
    if (!out.empty() && !(f.t > out.back().t)) throw InputError(p, line, "field 't': time does not increase");
    out.push_back(f);
  }
  return out;
}

void write_objects_csv(const fs::path& path, const std::vector<Object3D>& objects) {
  std::string out(kObjectsHeader);
  out += '\n';
  for (const auto& o : objects) {
    const auto& b = o.box;
    std::vector<std::string> row{std::to_string(o.frame), std::to_string(o.id), std::string(to_string(o.cls)),
                                 format_double(b.center.x()), format_double(b.center.y()), format_double(b.center.z()),
                                 format_double(b.size.x()), format_double(b.size.y()), format_double(b.size.z()),
                                 format_double(b.yaw), format_double(o.score), format_double(o.velocity.x()),
                                 format_double(o.velocity.y()), format_double(o.velocity.z()),
                                 format_double(o.truncation), std::to_string(o.occlusion), format_double(o.alpha)};
    for (const double v : {o.image_box ? o.image_box->x1 : 0.0, o.image_box ? o.image_box->y1 : 0.0,
                           o.image_box ? o.image_box->x2 : 0.0, o.image_box ? o.image_box->y2 : 0.0}) {
      row.push_back(o.image_box ? format_double(v) : "");
    }
    append_row(out, row);
  }
  io_detail::write_file(path, out);
}

std::vector<Object3D> read_objects_csv(const fs::path& path) {
  const std::string p = path.string();
  const auto fields = io_detail::split_on(kObjectsHeader, ',');
  std::vector<Object3D> out;
  const std::string text = io_detail::read_file(path);
  for (const auto& [line, tok] : csv_rows(text, p, kObjectsHeader, 21)) {
    const Where w{p, line};
    auto num = [&](std::size_t k) { return parse_double(tok[k], w, fields[k]); };
    Object3D o;
    o.frame = io_detail::parse_frame_index(tok[0], w);
    o.id = static_cast<int>(parse_int(tok[1], w, "id"));
    const auto cls = class_from_string(tok[2]);
    if (!cls) throw InputError(p, line, "field 'class': unknown class '" + std::string(tok[2]) + "'");
    o.cls = *cls;
    o.box.center = Vec3(num(3), num(4), num(5));
    o.box.size = Vec3(num(6), num(7), num(8));
    if ((o.box.size.array() < 0.0).any()) throw InputError(p, line, "field 'l': box size must be >= 0");
    o.box.yaw = num(9);
    o.score = num(10);
    o.velocity = Vec3(num(11), num(12), num(13));
    o.truncation = num(14);
    o.occlusion = static_cast<int>(parse_int(tok[15], w, "occlusion"));
    o.alpha = num(16);
    if (!(tok[17].empty() && tok[18].empty() && tok[19].empty() && tok[20].empty())) {
      o.image_box = Box2{num(17), num(18), num(19), num(20)};
    }
    out.push_back(o);
  }
  return out;
}

SimLayoutDataset::SimLayoutDataset(const fs::path& dir, const WarningSink& warnings) : dir_(dir), warnings_(warnings) {
  meta_ = read_sim_meta(dir / "meta.json");
  stamps_ = read_times(dir / "times.txt");
  if (stamps_.size() != meta_.num_frames) {
    throw InputError((dir / "times.txt").string(), "has " + std::to_string(stamps_.size()) +
                                                       " stamps, meta.json says num_frames = " +
                                                       std::to_string(meta_.num_frames));
  }
  const KittiCalib calib = read_kitti_calib(dir / "calib.txt");
  calibration_.T_lidar_imu = calib.T_lidar_imu();
  if (meta_.has_camera) calibration_ = to_calibration(calib, meta_.image_width, meta_.image_height);
  if (!meta_.has_camera) calibration_.camera.reset();
  info_.name = meta_.name;
  info_.num_frames = meta_.num_frames;
  info_.lidar_rate = meta_.lidar_rate;
  info_.has_imu = meta_.imu_rate > 0.0;
  info_.has_gnss = meta_.gnss_rate > 0.0;
  info_.has_detections = meta_.has_detections;
  info_.has_detections_2d = meta_.has_detections_2d;
  info_.has_point_labels = true;
  if (info_.has_imu) imu_ = read_imu_csv(dir / "imu.csv");
  if (info_.has_gnss) gnss_ = read_gnss_csv(dir / "gnss.csv");
  const std::size_t n = meta_.num_frames;
  poses_.assign(n, std::nullopt);
  if (io_detail::is_file(dir / "gt" / "poses_lidar.tum")) {
    const Trajectory gt = read_tum(dir / "gt" / "poses_lidar.tum");
    info_.has_gt_poses = true;
    std::size_t matched = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const auto pose = gt.at(stamps_[i]);
      if (pose) {
        poses_[i] = *pose;
        ++matched;
      }
    }
    if (matched < n) warn(warnings, (dir / "gt" / "poses_lidar.tum").string() + ": " + std::to_string(n - matched) +
                                        " frame stamps outside the trajectory; those frames have no pose");
  }
  auto by_frame = [&](const std::vector<Object3D>& objects, const fs::path& file) {
    std::vector<std::vector<Object3D>> out(n);
    std::size_t skipped = 0;
    for (const auto& o : objects) {
      if (static_cast<std::size_t>(o.frame) >= n) {
        ++skipped;
        continue;
      }
      out[static_cast<std::size_t>(o.frame)].push_back(o);
    }
    if (skipped > 0) warn(warnings, file.string() + ": " + std::to_string(skipped) + " objects of frames >= num_frames skipped");
    return out;
  };
  if (io_detail::is_file(dir / "gt" / "objects_lidar.csv")) {
    info_.has_gt_objects = true;
    objects_ = by_frame(read_objects_csv(dir / "gt" / "objects_lidar.csv"), dir / "gt" / "objects_lidar.csv");
  } else {
    objects_.assign(n, {});
  }
  detections_.assign(n, {});
  if (meta_.has_detections) {
    detections_ = by_frame(read_objects_csv(dir / "detections_lidar.csv"), dir / "detections_lidar.csv");
  }
  detections_2d_.assign(n, {});
  if (meta_.has_detections_2d) {
    CocoReadOptions opt;
    opt.image_width = meta_.image_width;
    opt.image_height = meta_.image_height;
    const fs::path file = dir / "detections_2d.json";
    for (const auto& d : boxes_within_frames(read_coco_detections(file, opt, warnings), n, file.string(), warnings)) {
      detections_2d_[static_cast<std::size_t>(d.image_id)].push_back(d);
    }
  }
}

Frame SimLayoutDataset::frame(std::size_t i) const {
  if (i >= info_.num_frames) {
    throw std::out_of_range("SimLayoutDataset::frame: index " + std::to_string(i) + " >= " +
                            std::to_string(info_.num_frames));
  }
  Frame f;
  f.index = i;
  f.stamp = stamps_[i];
  f.cloud = read_pcd(dir_ / "velodyne" / numbered(i), PcdReadOptions{}, warnings_);
  const double t_prev = i == 0 ? -1e300 : stamps_[i - 1];
  for (const auto& s : imu_) {
    if (s.t > t_prev && s.t <= f.stamp) f.imu.push_back(s);
  }
  for (const auto& g : gnss_) {
    if (g.t > t_prev && g.t <= f.stamp) f.gnss.push_back(g);
  }
  f.T_world_lidar_gt = poses_[i];
  f.objects_gt = objects_[i];
  f.detections = detections_[i];
  f.detections_2d = detections_2d_[i];
  return f;
}

}  // namespace liotrack
