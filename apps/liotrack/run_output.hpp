#pragma once
// The engine of `liotrack run` (also used by `demo`): odometry and tracking over a data set,
// evaluation against whatever ground truth the data set has, files and the report.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "liotrack/detection/classical_detector.hpp"
#include "liotrack/eval/flat_metrics.hpp"
#include "liotrack/mapping/free_space_filter.hpp"
#include "liotrack/odometry/odometry_config.hpp"
#include "liotrack/pipeline/corridor_filter.hpp"
#include "liotrack/pipeline/joint_config.hpp"
#include "liotrack/pipeline/labelled_map.hpp"
#include "liotrack/report/run_data.hpp"
#include "liotrack/tracking/tracker_config.hpp"
#ifdef LIOTRACK_HAVE_ROSBAG
#include "liotrack/rosbag/rosbag_output.hpp"
#endif
#include "run_input.hpp"
#include "track_eval.hpp"

namespace liotrack::cli {

/// Everything `liotrack run` can be configured with (`liotrack run --print-config`). The
/// tracker starts from the KITTI/PointRCNN preset; with the classical detector (scores in
/// (0, 1]) from TrackerConfig::preset with high_score = 0.3 (see classical_tracker_config()).
struct RunConfig {
  InputConfig input;
  OdometryConfig odometry;
  TrackerConfig tracking = TrackerConfig::kitti_pointrcnn(TrackerMethod::LioTrack);
  ClassicalDetectorConfig detector = classical_detector_preset("urban");
  TrackEvalConfig tracking_eval;
  KittiOdometryConfig kitti_odometry;  ///< segment lengths of the KITTI odometry error
  JointConfig joint;                   ///< the joint ego-object graph (coupling none|loose|full)
  CorridorConfig corridor;             ///< spatial-temporal corridors (dynamic-point removal)
  LabelledMapConfig map;               ///< the accumulated world map (map.pcd, map cleaning)
  FreeSpaceConfig free_space;          ///< the map's free-space check (visibility)
#ifdef LIOTRACK_HAVE_ROSBAG
  RosbagOutputConfig out_bag;          ///< topics and frames of --out-bag
#endif

  template <class V>
  void fields(V& v) {
    v("input", input, "the data set");
    v("odometry", odometry, "LiDAR(-inertial) odometry");
    v("tracking", tracking, "multi-object tracker");
    v("detector", detector, "model-free LiDAR detector (--detections classical)");
    v("tracking_eval", tracking_eval, "MOT evaluation against labels");
    v("kitti_odometry", kitti_odometry, "KITTI odometry error segments");
    v("joint", joint, "LIO-Track joint ego-object optimisation (seed 000, Eq. 18)");
    v("corridor", corridor, "spatial-temporal corridor removal of dynamic points (seed 000, Eq. 14)");
    v("map", map, "accumulated world map: the static map of map.pcd");
    v("free_space", free_space, "removal of map points that other sweeps saw through (offline, and online at map_latency)");
#ifdef LIOTRACK_HAVE_ROSBAG
    v("out_bag", out_bag, "the results bag of --out-bag (RViz, Foxglove Studio)");
#endif
  }
  void validate() const {
    input.validate();
    odometry.validate();
    tracking.validate();
    detector.validate();
    tracking_eval.validate();
    kitti_odometry.validate();
    joint.validate();
    corridor.validate();
    map.validate();
    free_space.validate();
#ifdef LIOTRACK_HAVE_ROSBAG
    out_bag.validate();
#endif
  }
};

/// The tracker defaults for the classical detector's scores.
TrackerConfig classical_tracker_config();

struct RunOptions {
  std::string name = "run";        ///< sequence name for the outputs
  std::filesystem::path out;       ///< output folder
  std::string detections = "auto"; ///< auto|dataset|classical|none
  bool report = true;
  bool verbose = false;            ///< progress lines in pipes
  std::string title;               ///< report title ("" = "liotrack run <name>")
  std::filesystem::path out_bag;   ///< results as a ROS 1 bag ("" = none; needs the rosbag module)
};

struct RunOutcome {
  Trajectory estimate;                       ///< T_world_lidar, world = first sweep
  std::optional<Trajectory> ground_truth;    ///< T_world_lidar of the data set, moved to the estimate's world by the first pose
  std::optional<ApeResult> ape;              ///< SE(3)-aligned
  std::optional<RpeResult> rpe;              ///< per frame
  std::vector<std::vector<Object3D>> tracks_world;
  std::optional<SequenceMetrics> mot;
  FlatMetrics metrics;                       ///< every number, also written to metrics.json
  double median_sweep_ms = 0.0;              ///< odometry + detection + tracking, per sweep
  std::string summary;                       ///< the text printed at the end
  report::RunReport report;                  ///< what report/ shows (written when opts.report)
};

/// Runs everything and writes into opts.out: trajectory.tum, trajectory_kitti.txt + times.txt,
/// timing.csv, map.pcd, tracks (label_02 format and CSV, index map) when tracking ran,
/// metrics.json and report/ (index.html).
RunOutcome execute_run(const Dataset& dataset, const RunConfig& config, const RunOptions& opts,
                       const WarningSink& warnings);

}  // namespace liotrack::cli
