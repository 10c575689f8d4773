#pragma once
// A ROS 1 bag as a Dataset: one Frame per PointCloud2 message of the LiDAR topic, in header
// stamp order. Everything but the sweeps is read when the bag is opened; a sweep is read and
// decoded when frame(i) asks for it (frame() may be called from several threads).
//
// Frame i: stamp = the PointCloud2 header stamp (the record time when the header stamp is 0),
// cloud.time relative to it; imu/gnss = the samples with stamp(i-1) < t <= stamp(i) (frame 0:
// every sample up to its stamp); detections = the MarkerArray stamped within
// detection_tolerance; T_world_lidar_gt = the ground truth at the stamp (interpolated between
// neighbours; none outside its span). Calibration::T_lidar_imu comes from tf_static when it
// connects the LiDAR and IMU frame_ids, else from the config.
//
// Documented skips (each reported once through the WarningSink, with a count): sweeps with a
// duplicate stamp; IMU/GNSS/GT samples with a duplicate stamp or a non-finite value; GNSS
// fixes with status NO_FIX; MarkerArrays matching no sweep; NaN points (counted per frame in
// the first warning, then in dropped_points()). Messages out of order in the bag are sorted.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "liotrack/core/warnings.hpp"
#include "liotrack/geometry/trajectory.hpp"
#include "liotrack/io/dataset.hpp"
#include "liotrack/rosbag/rosbag_config.hpp"

namespace liotrack {

/// The topics a RosbagDataset reads (empty: not read).
struct RosbagTopics {
  std::string lidar, imu, gnss, gnss_velocity, gt, detections, tf_static;
};

enum class ExtrinsicSource : std::uint8_t { TfStatic, Config };

class RosbagDataset : public Dataset {
 public:
  /// Opens the bag. Throws InputError (bag unreadable, topic missing or of the wrong type, no
  /// LiDAR messages, a PointCloud2 without x/y/z) and ConfigError (invalid config).
  explicit RosbagDataset(const std::filesystem::path& bag, const RosbagConfig& config = {},
                         const WarningSink& warnings = {});
  ~RosbagDataset() override;

  [[nodiscard]] const DatasetInfo& info() const override;
  [[nodiscard]] const Calibration& calibration() const override;
  /// Throws std::out_of_range for i >= size(), InputError when the message cannot be decoded.
  [[nodiscard]] Frame frame(std::size_t i) const override;

  [[nodiscard]] const RosbagTopics& topics() const;
  [[nodiscard]] const std::string& lidar_frame_id() const;   ///< of the first sweep
  [[nodiscard]] const std::string& imu_frame_id() const;     ///< empty without IMU
  [[nodiscard]] ExtrinsicSource extrinsic_source() const;
  /// Ground truth as T_world_lidar (empty without gt_topic).
  [[nodiscard]] const Trajectory& ground_truth() const;
  /// Points dropped so far by frame() (NaN/inf coordinates and closer than cloud.min_range).
  [[nodiscard]] std::size_t dropped_points() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace liotrack
