#include "liotrack/io/kitti_dataset.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "liotrack/core/errors.hpp"
#include "liotrack/io/kitti_detections.hpp"
#include "liotrack/io/kitti_label.hpp"
#include "liotrack/io/timestamps.hpp"
#include "text_io.hpp"

namespace liotrack {

namespace fs = std::filesystem;

namespace {

bool is_dir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

std::string numbered(std::size_t i, int digits, const char* ext) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%0*zu%s", digits, i, ext);
  return buf;
}

// Number of consecutive files 0, 1, 2, ... named with `digits` digits.
std::size_t count_numbered(const fs::path& dir, int digits, const char* ext) {
  std::size_t n = 0;
  while (io_detail::is_file(dir / numbered(n, digits, ext))) ++n;
  return n;
}

// A packet far from the one before it (more than kMaxOxtsStep in one frame: 100 m/s at 10 Hz)
// is a GPS jump, not motion: reported once per file, with the first one's packet number and
// the count. The poses are kept as they are (they are the reference).
void warn_oxts_jumps(const fs::path& file, const std::vector<SE3>& T_world_imu, const WarningSink& warnings) {
  constexpr double kMaxOxtsStep = 10.0;  // m
  std::size_t count = 0;
  std::size_t first = 0;
  double first_step = 0.0;
  for (std::size_t i = 1; i < T_world_imu.size(); ++i) {
    const double step = (T_world_imu[i].translation() - T_world_imu[i - 1].translation()).norm();
    if (step > kMaxOxtsStep) {
      if (count++ == 0) {
        first = i;
        first_step = step;
      }
    }
  }
  if (count > 0) {
    warn(warnings, file.string() + ": packet " + std::to_string(first) + " (0-based) lies " +
                       std::to_string(static_cast<long long>(std::round(first_step))) + " m from the one before it (" +
                       std::to_string(count) + " steps of more than 10 m in one frame): a GPS jump? The "
                       "ground-truth poses there are wrong");
  }
}

PointCloud load_sweep(const fs::path& file, bool drop_origin, bool derive_time, const KittiSweepConfig& sweep,
                      const WarningSink& warnings) {
  PointCloud cloud = read_kitti_bin(file, warnings);
  if (derive_time) derive_kitti_time_ring(cloud, sweep);  // before dropping: it uses the point order
  if (drop_origin) {
    std::vector<std::size_t> keep;
    keep.reserve(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      if (!cloud.points[i].isZero(0.0)) keep.push_back(i);
    }
    if (keep.size() != cloud.size()) cloud = cloud.select(keep);
  }
  return cloud;
}

void check_classes(const std::vector<std::string>& classes) {
  for (const std::string& c : classes) {
    if (c != "Car" && c != "Pedestrian" && c != "Cyclist") {
      throw ConfigError("classes", "'" + c + "' has no PointRCNN detections (Car, Pedestrian, Cyclist)");
    }
  }
}

}  // namespace

std::string kitti_raw_drive(const std::string& sequence) {
  // Each tracking sequence is its whole raw drive (frame i = raw frame i); README of the data.
  static const std::pair<const char*, const char*> kDrives[] = {
      {"0000", "2011_09_26/2011_09_26_drive_0005_sync"}, {"0002", "2011_09_26/2011_09_26_drive_0011_sync"},
      {"0003", "2011_09_26/2011_09_26_drive_0013_sync"}, {"0004", "2011_09_26/2011_09_26_drive_0014_sync"},
      {"0005", "2011_09_26/2011_09_26_drive_0015_sync"}, {"0007", "2011_09_26/2011_09_26_drive_0022_sync"},
      {"0009", "2011_09_26/2011_09_26_drive_0036_sync"}, {"0011", "2011_09_26/2011_09_26_drive_0059_sync"},
      {"0017", "2011_09_28/2011_09_28_drive_0043_sync"}, {"0020", "2011_10_03/2011_10_03_drive_0047_sync"}};
  for (const auto& [seq, drive] : kDrives)
    if (sequence == seq) return drive;
  return {};
}

void KittiDatasetConfig::validate() const {
  require(!split.empty(), "split", "must name a folder (training|testing)");
  check_classes(classes);
  require(frame_period > 0.0, "frame_period", "must be > 0 s");
  sweep.validate();
}

KittiTrackingDataset::KittiTrackingDataset(const fs::path& root, const std::string& sequence,
                                           const KittiDatasetConfig& config, WarningSink warnings)
    : config_(config), warnings_(std::move(warnings)) {
  config_.validate();
  const fs::path split = root / config_.split;
  if (!is_dir(split)) throw InputError(split.string(), "no such folder (KITTI tracking root + split)");
  info_.name = "kitti-tracking/" + sequence;
  info_.lidar_rate = 1.0 / config_.frame_period;

  kitti_calib_ = read_kitti_calib(split / "calib" / (sequence + ".txt"));
  calibration_ = to_calibration(kitti_calib_);
  const Camera& camera = *calibration_.camera;

  std::size_t n_oxts = 0;
  const fs::path oxts = split / "oxts" / (sequence + ".txt");
  if (io_detail::is_file(oxts)) {
    oxts_ = read_oxts_tracking(oxts);
    T_world_imu_ = oxts_to_poses(oxts_);
    n_oxts = oxts_.size();
    info_.has_imu = info_.has_gnss = info_.has_gt_poses = n_oxts > 0;
    warn_oxts_jumps(oxts, T_world_imu_, warnings_);
  }
  if (n_oxts == 0) {
    warn(warnings_, oxts.string() + ": " + (io_detail::is_file(oxts) ? "no packets" : "missing") +
                        ": no IMU, GNSS or ground-truth poses for sequence " + sequence);
  }
  std::size_t n_sweeps = 0;
  velodyne_dir_ = split / "velodyne" / sequence;
  info_.has_lidar = is_dir(velodyne_dir_);
  if (info_.has_lidar) n_sweeps = count_numbered(velodyne_dir_, 6, ".bin");

  std::size_t n_labels = 0;
  if (const fs::path lab = split / "label_02" / (sequence + ".txt"); io_detail::is_file(lab)) {
    labels_ = kitti_labels_by_frame(read_kitti_labels(lab), camera);
    n_labels = labels_.size();
    info_.has_gt_objects = true;
  }
  if (config_.detections == KittiDetectionSource::PointRcnn) {
    std::vector<Object3D> all;
    for (const std::string& cls : config_.classes) {
      const fs::path file = root / "detections" / ("pointrcnn_" + cls) / (sequence + ".txt");
      if (!io_detail::is_file(file)) throw InputError(file.string(), "missing detection file (detections = pointrcnn)");
      const auto dets = read_kitti_detections(file, camera);
      // The folder names the class; a code of another class is kept as it says, and reported.
      const auto folder_cls = class_from_string(cls);
      const auto other = std::count_if(dets.begin(), dets.end(), [&](const Object3D& o) { return o.cls != folder_cls; });
      if (other > 0) {
        warn(warnings_, file.string() + ": " + std::to_string(other) + " of " + std::to_string(dets.size()) +
                            " detections carry the type code of another class than " + cls + " (kept as coded)");
      }
      all.insert(all.end(), dets.begin(), dets.end());
    }
    detections_ = group_by_frame(all);
    info_.has_detections = true;
  }

  // Frame count: the OXTS packets (one a frame) or else the sweeps or labels.
  std::size_t n = n_oxts > 0 ? n_oxts : (n_sweeps > 0 ? n_sweeps : n_labels);
  if (info_.has_lidar && n_sweeps != n) {
    // The sweeps are counted from 000000.bin on: name the first one missing.
    const std::string missing = n_sweeps < n ? " (" + (velodyne_dir_ / numbered(n_sweeps, 6, ".bin")).string() + " is missing)" : "";
    warn(warnings_, info_.name + ": " + std::to_string(n_sweeps) + " sweeps for " + std::to_string(n) +
                        " frames" + missing + "; using the first " + std::to_string(std::min(n, n_sweeps)));
    n = std::min(n, n_sweeps);
  }
  if (n_labels > n && n > 0) {
    warn(warnings_, (split / "label_02" / (sequence + ".txt")).string() + ": labels up to frame " +
                        std::to_string(n_labels - 1) + ", but the sequence has " + std::to_string(n) +
                        " frames: the later ones are not used");
  }
  if (detections_.size() > n && n > 0) {
    warn(warnings_, info_.name + ": detections up to frame " + std::to_string(detections_.size() - 1) +
                        ", but the sequence has " + std::to_string(n) + " frames: the later ones are not used");
  }
  if (config_.max_frames > 0) n = std::min(n, config_.max_frames);
  info_.num_frames = n;
  if (n == 0) throw InputError(split.string(), "sequence " + sequence + " has no OXTS, sweeps or labels");
  if (config_.timestamps != KittiTimestamps::Period) {
    const std::string drive = kitti_raw_drive(sequence);
    const fs::path ts = root / "raw" / drive / "oxts" / "timestamps.txt";
    if (!drive.empty() && io_detail::is_file(ts)) {
      const auto t = read_kitti_timestamps(ts);
      const bool scanner = config_.timestamps == KittiTimestamps::Scanner;
      if (t.size() < n) {
        throw InputError(ts.string(), "has " + std::to_string(t.size()) + " stamps for " + std::to_string(n) +
                                          " frames of sequence " + sequence);
      }
      if (scanner && t.size() < 2) throw InputError(ts.string(), "scanner stamps need at least 2 stamps");
      std::vector<double> packets;
      for (const auto& ti : t) packets.push_back(ti.seconds_since(t[0]));
      // The stamps in use must increase: the frames' (raw), every packet's (scanner).
      const std::size_t checked = scanner ? packets.size() : n;
      for (std::size_t i = 1; i < checked; ++i) {
        if (!(packets[i] > packets[i - 1])) throw InputError(ts.string(), i + 1, "stamps must increase");
      }
      if (!scanner) {
        stamps_.assign(packets.begin(), packets.begin() + static_cast<std::ptrdiff_t>(n));
      } else {
        // The line through every stamp of the drive, so that --frames does not move it.
        stamps_ = steady_stamps(packets, n);
        packet_stamps_ = std::move(packets);
      }
      return;
    }
    warn(warnings_, info_.name + ": no raw drive for the timestamps (" + ts.string() + "); frame i is stamped i * " +
                        std::to_string(config_.frame_period) + " s");
    return;
  }
  warn(warnings_, info_.name + ": the KITTI tracking layout has no timestamps; frame i is stamped i * " +
                      std::to_string(config_.frame_period) + " s");
}

std::vector<double> steady_stamps(const std::vector<double>& stamps, std::size_t count) {
  const std::size_t n = stamps.size();
  if (n < 2) throw std::invalid_argument("steady_stamps: needs at least two stamps");
  // Centred sums keep the fit exact in double for stamps of any offset.
  const double mean_i = 0.5 * static_cast<double>(n - 1);
  double mean_t = 0.0;
  for (double t : stamps) mean_t += t;
  mean_t /= static_cast<double>(n);
  double sxy = 0.0;
  double sxx = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double di = static_cast<double>(i) - mean_i;
    sxy += di * (stamps[i] - mean_t);
    sxx += di * di;
  }
  const double b = sxy / sxx;
  std::vector<double> out(count);
  for (std::size_t i = 0; i < count; ++i) out[i] = mean_t + b * (static_cast<double>(i) - mean_i);
  return out;
}

Frame KittiTrackingDataset::frame(std::size_t i) const {
  if (i >= info_.num_frames) {
    throw std::out_of_range("KittiTrackingDataset::frame: " + std::to_string(i) + " >= " +
                            std::to_string(info_.num_frames));
  }
  Frame f;
  f.index = i;
  f.stamp = stamps_.empty() ? static_cast<double>(i) * config_.frame_period : stamps_[i];
  if (info_.has_lidar) {
    f.cloud = load_sweep(velodyne_dir_ / numbered(i, 6, ".bin"), config_.drop_origin_points,
                         config_.derive_point_time, config_.sweep, warnings_);
  }
  if (!packet_stamps_.empty()) {
    // Scanner stamps: the packets whose stamps fall in (previous frame stamp, this stamp].
    const auto end = packet_stamps_.begin() + static_cast<std::ptrdiff_t>(std::min(oxts_.size(), packet_stamps_.size()));
    const auto first = i == 0 ? packet_stamps_.begin() : std::upper_bound(packet_stamps_.begin(), end, stamps_[i - 1]);
    const auto last = std::upper_bound(packet_stamps_.begin(), end, f.stamp);
    for (auto it = first; it < last; ++it) {
      const auto j = static_cast<std::size_t>(it - packet_stamps_.begin());
      f.imu.push_back(oxts_imu_sample(oxts_[j], *it));
      f.gnss.push_back(oxts_gnss_fix(oxts_[j], *it));
    }
  } else if (i < oxts_.size()) {
    f.imu.push_back(oxts_imu_sample(oxts_[i], f.stamp));
    f.gnss.push_back(oxts_gnss_fix(oxts_[i], f.stamp));
  }
  if (i < oxts_.size()) f.T_world_lidar_gt = T_world_imu_[i] * calibration_.T_lidar_imu.inverse();
  if (i < labels_.size()) f.objects_gt = labels_[i];
  if (i < detections_.size()) f.detections = detections_[i];
  return f;
}

void KittiRawConfig::validate() const {
  require(!calib_file.empty(), "calib_file", "is required (a KITTI tracking/object calibration file)");
  require(max_gap > 0.0, "max_gap", "must be > 0 s");
  sweep.validate();
}

KittiRawDataset::KittiRawDataset(const fs::path& drive_dir, const KittiRawConfig& config, WarningSink warnings)
    : config_(config), warnings_(std::move(warnings)) {
  config_.validate();
  info_.name = "kitti-raw/" + drive_dir.filename().string();
  const KittiCalib kc = read_kitti_calib(config_.calib_file);
  calibration_ = to_calibration(kc);

  oxts_ = read_oxts_raw(drive_dir);
  t0_unix_ = oxts_.t0_unix;
  T_world_imu_ = oxts_to_poses(oxts_.packets);
  warn_oxts_jumps(drive_dir / "oxts" / "data", T_world_imu_, warnings_);
  stamps_ = oxts_.t;
  if (oxts_.packets.empty()) throw InputError((drive_dir / "oxts" / "timestamps.txt").string(), "no OXTS stamps");
  info_.has_imu = info_.has_gnss = info_.has_gt_poses = true;

  if (const fs::path vt = drive_dir / "velodyne_points" / "timestamps.txt"; io_detail::is_file(vt)) {
    const auto velo = read_kitti_timestamps(vt);
    if (velo.size() != stamps_.size()) {
      throw InputError(vt.string(), "has " + std::to_string(velo.size()) + " stamps but oxts/timestamps.txt has " +
                                        std::to_string(stamps_.size()));
    }
    const auto oxts_t0 = read_kitti_timestamps(drive_dir / "oxts" / "timestamps.txt").front();
    for (std::size_t i = 0; i < velo.size(); ++i) stamps_[i] = velo[i].seconds_since(oxts_t0);
  }

  velodyne_dir_ = config_.velodyne_dir.empty() ? drive_dir / "velodyne_points" / "data" : fs::path(config_.velodyne_dir);
  std::size_t n_sweeps = 0;
  if (is_dir(velodyne_dir_)) {
    n_sweeps = count_numbered(velodyne_dir_, 10, ".bin");
    ten_digit_names_ = n_sweeps > 0;
    if (n_sweeps == 0) n_sweeps = count_numbered(velodyne_dir_, 6, ".bin");
  } else if (!config_.velodyne_dir.empty()) {
    throw InputError(velodyne_dir_.string(), "no such folder (velodyne_dir)");
  }
  info_.has_lidar = n_sweeps > 0;

  if (!config_.label_file.empty()) {
    labels_ = kitti_labels_by_frame(read_kitti_labels(config_.label_file), *calibration_.camera);
    info_.has_gt_objects = true;
  }

  std::size_t n = stamps_.size();
  if (info_.has_lidar && n_sweeps != n) {
    warn(warnings_, info_.name + ": " + std::to_string(n_sweeps) + " sweeps for " + std::to_string(n) +
                        " OXTS frames; using the first " + std::to_string(std::min(n, n_sweeps)));
    n = std::min(n, n_sweeps);
  }
  if (config_.max_frames > 0) n = std::min(n, config_.max_frames);
  info_.num_frames = n;
  for (std::size_t i = 1; i < n; ++i) {
    const double dt = stamps_[i] - stamps_[i - 1];
    if (dt > config_.max_gap) {
      warn(warnings_, info_.name + ": gap of " + std::to_string(dt) + " s between frames " + std::to_string(i - 1) +
                          " and " + std::to_string(i) + " (max_gap " + std::to_string(config_.max_gap) + " s)");
    }
  }
  if (n > 1) info_.lidar_rate = static_cast<double>(n - 1) / (stamps_[n - 1] - stamps_[0]);
}

fs::path KittiRawDataset::sweep_path(std::size_t i) const {
  return velodyne_dir_ / numbered(i, ten_digit_names_ ? 10 : 6, ".bin");
}

Frame KittiRawDataset::frame(std::size_t i) const {
  if (i >= info_.num_frames) {
    throw std::out_of_range("KittiRawDataset::frame: " + std::to_string(i) + " >= " + std::to_string(info_.num_frames));
  }
  Frame f;
  f.index = i;
  f.stamp = stamps_[i];
  if (info_.has_lidar) {
    f.cloud = load_sweep(sweep_path(i), config_.drop_origin_points, config_.derive_point_time, config_.sweep,
                         warnings_);
  }
  // The OXTS packets with previous stamp < t <= stamp (one a frame when the stamps are OXTS's).
  const auto first = i == 0 ? oxts_.t.begin() : std::upper_bound(oxts_.t.begin(), oxts_.t.end(), stamps_[i - 1]);
  const auto last = std::upper_bound(oxts_.t.begin(), oxts_.t.end(), stamps_[i]);
  for (auto it = first; it < last; ++it) {
    const auto k = static_cast<std::size_t>(it - oxts_.t.begin());
    f.imu.push_back(oxts_imu_sample(oxts_.packets[k], oxts_.t[k]));
    f.gnss.push_back(oxts_gnss_fix(oxts_.packets[k], oxts_.t[k]));
  }
  // The pose of packet i: raw frame i (the sync data pairs sweep i with packet i).
  f.T_world_lidar_gt = T_world_imu_[i] * calibration_.T_lidar_imu.inverse();
  if (i < labels_.size()) f.objects_gt = labels_[i];
  return f;
}

}  // namespace liotrack
