#include "liotrack/sim/scenario_config.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <tuple>

namespace liotrack {

namespace {

std::vector<double> uniform_elevations(double lo, double step, int n) {
  std::vector<double> e;
  for (int k = 0; k < n; ++k) e.push_back(lo + step * k);
  return e;
}
}  // namespace

std::string_view to_string(SceneKind kind) {
  for (const auto& [k, name] : kSceneKindNames) {
    if (k == kind) return name;
  }
  return "unknown";
}

void ScenarioConfig::validate() const {
  require(std::isfinite(duration) && duration > 0.0 && duration <= 3600.0, "duration", "must be in (0, 3600] s");
  require(std::isfinite(rate) && rate >= 1.0 && rate <= 50.0, "rate", "must be in [1, 50] Hz");
  require(std::isfinite(traffic_density) && traffic_density >= 0.0 && traffic_density <= 10.0, "traffic_density",
          "must be in [0, 10]");
  require(std::isfinite(ego_speed) && ego_speed > 0.5 && ego_speed <= 50.0, "ego_speed", "must be in (0.5, 50] m/s");
  require(std::isfinite(traffic_speed) && traffic_speed > 0.5 && traffic_speed <= 60.0, "traffic_speed",
          "must be in (0.5, 60] m/s");
  require(std::isfinite(mount_height) && mount_height > 0.2 && mount_height < 10.0, "mount_height",
          "must be in (0.2, 10) m");
  require(lidar_imu_translation.allFinite() && lidar_imu_translation.norm() < 10.0, "lidar_imu_translation",
          "must be finite and within 10 m");
  require(lidar_imu_rpy.allFinite() && lidar_imu_rpy.cwiseAbs().maxCoeff() <= 180.0, "lidar_imu_rpy",
          "must be in [-180, 180] deg");
  require(std::isfinite(ego_stop_duration) && ego_stop_duration >= 0.0 &&
              (scene != SceneKind::Intersection || ego_stop_duration < duration),
          "ego_stop_duration", "must be >= 0 and, for the intersection, shorter than the duration");
  require(std::isfinite(gt_range) && gt_range > 0.0, "gt_range", "must be positive");
  require(road_width_min >= 6.0 && road_width_min <= road_width_max && road_width_max <= 30.0, "road_width_min",
          "need 6 <= road_width_min <= road_width_max <= 30 m");
  require(building_setback_min >= 3.0 && building_setback_min <= building_setback_max && building_setback_max <= 50.0,
          "building_setback_min", "need 3 <= building_setback_min <= building_setback_max <= 50 m");
  require(block_length_min >= 40.0 && block_length_min <= block_length_max && block_length_max <= 500.0,
          "block_length_min", "need 40 <= block_length_min <= block_length_max <= 500 m");
  for (const auto& [name, a, p] : {std::tuple{"wave_roll_amplitude", wave_roll_amplitude, wave_roll_period},
                                   std::tuple{"wave_pitch_amplitude", wave_pitch_amplitude, wave_pitch_period},
                                   std::tuple{"wave_heave_amplitude", wave_heave_amplitude, wave_heave_period},
                                   std::tuple{"wave_yaw_amplitude", wave_yaw_amplitude, wave_yaw_period}}) {
    require(std::isfinite(a) && a >= 0.0 && a <= 30.0, name, "must be in [0, 30]");
    require(std::isfinite(p) && p >= 0.5 && p <= 60.0, name, "period must be in [0.5, 60] s");
  }
  require(threads >= 0 && threads <= 256, "threads", "must be in [0, 256]");
  lidar.validate();
  imu.validate();
  gnss.validate();
  camera.validate();
  detector.validate();
}

std::size_t ScenarioConfig::num_frames() const {
  return static_cast<std::size_t>(std::floor(duration * rate + 1e-9));
}

SE3 ScenarioConfig::T_lidar_imu() const {
  return {SO3::from_rpy(lidar_imu_rpy.x() * kDeg, lidar_imu_rpy.y() * kDeg, lidar_imu_rpy.z() * kDeg),
          lidar_imu_translation};
}

LidarConfig lidar_preset(std::string_view name) {
  LidarConfig c;
  if (name == "hdl64") {
    c.model = "hdl64";
    c.beams = 64;
    c.elevations = hdl64e_elevations();
    c.azimuth_steps = 2083;
    c.max_range = 120.0;
    c.min_range = 0.9;
    c.range_noise = 0.02;
  } else if (name == "vlp16") {
    c.model = "vlp16";
    c.beams = 16;
    c.elevations = uniform_elevations(-15.0, 2.0, 16);
    c.azimuth_steps = 1800;
    c.max_range = 100.0;
    c.min_range = 0.5;
    c.range_noise = 0.03;
  } else if (name == "helios32") {
    c.model = "helios32";
    c.beams = 32;
    c.elevations = uniform_elevations(-16.0, 1.0, 32);
    c.azimuth_steps = 1800;
    c.max_range = 150.0;
    c.min_range = 0.2;
    c.range_noise = 0.02;
  } else {
    throw ConfigError("lidar.model", "unknown LiDAR preset '" + std::string(name) + "' (hdl64, vlp16, helios32)");
  }
  return c;
}

bool set_duration(ScenarioConfig& config, double duration) {
  if (!(std::isfinite(duration) && duration > 0.0)) {
    throw std::invalid_argument("set_duration: the duration must be positive, got " + std::to_string(duration));
  }
  config.duration = duration;
  if (config.scene != SceneKind::Intersection || config.ego_stop_duration < duration) return false;
  config.ego_stop_duration = 0.5 * duration;
  return true;
}

ScenarioConfig scenario_preset(SceneKind scene) {
  ScenarioConfig c;
  c.scene = scene;
  c.lidar = lidar_preset("hdl64");
  switch (scene) {
    case SceneKind::Urban: break;
    case SceneKind::Highway:
      c.ego_speed = 25.0;
      c.traffic_speed = 28.0;
      c.detector.max_range = 80.0;
      break;
    case SceneKind::Intersection:
      c.ego_speed = 9.0;
      c.traffic_density = 1.5;
      c.ego_stop_duration = 15.0;
      break;
    case SceneKind::Harbour:
      c.ego_speed = 2.5;
      c.traffic_speed = 4.0;
      c.mount_height = 2.0;
      c.lidar_imu_translation = Vec3(-0.3, 0.0, -1.5);
      c.lidar_imu_rpy = Vec3(0.5, -0.3, 0.8);
      c.lidar = lidar_preset("vlp16");
      c.gnss.origin_latitude = 44.4056;   // Genoa harbour (ULISSE, seed 001)
      c.gnss.origin_longitude = 8.9260;
      c.gnss.origin_altitude = 0.0;
      c.gnss.attitude_convention = AttitudeConvention::NedFrd;
      c.gnss.attitude_noise = 1.0;
      c.gnss.yaw_noise = 2.0;
      c.gnss.attitude_lag = 0.4;
      c.gnss.yaw_tilt_coupling = 0.5;
      c.gnss.horizontal_noise = 0.5;
      c.camera.width = 1032;              // Basler camera of seed 001
      c.camera.height = 778;
      // The seed gives no lens; a 2.8 mm wide-angle lens on 4.65 um pixels (the 1/3" CCD of
      // Basler's 1032 x 778 scout cameras): f = 2.8 / 0.00465 = 602 px, 81 x 66 deg.
      c.camera.fx = 600.0;
      c.camera.fy = 600.0;
      c.camera.cx = 516.0;
      c.camera.cy = 389.0;
      c.camera.position = Vec3(0.1, 0.0, -0.1);
      c.detector.max_range = 90.0;
      c.detector.miss_distance = 70.0;
      c.detector.persistent_flip_fraction = 0.0;
      break;
  }
  return c;
}

}  // namespace liotrack
