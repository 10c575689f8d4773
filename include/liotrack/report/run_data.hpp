#pragma once
// Everything a run report can show, filled by the pipelines (`liotrack run`, `track`, `fuse`,
// `demo`) and written by write_report() (report_writer.hpp). Every part is optional: a
// section of the report appears only when its data is present.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "liotrack/eval/flat_metrics.hpp"
#include "liotrack/geometry/point_cloud.hpp"
#include "liotrack/geometry/trajectory.hpp"
#include "liotrack/io/object.hpp"
#include "liotrack/report/timing.hpp"

namespace liotrack::report {

/// A free-form table: caption, column names and rows of already formatted cells.
struct Table {
  std::string caption{};
  std::vector<std::string> header{};
  std::vector<std::vector<std::string>> rows{};  ///< each row as long as the header
};

/// One row of a metrics table: a variant (e.g. an ablation "ESKF + NDD") and its numbers.
struct MetricsRow {
  std::string name{};
  FlatMetrics metrics{};
};

/// Named rows of flat metrics, shown with one column per row (variant) and one line per
/// metric name (in first-seen order over the rows).
struct MetricsTable {
  std::string caption{};
  std::vector<MetricsRow> rows{};
  std::vector<std::string> only{};  ///< metric names to show; empty: every name
};

/// The ego trajectory against ground truth (seed 000, Sec. IV-A: APE and RPE).
struct TrajectoryData {
  std::optional<Trajectory> estimate{};      ///< T_world_body of the estimate
  std::optional<Trajectory> ground_truth{};  ///< T_world_body of the reference
  std::optional<ApeResult> ape{};            ///< its per-pose errors give the error-over-time plot
  std::optional<RpeResult> rpe{};
  std::optional<KittiOdometryResult> kitti{};
  FlatMetrics metrics{};                     ///< any further numbers (end drift, ...)

  [[nodiscard]] bool empty() const {
    return !estimate && !ground_truth && !ape && !rpe && !kitti && metrics.empty();
  }
};

/// Tracked objects (seed 000, Sec. IV-B): tracks[f] is the tracker output of frame f in the
/// world frame; their centres over time form the index map.
struct TrackingData {
  std::vector<std::vector<Object3D>> tracks{};
  std::vector<double> frame_times{};   ///< s, one per frame, or empty (frame index as time)
  std::vector<MetricsTable> tables{};  ///< MOT metrics, reference-free metrics, ablations

  [[nodiscard]] bool empty() const { return tracks.empty() && tables.empty(); }
};

/// The static map before and after corridor filtering (seed 000, Sec. III-C, Fig. 4), in the
/// world frame. With `label` (kStaticLabel or an object id) points are coloured static/dynamic,
/// otherwise by height.
struct MapData {
  std::optional<PointCloud> before{};
  std::optional<PointCloud> after{};
  FlatMetrics metrics{};  ///< e.g. flatten(MapCleaningResult) (preservation/rejection rates)

  [[nodiscard]] bool empty() const { return !before && !after && metrics.empty(); }
};

/// One sample of an obstacle of the camera-LiDAR tracker (seed 001, state [x y w l vx vy psi]).
struct ObstacleSample {
  double t = 0.0;        ///< s
  double x = 0.0;        ///< m, in `ObstacleData::frame`
  double y = 0.0;        ///< m
  double heading = 0.0;  ///< rad
  double width = 0.0;    ///< m
  double length = 0.0;   ///< m
};

struct ObstacleSeries {
  int id = -1;
  std::vector<ObstacleSample> samples{};  ///< in time order
};

/// A pose of the platform (the vessel or vehicle carrying the sensors) in the plane.
struct PlanarPose {
  double t = 0.0;        ///< s
  double x = 0.0;        ///< m
  double y = 0.0;        ///< m
  double heading = 0.0;  ///< rad
};

/// Obstacle and platform trajectories and the width/length series (seed 001, Figs. 8-12).
struct ObstacleData {
  std::string frame = "world";  ///< name of the frame of x, y (e.g. "ENU", "NED")
  std::vector<ObstacleSeries> obstacles{};
  std::vector<PlanarPose> platform{};

  [[nodiscard]] bool empty() const { return obstacles.empty() && platform.empty(); }
};

struct RunReport {
  std::string title = "liotrack run";
  std::string command_line{};  ///< exactly as typed
  std::string config_yaml{};   ///< the effective configuration
  std::string version{};       ///< git describe of the build
  TrajectoryData trajectory{};
  TrackingData tracking{};
  MapData map{};
  ObstacleData obstacles{};
  TimingLog timing{};
  std::optional<std::size_t> peak_memory_bytes{};
  std::vector<Table> tables{};       ///< free-form tables, in a section of their own
  std::vector<std::string> notes{};  ///< free-form remarks, shown at the top
};

}  // namespace liotrack::report
