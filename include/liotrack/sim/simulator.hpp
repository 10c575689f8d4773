#pragma once
// The simulator, in three levels: simulate(config) renders a whole sequence in memory;
// Simulator renders frame by frame (thread-safe, any order, identical results); the parts
// (World, LidarModel, ImuModel, GnssModel, CameraModel, DetectorModel) can be used alone.
//
// Timing: frame i covers the sweep [i / rate, (i + 1) / rate]; its stamp is the end of the
// sweep, so cloud.time is in [-1 / rate, 0] and Frame::imu holds every sample of the sweep.
// The camera image (2D detections, image boxes) is taken when the LiDAR faces forward, at
// the middle of the sweep. Ground-truth objects are at the stamp, in the LiDAR frame at the
// stamp. 3D detections model a detector run on the sweep de-skewed to the stamp by the ego
// motion: static objects appear where they are at the stamp, moving ones where they were
// when the beam crossed them (the residual motion distortion a real detector sees).

#include <memory>
#include <vector>

#include "liotrack/geometry/trajectory.hpp"
#include "liotrack/io/dataset.hpp"
#include "liotrack/sim/scenario_config.hpp"
#include "liotrack/sim/world.hpp"

namespace liotrack {

/// A whole simulated sequence with its complete ground truth.
struct SimulatedSequence {
  ScenarioConfig config;
  DatasetInfo info;
  Calibration calibration;
  std::vector<Frame> frames;
  Trajectory gt_lidar;                ///< T_world_lidar at the frame stamps
  Trajectory gt_imu;                  ///< T_world_imu at the IMU sample times (true time)
  std::vector<ImuSample> imu;         ///< every IMU sample
  std::vector<ImuBias> imu_bias;      ///< true biases at the IMU samples
  std::vector<GnssFix> gnss;          ///< every fix
};

class Simulator {
 public:
  /// Validates the configuration (ConfigError) and builds the world and the IMU and GNSS streams.
  explicit Simulator(ScenarioConfig config);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  [[nodiscard]] const ScenarioConfig& config() const { return config_; }
  [[nodiscard]] const DatasetInfo& info() const { return info_; }
  [[nodiscard]] const Calibration& calibration() const { return calibration_; }
  [[nodiscard]] const World& world() const { return world_; }
  [[nodiscard]] std::size_t num_frames() const { return info_.num_frames; }

  [[nodiscard]] double sweep_begin(std::size_t i) const;
  [[nodiscard]] double stamp(std::size_t i) const;
  [[nodiscard]] SE3 T_world_imu(double t) const { return world_.ego.pose(t); }
  [[nodiscard]] SE3 T_world_lidar(double t) const { return world_.ego.pose(t) * T_imu_lidar_; }

  /// Renders frame i (0 <= i < num_frames(), else std::out_of_range). Thread-safe.
  [[nodiscard]] Frame frame(std::size_t i) const;

  [[nodiscard]] Trajectory gt_lidar_trajectory() const;
  [[nodiscard]] Trajectory gt_imu_trajectory() const;
  [[nodiscard]] const std::vector<ImuSample>& imu() const { return imu_; }
  [[nodiscard]] const std::vector<ImuBias>& imu_bias() const { return imu_bias_; }
  [[nodiscard]] const std::vector<GnssFix>& gnss() const { return gnss_; }
  /// Whether the detector's persistent flip chain of an actor is flipped at frame i (false for
  /// actors without a persistent flip).
  [[nodiscard]] bool persistent_flip(int actor_id, std::size_t frame) const;

 private:
  struct Models;
  ScenarioConfig config_;
  World world_;
  SE3 T_imu_lidar_;
  DatasetInfo info_;
  Calibration calibration_;
  std::unique_ptr<Models> models_;
  std::vector<ImuSample> imu_;
  std::vector<ImuBias> imu_bias_;
  std::vector<GnssFix> gnss_;
  std::vector<std::vector<bool>> flips_;  ///< [actor index][frame], empty for most actors
};

/// Renders every frame (in parallel with config.threads threads) and collects the ground truth.
[[nodiscard]] SimulatedSequence simulate(const ScenarioConfig& config);

}  // namespace liotrack
