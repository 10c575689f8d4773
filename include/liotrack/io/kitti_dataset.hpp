#pragma once
// KITTI as a Dataset: the tracking benchmark layout (KittiTrackingDataset) and a raw drive
// (KittiRawDataset). Frame i is frame i of the sequence (tracking) or drive (raw).
//
// Every frame carries: the sweep (LiDAR frame; when the data has sweeps), the OXTS packet of
// the frame as one IMU sample and one GNSS fix (stamped at the frame), the ground-truth pose
// T_world_lidar = T_world_imu(OXTS, devkit conversion, world = first IMU pose) * T_imu_lidar,
// the labels as objects_gt in the LiDAR frame (DontCare kept with cls DontCare and its image
// box) and, when asked, the PointRCNN detections in the LiDAR frame.

#include <filesystem>
#include <string>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/core/warnings.hpp"
#include "liotrack/io/dataset.hpp"
#include "liotrack/io/kitti_calib.hpp"
#include "liotrack/io/kitti_oxts.hpp"
#include "liotrack/io/kitti_velodyne.hpp"

namespace liotrack {

enum class KittiDetectionSource : std::uint8_t { None, PointRcnn };
inline constexpr EnumNames<KittiDetectionSource, 2> kKittiDetectionSourceNames{
    {{KittiDetectionSource::None, "none"}, {KittiDetectionSource::PointRcnn, "pointrcnn"}}};

/// Frame stamps of the tracking layout, which has none:
/// - Period: i * frame_period;
/// - Raw: the packet stamps of the sequence's raw drive (<root>/raw/<date>/<drive>_sync/oxts/
///   timestamps.txt, the sequence-to-drive table of the data README);
/// - Scanner: the sweeps at the scanner's steady rate, a least-squares line a + b i through
///   every packet stamp of the raw drive, and the IMU samples and GNSS fixes at their own
///   packet stamps, each in the frame whose interval (previous stamp, stamp] holds it (0, 1 or
///   2 a frame). The sync packets are 100 Hz packets picked for the sweeps (steps of 0.100 or
///   0.110 s around the scanner's 0.1033 s on 0000), so their stamps sit on a 10 ms grid off
///   the sweep times; the line is within 7.7 ms of every packet on 0000 (docs/kitti.md). A fix
///   that lands after its sweep's stamp comes ~0.1 s before the next one, beyond the
///   odometry's default gnss_max_time_offset (0.05 s): use Raw for LIO + GNSS.
/// Raw and Scanner fall back to the period, with a warning, when the raw drive is absent. The
/// ground-truth pose of frame i is packet i's in every mode (the KITTI devkit's pairing).
enum class KittiTimestamps : std::uint8_t { Period, Raw, Scanner };
inline constexpr EnumNames<KittiTimestamps, 3> kKittiTimestampsNames{
    {{KittiTimestamps::Period, "period"}, {KittiTimestamps::Raw, "raw"}, {KittiTimestamps::Scanner, "scanner"}}};

/// The least-squares line a + b i through stamps t_i (i = 0..n-1), sampled at i = 0..count-1.
/// Precondition: stamps.size() >= 2.
[[nodiscard]] std::vector<double> steady_stamps(const std::vector<double>& stamps, std::size_t count);

struct KittiDatasetConfig {
  std::string split = "training";                     ///< folder under the tracking root
  KittiDetectionSource detections = KittiDetectionSource::None;
  std::vector<std::string> classes{"Car", "Pedestrian", "Cyclist"};  ///< detection files to load
  bool derive_point_time = false;  ///< fill cloud.time and cloud.ring (derive_kitti_time_ring);
                                   ///< off: KITTI sweeps are already motion-compensated
  bool drop_origin_points = true;  ///< drop the all-zero records (one ends every KITTI sweep)
  std::size_t max_frames = 0;      ///< 0 = all
  double frame_period = 0.1;       ///< s, stamp spacing (the tracking layout has no timestamps)
  KittiTimestamps timestamps = KittiTimestamps::Period;  ///< see KittiTimestamps
  KittiSweepConfig sweep;

  template <class V>
  void fields(V& v) {
    v("split", split, "folder under the tracking root (training|testing)");
    v("detections", detections, "none|pointrcnn", kKittiDetectionSourceNames);
    v("classes", classes, "detection classes to load (Car, Pedestrian, Cyclist)");
    v("derive_point_time", derive_point_time, "derive per-point time and ring");
    v("drop_origin_points", drop_origin_points, "drop points at the origin");
    v("max_frames", max_frames, "frames to use, 0 = all");
    v("frame_period", frame_period, "s, spacing of the frame stamps");
    v("timestamps", timestamps,
      "period|raw|scanner (raw: the raw drive's OXTS packet stamps; scanner: sweeps at the scanner's steady rate "
      "fitted to them, IMU and GNSS at the packet stamps)",
      kKittiTimestampsNames);
    v("sweep", sweep, "scan pattern for the derived time");
  }
  void validate() const;
};

class KittiTrackingDataset : public Dataset {
 public:
  /// `root` holds <split>/{velodyne,label_02,calib,oxts} and detections/; `sequence` e.g. "0000".
  /// calib/<seq>.txt is required (InputError when missing); the other parts are optional and
  /// set the DatasetInfo flags. The missing timestamps are reported once through `warnings`.
  KittiTrackingDataset(const std::filesystem::path& root, const std::string& sequence,
                       const KittiDatasetConfig& config = {}, WarningSink warnings = {});

  [[nodiscard]] const DatasetInfo& info() const override { return info_; }
  [[nodiscard]] const Calibration& calibration() const override { return calibration_; }
  /// std::out_of_range for i >= size(); InputError when a sweep cannot be read.
  [[nodiscard]] Frame frame(std::size_t i) const override;

  [[nodiscard]] const KittiCalib& kitti_calib() const { return kitti_calib_; }
  [[nodiscard]] const std::vector<OxtsPacket>& oxts() const { return oxts_; }
  /// T_world_imu of every frame (empty without OXTS).
  [[nodiscard]] const std::vector<SE3>& imu_poses() const { return T_world_imu_; }

 private:
  KittiDatasetConfig config_;
  WarningSink warnings_;
  DatasetInfo info_;
  KittiCalib kitti_calib_;
  Calibration calibration_;
  std::filesystem::path velodyne_dir_;
  std::vector<OxtsPacket> oxts_;
  std::vector<SE3> T_world_imu_;
  std::vector<double> stamps_;         ///< frame stamps (timestamps = raw, scanner), else empty
  std::vector<double> packet_stamps_;  ///< OXTS packet stamps (timestamps = scanner), else empty
  std::vector<std::vector<Object3D>> labels_;
  std::vector<std::vector<Object3D>> detections_;
};

/// The KITTI raw sync drive of a tracking sequence (data README), e.g. "0000" ->
/// "2011_09_26/2011_09_26_drive_0005_sync"; "" for a sequence without a known drive.
[[nodiscard]] std::string kitti_raw_drive(const std::string& sequence);

struct KittiRawConfig {
  std::string calib_file;    ///< a calibration in the tracking/object layout (required)
  std::string velodyne_dir;  ///< sweeps; empty = <drive>/velodyne_points/data (NNNNNNNNNN.bin or NNNNNN.bin)
  std::string label_file;    ///< optional label_02 file of the same drive (frame i = raw frame i)
  bool derive_point_time = false;
  bool drop_origin_points = true;
  std::size_t max_frames = 0;  ///< 0 = all
  double max_gap = 0.15;       ///< s, a larger frame spacing is reported as a gap
  KittiSweepConfig sweep;

  template <class V>
  void fields(V& v) {
    v("calib_file", calib_file, "calibration file (KITTI tracking/object layout)");
    v("velodyne_dir", velodyne_dir, "folder of the sweeps, empty = the drive's");
    v("label_file", label_file, "label_02 file of the drive, optional");
    v("derive_point_time", derive_point_time, "derive per-point time and ring");
    v("drop_origin_points", drop_origin_points, "drop points at the origin");
    v("max_frames", max_frames, "frames to use, 0 = all");
    v("max_gap", max_gap, "s, frame spacing reported as a gap");
    v("sweep", sweep, "scan pattern for the derived time");
  }
  void validate() const;
};

class KittiRawDataset : public Dataset {
 public:
  /// `drive_dir` e.g. .../raw/2011_09_26/2011_09_26_drive_0005_sync with oxts/ (required).
  /// Frame stamps: velodyne_points/timestamps.txt when present, else oxts/timestamps.txt, in
  /// seconds relative to the first OXTS stamp (start_time() gives it as Unix seconds); a frame
  /// holds the OXTS samples with previous stamp < t <= stamp, and the pose of packet i. Frame
  /// spacings above max_gap are reported through `warnings`.
  KittiRawDataset(const std::filesystem::path& drive_dir, const KittiRawConfig& config, WarningSink warnings = {});

  [[nodiscard]] const DatasetInfo& info() const override { return info_; }
  [[nodiscard]] const Calibration& calibration() const override { return calibration_; }
  [[nodiscard]] Frame frame(std::size_t i) const override;

  [[nodiscard]] double start_time() const { return t0_unix_; }
  [[nodiscard]] const OxtsSequence& oxts() const { return oxts_; }

 private:
  std::filesystem::path sweep_path(std::size_t i) const;

  KittiRawConfig config_;
  WarningSink warnings_;
  DatasetInfo info_;
  Calibration calibration_;
  std::filesystem::path velodyne_dir_;
  bool ten_digit_names_ = true;
  OxtsSequence oxts_;
  double t0_unix_ = 0.0;
  std::vector<double> stamps_;
  std::vector<SE3> T_world_imu_;
  std::vector<std::vector<Object3D>> labels_;
};

}  // namespace liotrack
