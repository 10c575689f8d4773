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
                 const DetectionIndex* detections, PoseOf&& pose_of) {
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
      out.frames.push_back(std::move(empty));
      continue;
    }
    ObstacleFrame of = tracker.process(f, *T, sink);
    add_timing(out.total_timing, of.timing);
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

FusionResult track_obstacles(const Dataset& data, const FusionRunConfig& config, const WarningSink& sink,
                             const DetectionIndex* detections) {
  if (config.poses == PoseSource::GroundTruth) {
    return run(data, config, true, sink, detections, [](const Frame& f) { return f.T_world_lidar_gt; });
  }
  if (config.poses == PoseSource::Sensor) {
    return run(data, config, true, sink, detections, [](const Frame&) { return std::optional<SE3>(SE3()); });
  }
  TelemetryProjector proj(config.telemetry);
  if (config.mount_from_calibration) {
    // T_vessel_lidar = R_vessel_imu * T_imu_lidar: the IMU sits at the vessel's origin.
    proj.set_T_vessel_lidar(SE3(axes_rotation(config.imu_axes), Vec3::Zero()) * data.calibration().T_lidar_imu.inverse());
  }
  return run(data, config, false, sink, detections, [&](const Frame& f) -> std::optional<SE3> {
    const SO3 R_vessel_imu = proj.T_vessel_lidar().so3() * data.calibration().T_lidar_imu.so3();
    for (const ImuSample& s : f.imu) proj.add_gyro(s.t, R_vessel_imu * s.gyro);
    for (const GnssFix& fix : f.gnss) proj.add(fix, sink);
    return proj.T_ned_lidar_at(f.stamp, sink);
  });
}

FusionResult track_obstacles(const Dataset& data, const std::vector<std::optional<SE3>>& poses,
                             const FusionRunConfig& config, const WarningSink& sink, const DetectionIndex* detections) {
  return run(data, config, true, sink, detections, [&](const Frame& f) -> std::optional<SE3> {
    if (f.index >= poses.size()) return std::nullopt;
    return poses[f.index];
  });
}

}  // namespace liotrack
