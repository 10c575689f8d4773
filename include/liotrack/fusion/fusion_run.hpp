#pragma once
// One call: the camera-LiDAR obstacle tracker over a whole Dataset.
//
// Platform poses (the inertial frame):
//   Telemetry    the frames' GNSS fixes through TelemetryProjector (NED, z down); gyro samples
//                feed the complementary attitude filter when it is on;
//   GroundTruth  Frame::T_world_lidar_gt (z-up world);
//   Sensor       the identity: tracking in the LiDAR frame (velocities include ego motion);
//   or poses given by the caller (e.g. odometry's T_world_lidar per frame, z up).
// Frames without a pose (a telemetry gap, a missing ground truth) are skipped with a warning
// and give an empty ObstacleFrame with no pose (they are counted in skipped_frames). The
// detections are each frame's detections_2d, or those of a DetectionIndex when one is given.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/core/warnings.hpp"
#include "liotrack/fusion/detection_matching.hpp"
#include "liotrack/fusion/obstacle_tracker.hpp"
#include "liotrack/fusion/telemetry.hpp"
#include "liotrack/io/dataset.hpp"

namespace liotrack {

enum class PoseSource { Telemetry, GroundTruth, Sensor };
inline constexpr EnumNames<PoseSource, 3> kPoseSourceNames{
    {{PoseSource::Telemetry, "telemetry"}, {PoseSource::GroundTruth, "ground_truth"}, {PoseSource::Sensor, "sensor"}}};

struct FusionRunConfig {
  PoseSource poses = PoseSource::Telemetry;
  TelemetryConfig telemetry;
  bool mount_from_calibration = false;  ///< T_vessel_lidar from Calibration::T_lidar_imu
  std::string imu_axes = "FLU";         ///< with it: the IMU's x, y, z as vessel directions
  ObstacleTrackerConfig tracker;
  std::size_t max_frames = 0;  ///< 0 = all

  template <class V>
  void fields(V& v) {
    v("poses", poses, "telemetry|ground_truth|sensor", kPoseSourceNames);
    v("telemetry", telemetry, "GNSS/attitude to NED");
    v("mount_from_calibration", mount_from_calibration, "LiDAR mount from the data set's IMU calibration");
    v("imu_axes", imu_axes, "IMU x,y,z as vessel directions F/B R/L D/U (KITTI, simulator: FLU)");
    v("tracker", tracker, "obstacle tracker");
    v("max_frames", max_frames, "frames to process, 0 = all");
  }
  void validate() const;

  /// KITTI (HDL-64E at 1.73 m on a car, OXTS): mount from the calibration, plane-fit ground
  /// removal (sensor_height 1.73, margin 0.25, max_height 3 m); the values of docs/fusion.md.
  [[nodiscard]] static FusionRunConfig kitti();
  /// The simulator's harbour (VLP-16 at 2 m on a rolling vessel, noisy telemetry): mount from
  /// the calibration, height band at sensor_height 2.0 with margin 0.15 m (no water returns to
  /// reject; 0.3 m cut the lower beam off far hulls), the VLP-16's 2 deg beam spacing, boxes
  /// within 8 px of the image border counted as cut (2 px box noise), and the complementary
  /// attitude filter (tau 0.5 s) on the telemetry. (telemetry.position_sigma_acc = 1 halves
  /// the 60 s harbour's telemetry error but not that of short clips: off; docs/fusion.md.)
  [[nodiscard]] static FusionRunConfig harbour();
};

struct FusionResult {
  std::vector<ObstacleFrame> frames;   ///< one per processed frame (in order)
  ObstacleHistories histories;         ///< per obstacle time series (for plots)
  Trajectory platform;                 ///< T_inertial_lidar of the frames that had a pose
  std::size_t skipped_frames = 0;      ///< frames without a pose
  FusionTiming total_timing;           ///< sums over the frames
};

/// Called after each frame with the frame read (sweep, labels), its result and the tracker
/// (nullptr for a frame skipped for want of a pose), e.g. to keep the labels for evaluation or
/// the measurements of one frame for a figure without reading the data twice.
using FusionFrameObserver = std::function<void(const Frame&, const ObstacleFrame&, const ObstacleTracker*)>;

/// Throws ConfigError for a bad configuration and std::invalid_argument when the data set has
/// no camera in its calibration.
[[nodiscard]] FusionResult track_obstacles(const Dataset& data, const FusionRunConfig& config,
                                           const WarningSink& warn_sink = {},
                                           const DetectionIndex* detections = nullptr,
                                           const FusionFrameObserver& observer = {});

/// The platform pose T_inertial_lidar of a frame (nullopt = none: the frame is skipped).
using FramePoseLookup = std::function<std::optional<SE3>(const Frame&)>;

/// With the caller's poses T_inertial_lidar (one per frame, nullopt = none); `config.poses`
/// and `config.telemetry` are ignored, the inertial frame is taken as z up.
[[nodiscard]] FusionResult track_obstacles(const Dataset& data, const std::vector<std::optional<SE3>>& T_inertial_lidar,
                                           const FusionRunConfig& config, const WarningSink& warn_sink = {},
                                           const DetectionIndex* detections = nullptr,
                                           const FusionFrameObserver& observer = {});

/// The same with a pose looked up per frame (e.g. by the frame's stamp in a TUM trajectory).
[[nodiscard]] FusionResult track_obstacles(const Dataset& data, const FramePoseLookup& T_inertial_lidar,
                                           const FusionRunConfig& config, const WarningSink& warn_sink = {},
                                           const DetectionIndex* detections = nullptr,
                                           const FusionFrameObserver& observer = {});

}  // namespace liotrack
