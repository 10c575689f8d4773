#pragma once
// LIO-Track (seed 000, Fig. 2): LiDAR-inertial odometry, 3D multi-object tracking, the joint
// ego-object factor graph (Eq. 18) and spatial-temporal corridor removal of dynamic points
// (Eq. 14), wired per sweep. Three levels, as everywhere in liotrack:
//
//   LioTrackResult r = run_lio_track(dataset, LioTrackConfig{});     // one call
//   LioTrack lt(config, dataset.calibration());                      // the pipeline object
//   LioTrackStep s = lt.process(frame);                              // per sweep
//   ObjectWindow, CorridorFilter, LabelledMap, the factors           // the parts
//
// Per sweep: (1) detections (given, or ClassicalDetector); (2) odometry with two hooks: the
// online corridor filter on the de-skewed sweep before registration and map insertion, and in
// the window hook (after registration, before the solve) the tracker's association at the
// registered pose and the object states and factors; (3) the solve (odometry and objects in
// one problem); (4) the optimised object velocities back to the ESKFs, tracks reported with the
// optimised poses, corridors recorded; (5) the sweep into the labelled world map. finish()
// runs the offline corridor filter and returns the static map and the removed points.
// With coupling none the tracker runs after the odometry on its final pose (plain LIO plus a
// stand-alone tracker). See docs/lio_track.md.

#include <memory>
#include <optional>
#include <vector>

#include "liotrack/core/progress.hpp"
#include "liotrack/core/warnings.hpp"
#include "liotrack/detection/classical_detector.hpp"
#include "liotrack/eval/map_cleaning.hpp"
#include "liotrack/mapping/free_space_filter.hpp"
#include "liotrack/odometry/lio_odometry.hpp"
#include "liotrack/pipeline/corridor_filter.hpp"
#include "liotrack/pipeline/joint_config.hpp"
#include "liotrack/pipeline/labelled_map.hpp"
#include "liotrack/tracking/tracker_config.hpp"

namespace liotrack {

enum class DetectionSource : std::uint8_t { Dataset, Classical, None };
inline constexpr EnumNames<DetectionSource, 3> kDetectionSourceNames{
    {{DetectionSource::Dataset, "dataset"}, {DetectionSource::Classical, "classical"}, {DetectionSource::None, "none"}}};

struct LioTrackConfig {
  OdometryConfig odometry;
  TrackerConfig tracker;
  DetectionSource detections = DetectionSource::Dataset;  ///< Frame::detections, or the classical detector
  ClassicalDetectorConfig detector = classical_detector_preset("urban");
  JointConfig joint;
  CorridorConfig corridor;
  LabelledMapConfig map;
  /// Offline, after the corridors: map points that later or earlier sweeps saw through
  /// (mapping/free_space_filter.hpp), from a range image of every keyframe_step-th sweep.
  FreeSpaceConfig free_space;
  bool keep_removed = true;  ///< LioTrackResult::removed_points holds the removed points

  template <class V>
  void fields(V& v) {
    v("odometry", odometry, "LiDAR(-inertial) odometry");
    v("tracker", tracker, "multi-object tracker");
    v("detections", detections, "dataset|classical|none", kDetectionSourceNames);
    v("detector", detector, "classical detector (detections: classical)");
    v("joint", joint, "joint ego-object optimisation");
    v("corridor", corridor, "spatial-temporal corridor filter");
    v("map", map, "accumulated labelled world map");
    v("free_space", free_space, "offline free-space check of the map (visibility)");
    v("keep_removed", keep_removed, "return the removed points as a cloud");
  }
  void validate() const;

  // Which filters flag the labelled map (all false without the map): the corridors need
  // detections; the free-space check runs online only in the latency check (map_latency > 0).
  [[nodiscard]] bool corridors_online() const;
  [[nodiscard]] bool corridors_offline() const;
  [[nodiscard]] bool free_space_online() const;
  [[nodiscard]] bool free_space_offline() const;
};

/// Seconds per stage of one sweep.
struct LioTrackTiming {
  double detection = 0.0;
  double odometry = 0.0;   ///< the odometry's own stages (OdometryStep::timing.total minus hooks)
  double solve = 0.0;      ///< window solve incl. object states (part of odometry.optimization)
  double tracking = 0.0;   ///< association, ESKF
  double joint = 0.0;      ///< object states and factors in and out of the window, feedback
  double corridor = 0.0;   ///< online filter
  double map = 0.0;        ///< labelled map insertion
  double total = 0.0;
};

struct LioTrackStep {
  OdometryStep odometry;
  SE3 T_world_lidar;
  std::vector<Object3D> tracks_world;   ///< reported tracks, world frame (= the odometry's)
  std::vector<Object3D> tracks_lidar;   ///< the same in this sweep's LiDAR frame
  int num_detections = 0;
  std::vector<Object3D> detections;     ///< the detections of this sweep (LiDAR frame), as tracked
  int num_objects = 0;                  ///< object states added at this sweep
  int num_coupled = 0;                  ///< of which tightly coupled
  std::size_t num_removed_online = 0;   ///< points removed before registration
  LioTrackTiming timing;
};

struct LioTrackResult {
  Trajectory trajectory;                              ///< T_world_lidar at the sweep stamps
  std::vector<OdometryStatus> status;                 ///< per processed frame
  std::vector<std::vector<Object3D>> tracks_world;    ///< per frame
  std::vector<std::vector<Object3D>> tracks_lidar;
  std::vector<LioTrackTiming> timing;
  std::vector<int> num_objects;
  std::vector<int> num_coupled;
  std::vector<ObjectCorridor> corridors;
  PointCloud map;                       ///< every accumulated point (labels when the data has them)
  std::vector<double> map_times;        ///< s, capture time of each map point
  std::vector<std::uint8_t> removed_online;   ///< per map point
  std::vector<std::uint8_t> removed_offline;  ///< per map point: corridors or free space (empty without either)
  std::vector<std::uint8_t> removed_free_space;  ///< per map point: by the free-space check (empty when off)
  PointCloud static_map;                ///< map points removed by neither filter
  PointCloud removed_points;            ///< the others (keep_removed)
};

class LioTrack {
 public:
  /// Throws ConfigError for an invalid config.
  LioTrack(const LioTrackConfig& config, const Calibration& calibration, WarningSink warnings = {});
  ~LioTrack();
  LioTrack(LioTrack&&) noexcept;
  LioTrack& operator=(LioTrack&&) noexcept;

  /// One sweep; frames in time order (skips and errors as LioOdometry::process).
  LioTrackStep process(const Frame& frame);
  /// Offline corridor filter over the accumulated map; the map, flags, static map and removed
  /// points. Call once after the last frame: the labelled map moves into the result, so map()
  /// is empty afterwards.
  void finish(LioTrackResult& result);

  [[nodiscard]] const LioOdometry& odometry() const;
  [[nodiscard]] const LabelledMap& map() const;
  /// Every corridor so far (deleted tracks included), in id order.
  [[nodiscard]] std::vector<ObjectCorridor> corridors() const;
  [[nodiscard]] const LioTrackConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Runs LIO-Track over a data set (LiDAR-only when it has no IMU; detections none when it has
/// none and the source is dataset).
[[nodiscard]] LioTrackResult run_lio_track(const Dataset& dataset, const LioTrackConfig& config,
                                           const WarningSink& warnings = {}, const ProgressSink& progress = {});

/// Map-cleaning rates (eval/map_cleaning.hpp) of a result whose map has labels: kept = not
/// removed online (online), not removed offline (offline: corridors or free space), neither
/// (both), or not removed by the offline corridors (offline_corridors: the offline flags
/// without those of the free-space check).
enum class CleaningMode : std::uint8_t { Online, Offline, Both, OfflineCorridors };
[[nodiscard]] MapCleaningResult map_cleaning(const LioTrackResult& result, CleaningMode mode);

}  // namespace liotrack
