#pragma once
// Everything that defines a simulated sequence: the scene, its traffic, the ego motion and
// the sensors. The presets in config/sim/*.yaml use exactly the keys of fields(), nested by
// sub-config (e.g. `lidar: { beams: 16 }`); scenario_preset() returns the same values in code.

#include <cstddef>
#include <string>
#include <string_view>

#include "liotrack/core/config.hpp"
#include "liotrack/sim/camera_model.hpp"
#include "liotrack/sim/detector_model.hpp"
#include "liotrack/sim/gnss_model.hpp"
#include "liotrack/sim/imu_model.hpp"
#include "liotrack/sim/lidar_model.hpp"

namespace liotrack {

enum class SceneKind : std::uint8_t { Urban, Highway, Intersection, Harbour };

inline constexpr EnumNames<SceneKind, 4> kSceneKindNames{{
    {SceneKind::Urban, "urban"},
    {SceneKind::Highway, "highway"},
    {SceneKind::Intersection, "intersection"},
    {SceneKind::Harbour, "harbour"},
}};

[[nodiscard]] std::string_view to_string(SceneKind kind);

struct ScenarioConfig {
  SceneKind scene = SceneKind::Urban;
  double duration = 60.0;              ///< s
  double rate = 10.0;                  ///< Hz, LiDAR sweeps (frames)
  std::size_t seed = 1;                ///< same seed, same bytes
  double traffic_density = 1.0;        ///< relative number of road users (1 = preset)
  double ego_speed = 10.0;             ///< m/s, cruise speed of the ego
  double traffic_speed = 11.0;         ///< m/s, mean cruise speed of vehicles
  bool aggressive = false;             ///< fast turns, hard braking, weaving (IMU stress)
  double mount_height = 1.73;          ///< m, LiDAR above the ground (KITTI) or water at rest
  Vec3 lidar_imu_translation = Vec3(-0.81, 0.32, -0.80);  ///< m, T_lidar_imu translation (KITTI)
  Vec3 lidar_imu_rpy = Vec3(0.85, -0.12, -0.05);          ///< deg, T_lidar_imu rotation (KITTI)
  double ego_stop_duration = 15.0;     ///< s, intersection: ego waits at the stop line
  double gt_range = 80.0;              ///< m, objects farther from the LiDAR are left out of the GT
  double road_width_min = 7.0;         ///< m
  double road_width_max = 12.0;        ///< m
  double building_setback_min = 5.0;   ///< m, building front to road edge
  double building_setback_max = 15.0;  ///< m
  double block_length_min = 70.0;      ///< m, distance between intersections
  double block_length_max = 130.0;     ///< m
  double wave_roll_amplitude = 3.0;    ///< deg, harbour ego vessel
  double wave_roll_period = 5.0;       ///< s
  double wave_pitch_amplitude = 1.5;   ///< deg
  double wave_pitch_period = 4.0;      ///< s
  double wave_heave_amplitude = 0.15;  ///< m
  double wave_heave_period = 6.0;      ///< s
  double wave_yaw_amplitude = 1.0;     ///< deg
  double wave_yaw_period = 8.0;        ///< s
  int threads = 0;                     ///< rendering threads, 0 = all cores (results do not depend on it)

  LidarConfig lidar;
  ImuConfig imu;
  GnssConfig gnss;
  CameraConfig camera;
  DetectorConfig detector;

  template <class V>
  void fields(V& v) {
    v("scene", scene, "urban|highway|intersection|harbour", kSceneKindNames);
    v("duration", duration, "s, length of the sequence");
    v("rate", rate, "Hz, LiDAR sweep rate");
    v("seed", seed, "random seed; the same seed gives identical output");
    v("traffic_density", traffic_density, "relative number of road users");
    v("ego_speed", ego_speed, "m/s, ego cruise speed");
    v("traffic_speed", traffic_speed, "m/s, mean vehicle cruise speed");
    v("aggressive", aggressive, "fast turns and hard braking (IMU stress)");
    v("mount_height", mount_height, "m, LiDAR height above ground/water");
    v("lidar_imu_translation", lidar_imu_translation, "m, translation of T_lidar_imu");
    v("lidar_imu_rpy", lidar_imu_rpy, "deg, rotation of T_lidar_imu (roll pitch yaw)");
    v("ego_stop_duration", ego_stop_duration, "s, intersection: ego waiting time");
    v("gt_range", gt_range, "m, range of the ground-truth objects");
    v("road_width_min", road_width_min, "m");
    v("road_width_max", road_width_max, "m");
    v("building_setback_min", building_setback_min, "m, building to road edge");
    v("building_setback_max", building_setback_max, "m");
    v("block_length_min", block_length_min, "m, intersection spacing");
    v("block_length_max", block_length_max, "m");
    v("wave_roll_amplitude", wave_roll_amplitude, "deg, vessel roll");
    v("wave_roll_period", wave_roll_period, "s");
    v("wave_pitch_amplitude", wave_pitch_amplitude, "deg, vessel pitch");
    v("wave_pitch_period", wave_pitch_period, "s");
    v("wave_heave_amplitude", wave_heave_amplitude, "m, vessel heave");
    v("wave_heave_period", wave_heave_period, "s");
    v("wave_yaw_amplitude", wave_yaw_amplitude, "deg, vessel yaw oscillation");
    v("wave_yaw_period", wave_yaw_period, "s");
    v("threads", threads, "rendering threads (0 = all cores)");
    v("lidar", lidar, "spinning LiDAR");
    v("imu", imu, "IMU");
    v("gnss", gnss, "GNSS / telemetry");
    v("camera", camera, "camera and 2D detector");
    v("detector", detector, "3D detector stand-in");
  }
  /// Throws ConfigError naming the first bad field (nested ones as "lidar.beams").
  void validate() const;

  [[nodiscard]] std::size_t num_frames() const;
  /// T_lidar_imu from lidar_imu_translation / lidar_imu_rpy.
  [[nodiscard]] SE3 T_lidar_imu() const;
};

/// The defaults of a scene (the values of config/sim/<scene>.yaml).
[[nodiscard]] ScenarioConfig scenario_preset(SceneKind scene);

/// Shortens (or lengthens) a scenario to `duration` s. The intersection's wait must end within
/// the scenario: a wait that no longer fits becomes half the duration. Returns true when the
/// wait was changed (the CLI warns). Throws std::invalid_argument for a duration <= 0.
bool set_duration(ScenarioConfig& config, double duration);
/// Sensor presets "hdl64", "vlp16", "helios32" (config/sim/<name>.yaml); throws ConfigError.
[[nodiscard]] LidarConfig lidar_preset(std::string_view name);

}  // namespace liotrack
