#include "liotrack/fusion/fusion_run.hpp"

#include <algorithm>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace liotrack {

namespace {

void add_timing(FusionTiming& sum, const FusionTiming& t) {
  sum.frustum += t.frustum;
  sum.clustering += t.clustering;
  sum.tracking += t.tracking;
}

std::string frame_name(const Frame& f) {
  std::ostringstream os;
  os.precision(10);
  os << "frame " << f.index << " (t=" << f.stamp << " s)";
  return os.str();
}

// Shared loop; `pose_of` returns the frame's T_inertial_lidar or nullopt (it warns itself).
template <class PoseOf>
FusionResult run(const Dataset& data, const FusionRunConfig& config, bool z_up, const WarningSink& sink,
                 const DetectionIndex* detections, const FusionFrameObserver& observer, PoseOf&& pose_of) {
  config.validate();
  if (!data.calibration().camera) throw std::invalid_argument("track_obstacles: the data set has no camera calibration");
  ObstacleTrackerConfig tcfg = config.tracker;
  tcfg.inertial_z_up = z_up;
  ObstacleTracker tracker(*data.calibration().camera, tcfg);
  FusionResult out;
  std::size_t n = data.size();
  if (config.max_frames > 0) n = std::min(n, config.max_frames);
  out.frames.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    Frame f = data.frame(i);
    if (detections) f.detections_2d = detections->for_frame(i, f.stamp);
    const std::optional<SE3> T = pose_of(f);
    if (!T) {
      warn(sink, frame_name(f) + ": no platform pose; frame skipped");
      ++out.skipped_frames;
      ObstacleFrame empty;
      empty.frame_index = f.index;
      empty.stamp = f.stamp;
      empty.has_pose = false;
      if (observer) observer(f, empty, nullptr);
      out.frames.push_back(std::move(empty));
      continue;
    }
    ObstacleFrame of = tracker.process(f, *T, sink);
    if (!of.has_pose) ++out.skipped_frames;  // a non-finite pose (the tracker warned)
    add_timing(out.total_timing, of.timing);
    if (observer) observer(f, of, &tracker);
    out.frames.push_back(std::move(of));
  }
  out.histories = tracker.histories();
  out.platform = tracker.trajectory();
  return out;
}

}  // namespace

void FusionRunConfig::validate() const {
  telemetry.validate();
  try {
    (void)axes_rotation(imu_axes);
  } catch (const ConfigError& e) {
    throw ConfigError("imu_axes", e.reason());
  }
  tracker.validate();
}

FusionRunConfig FusionRunConfig::kitti() {
  FusionRunConfig c;
  c.mount_from_calibration = true;
  c.tracker.ground.method = GroundMethod::PlaneFit;
  c.tracker.ground.sensor_height = 1.73;
  c.tracker.ground.margin = 0.25;
  c.tracker.ground.max_height = 3.0;
  return c;
}

FusionRunConfig FusionRunConfig::harbour() {
  FusionRunConfig c;
  c.mount_from_calibration = true;
  c.tracker.ground.sensor_height = 2.0;
  c.tracker.ground.margin = 0.15;
  c.tracker.measurement.vertical_resolution = 2.0;
  c.tracker.measurement.border_px = 8.0;
  c.telemetry.attitude.mode = AttitudeFilterMode::Complementary;
  c.telemetry.attitude.tau = 2.0;  // s: gyro bias x tau against the filtered telemetry noise (docs/fusion.md)
  return c;
}

FusionResult track_obstacles(const Dataset& data, const FusionRunConfig& config, const WarningSink& sink,
                             const DetectionIndex* detections, const FusionFrameObserver& observer) {
  if (config.poses == PoseSource::GroundTruth) {
    return run(data, config, true, sink, detections, observer, [](const Frame& f) { return f.T_world_lidar_gt; });
  }
  if (config.poses == PoseSource::Sensor) {
    return run(data, config, true, sink, detections, observer,
               [](const Frame&) { return std::optional<SE3>(SE3()); });
  }
  TelemetryProjector proj(config.telemetry);
  if (config.mount_from_calibration) {
    // T_vessel_lidar = R_vessel_imu * T_imu_lidar: the IMU sits at the vessel's origin.
    proj.set_T_vessel_lidar(SE3(axes_rotation(config.imu_axes), Vec3::Zero()) * data.calibration().T_lidar_imu.inverse());
  }
  return run(data, config, false, sink, detections, observer, [&](const Frame& f) -> std::optional<SE3> {
    const SO3 R_vessel_imu = proj.T_vessel_lidar().so3() * data.calibration().T_lidar_imu.so3();
    for (const ImuSample& s : f.imu) proj.add_gyro(s.t, R_vessel_imu * s.gyro);
    for (const GnssFix& fix : f.gnss) proj.add(fix, sink);
    return proj.T_ned_lidar_at(f.stamp, sink);
  });
}

FusionResult track_obstacles(const Dataset& data, const std::vector<std::optional<SE3>>& poses,
                             const FusionRunConfig& config, const WarningSink& sink, const DetectionIndex* detections,
                             const FusionFrameObserver& observer) {
  return run(data, config, true, sink, detections, observer, [&](const Frame& f) -> std::optional<SE3> {
    if (f.index >= poses.size()) return std::nullopt;
    return poses[f.index];
  });
}

FusionResult track_obstacles(const Dataset& data, const FramePoseLookup& pose_of, const FusionRunConfig& config,
                             const WarningSink& sink, const DetectionIndex* detections,
                             const FusionFrameObserver& observer) {
  if (!pose_of) throw std::invalid_argument("track_obstacles: empty pose lookup");
  return run(data, config, true, sink, detections, observer, [&](const Frame& f) { return pose_of(f); });
}

}  // namespace liotrack
