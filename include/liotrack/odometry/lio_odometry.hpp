#pragma once
// The LiDAR-inertial odometry of seed 000, Sec. III-A (LIO-SAM style smoothing and mapping on
// a sliding window): per sweep, predict (IMU preintegration or constant velocity), de-skew,
// downsample, register against the local voxel map, add the state and its factors to the
// window, solve, marginalise what leaves, update the map. The pipeline wires the components;
// it holds no algorithm of its own.
//
// Frames: world = the LiDAR frame of the first processed sweep (the map frame); body = the
// IMU in LIO (Calibration::T_lidar_imu), the LiDAR itself in LiDAR-only mode. Gravity is
// estimated in the world frame at initialisation (gravity_world()).

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "liotrack/core/warnings.hpp"
#include "liotrack/geometry/trajectory.hpp"
#include "liotrack/io/dataset.hpp"
#include "liotrack/odometry/nav_state.hpp"
#include "liotrack/odometry/odometry_config.hpp"

namespace liotrack {

enum class OdometryStatus : std::uint8_t {
  Tracking,      ///< registered and optimised
  Initializing,  ///< LIO requested, tracked LiDAR-only until the IMU is initialised
  Degraded,      ///< not registered (too few points, failed registration): pose predicted
  Skipped,       ///< not processed (stamp not after the previous sweep): pose unchanged
};

/// Seconds per stage of one sweep.
struct OdometryTiming {
  double preprocess = 0.0;    ///< checks, range filter, point times
  double deskew = 0.0;        ///< motion prediction and compensation
  double downsample = 0.0;
  double registration = 0.0;
  double optimization = 0.0;  ///< window update, solve and marginalisation
  double map_update = 0.0;
  double total = 0.0;
};

struct OdometryStep {
  std::size_t index = 0;
  double stamp = 0.0;                ///< s
  SE3 T_world_lidar;
  Vec3 velocity = Vec3::Zero();      ///< m/s, of the LiDAR, world frame
  ImuBiasEstimate bias;                      ///< zero in LiDAR-only mode
  bool lio = false;                  ///< the IMU was used for this sweep
  bool is_keyframe = false;
  OdometryStatus status = OdometryStatus::Tracking;
  OdometryTiming timing;
  std::size_t num_points = 0;        ///< after the range filter
  std::size_t num_filtered_points = 0;  ///< removed by the point filter (set_point_filter)
  std::size_t num_registration_points = 0;
  std::size_t num_correspondences = 0;
  double registration_rms = 0.0;     ///< m
  bool degenerate = false;           ///< registration reported a degenerate direction
  std::vector<std::string> warnings; ///< also sent to the WarningSink
  std::optional<PointCloud> deskewed;  ///< map-downsampled, LiDAR frame at the stamp (if asked)
};

class Smoother;

class LioOdometry {
 public:
  /// Throws ConfigError for an invalid config.
  LioOdometry(const OdometryConfig& config, const Calibration& calibration, WarningSink warnings = {});
  ~LioOdometry();
  LioOdometry(LioOdometry&&) noexcept;
  LioOdometry& operator=(LioOdometry&&) noexcept;

  /// One sweep. Frames must come in time order; see docs/odometry.md for how bad input is
  /// handled (warnings, skips). Throws std::logic_error for an inconsistent cloud.
  OdometryStep process(const Frame& frame);

  [[nodiscard]] const VoxelHashMap& map() const;
  /// The accumulated local map (world frame).
  [[nodiscard]] PointCloud map_cloud() const;
  /// T_world_lidar of every processed sweep, as reported by process().
  [[nodiscard]] const Trajectory& trajectory() const;
  /// Gravity in the world frame (zero until the IMU is initialised).
  [[nodiscard]] Vec3 gravity_world() const;
  /// The window, for components that add their own states and factors (seed 000, Eq. 18).
  /// Blocks named "x<k>/..." belong to the odometry and must not be removed by others.
  [[nodiscard]] Smoother& smoother();
  /// Called once a sweep, after the odometry added sweep k's state and factors and before the
  /// solve: the place to add object blocks and factors that touch state_block(k, "pose").
  /// A non-keyframe state is removed with its factors when the next sweep arrives; keyframe
  /// states are marginalised when they leave the window (their factors go into the prior).
  using WindowHook = std::function<void(Smoother& smoother, std::size_t sweep_index)>;
  void set_window_hook(WindowHook hook);
  /// Point filter, called once a sweep after range filtering and de-skew and before
  /// downsampling, registration and map insertion, with the sweep (LiDAR frame at the stamp,
  /// every field of the input; `time` relative to the stamp when the input has it), the stamp
  /// and the predicted T_world_lidar. Returns one flag per point (non-zero = keep) or an empty
  /// vector (keep all); a vector of another length throws std::logic_error.
  using PointFilter = std::function<std::vector<std::uint8_t>(const PointCloud& sweep, double stamp,
                                                              const SE3& T_world_lidar_predicted)>;
  void set_point_filter(PointFilter filter);
  /// Name of a state block of sweep k: "x<k>/pose", "x<k>/vel", "x<k>/bias", "x<k>/twist".
  [[nodiscard]] static std::string state_block(std::size_t k, const char* part);
  [[nodiscard]] const OdometryConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Runs the odometry over a whole data set (LiDAR-only when it has no IMU); returns
/// T_world_lidar at the sweep stamps. `steps`, when given, receives every OdometryStep.
[[nodiscard]] Trajectory run_odometry(const Dataset& dataset, const OdometryConfig& config,
                                      const WarningSink& warnings = {},
                                      std::vector<OdometryStep>* steps = nullptr);

}  // namespace liotrack
