#pragma once
// The camera-LiDAR obstacle tracker (seed 001, Fig. 4), wiring the parts and holding no
// algorithm of its own. Per frame:
//   cull the sweep to the camera's view -> SweepMerger (last M sweeps, motion compensated with
//   T_inertial_lidar) -> FrustumSet of the frame's usable 2D boxes -> per box measure_box
//   (thinning, water/ground removal, bird's-eye clustering, cluster choice, rectangle) ->
//   duplicates and exclusive clusters (a box whose cluster lies largely in a better-fitting
//   box's rectangle is measured again without those points) -> ObstacleTrackManager (association, Kalman filter, births,
//   deaths, motion). For a matched track the refiner moves the older sweeps' points of its
//   cluster by the track's velocity (compensate_object_motion) and completes the hidden extent
//   with the track's heading and size.
//
// The inertial frame is whatever T_inertial_lidar maps into (NED from telemetry, a z-up world
// from odometry or ground truth); inertial_z_up tells which way is up for the ground removal.

#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/core/warnings.hpp"
#include "liotrack/fusion/detection_matching.hpp"
#include "liotrack/fusion/frustum.hpp"
#include "liotrack/fusion/ground_removal.hpp"
#include "liotrack/fusion/obstacle.hpp"
#include "liotrack/fusion/obstacle_measurement.hpp"
#include "liotrack/fusion/obstacle_track_manager.hpp"
#include "liotrack/fusion/sweep_merger.hpp"
#include "liotrack/geometry/trajectory.hpp"
#include "liotrack/io/dataset.hpp"

namespace liotrack {

struct ObstacleTrackerConfig {
  DetectionFilterConfig detections;
  FrustumConfig frustum;
  SweepMergerConfig merger;
  GroundRemovalConfig ground;
  ObstacleMeasurementConfig measurement;
  ObstacleTrackManagerConfig tracks;
  bool inertial_z_up = false;            ///< false: NED (up = -z); true: z-up world
  bool compensate_object_motion = true;  ///< move older sweeps' points by the track velocity
  double duplicate_distance = 1.0;       ///< m, measurements closer than this: keep the better fit
  double exclusive_overlap = 0.3;        ///< share of a box's cluster inside a better box's rectangle that
                                         ///< makes it measured again without those points (0 = off)

  template <class V>
  void fields(V& v) {
    v("detections", detections, "which 2D boxes are used");
    v("frustum", frustum, "frustum of a 2D box");
    v("merger", merger, "merging of the last sweeps");
    v("ground", ground, "water/ground removal");
    v("measurement", measurement, "clustering and cluster geometry");
    v("tracks", tracks, "multi-target tracking");
    v("inertial_z_up", inertial_z_up, "inertial frame z points up (false: NED, z down)");
    v("compensate_object_motion", compensate_object_motion, "move older sweeps' points by the track velocity");
    v("duplicate_distance", duplicate_distance, "m, closer measurements are duplicates");
    v("exclusive_overlap", exclusive_overlap,
      "share of a cluster inside a better-fitting box's rectangle that makes its box measured again without it");
  }
  void validate() const;
};

class ObstacleTracker {
 public:
  /// Throws std::invalid_argument for a camera with a non-finite or singular P, a non-positive
  /// image size or a non-finite extrinsic; ConfigError for a bad configuration.
  explicit ObstacleTracker(const Camera& camera, const ObstacleTrackerConfig& config = {});

  /// One frame: its sweep (LiDAR frame) and detections_2d, with the platform pose. Documented
  /// skips with a warning: a non-finite stamp or pose (empty result, state kept); a stamp not
  /// after the previous one (tracks and merged sweeps restarted); bad boxes (see
  /// usable_detections).
  ObstacleFrame process(const Frame& frame, const SE3& T_inertial_lidar, const WarningSink& warn_sink = {});

  /// Time series of every obstacle ever confirmed.
  [[nodiscard]] const ObstacleHistories& histories() const { return tracks_.histories(); }
  /// The platform poses T_inertial_lidar of the processed frames.
  [[nodiscard]] const Trajectory& trajectory() const { return trajectory_; }
  /// The measurements of the last frame (with their cluster points).
  [[nodiscard]] const std::vector<ObstacleMeasurement>& last_measurements() const { return measurements_; }
  [[nodiscard]] const ObstacleTrackerConfig& config() const { return config_; }
  [[nodiscard]] const Camera& camera() const { return camera_; }

 private:
  [[nodiscard]] CompletedRect refine(const ObstacleMeasurement& m, const TrackHint& hint) const;

  Camera camera_;
  ObstacleTrackerConfig config_;
  FrustumSet view_;  // the whole image: culls each sweep before merging
  SweepMerger merger_;
  ObstacleTrackManager tracks_;
  Trajectory trajectory_;
  std::vector<ObstacleMeasurement> measurements_;
  std::optional<double> last_stamp_;
};

}  // namespace liotrack
