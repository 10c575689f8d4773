#pragma once
// The engine of `liotrack eval kitti`: the real-data table on the KITTI tracking folder.
// Odometry on one sequence with LiDAR sweeps (0000) in several modes and variants (stamps
// i * 0.1 s or the raw drive's packet stamps, de-skew on/off, sweeps dropped), each scored
// against the OXTS poses; tracking in the world frame (OXTS or LIO poses) and in the sensor
// frame on every sequence with detections; the camera-LiDAR obstacle tracker with real
// telemetry (the helpers `liotrack fuse --kitti` uses too). docs/kitti.md describes every figure.

#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "liotrack/eval/mot_metrics.hpp"
#include "liotrack/eval/trajectory_metrics.hpp"
#include "liotrack/fusion/fusion_evaluation.hpp"
#include "liotrack/geometry/point_cloud.hpp"
#include "liotrack/io/dataset.hpp"
#include "liotrack/io/kitti_dataset.hpp"
#include "liotrack/odometry/odometry_config.hpp"
#include "track_eval.hpp"

namespace liotrack::cli {

inline constexpr double kEvalNaN = std::numeric_limits<double>::quiet_NaN();

/// A data set with some frames left out (dropped sweeps). The IMU samples and GNSS fixes of a
/// left-out frame stay in the stream: they are handed over with the next kept frame, as a
/// sensor driver would after a lost LiDAR packet. Frame::index stays the original index.
class FrameSubsetDataset : public Dataset {
 public:
  /// `keep`: increasing indices into `base` (std::invalid_argument otherwise).
  FrameSubsetDataset(const Dataset& base, std::vector<std::size_t> keep);
  [[nodiscard]] const DatasetInfo& info() const override { return info_; }
  [[nodiscard]] const Calibration& calibration() const override { return base_.calibration(); }
  [[nodiscard]] Frame frame(std::size_t i) const override;

 private:
  const Dataset& base_;
  std::vector<std::size_t> keep_;
  DatasetInfo info_;
};

/// The frames kept when `places` runs of `length` consecutive frames are dropped out of `n`,
/// the runs starting at n * (k + 1) / (places + 1), k = 0 .. places-1 (runs that would overlap
/// or pass the end are clipped).
[[nodiscard]] std::vector<std::size_t> frames_without_drops(std::size_t n, int places, int length);

/// Parked-car consistency: labelled Car/Van tracks moved into the world with `T_world_lidar`
/// (one pose per frame; frames without a pose are skipped); the tracks whose world centres span
/// less than `max_span` (largest distance between two of them) with at least 2 observations
/// count; each gives the RMS distance of its centres from their mean; the result is the median.
struct ParkedCarResult {
  double median_rms = kEvalNaN;  ///< m
  std::size_t tracks = 0;
  std::vector<std::pair<int, double>> per_track;  ///< (label id, RMS m) of the parked tracks, increasing id
};
[[nodiscard]] ParkedCarResult parked_car_consistency(const std::vector<std::vector<Object3D>>& labels_lidar,
                                                     const std::vector<std::optional<SE3>>& T_world_lidar,
                                                     double max_span = 3.0);

/// One odometry run scored against the data set's ground-truth poses.
struct OdometryEval {
  std::string name;                 ///< row name, e.g. "LIO, raw stamps"
  std::size_t sweeps = 0;
  double lio_fraction = 0.0;        ///< sweeps that used the IMU
  Trajectory estimate;              ///< T_world_lidar, world = first sweep
  Trajectory reference;             ///< ground truth moved to the estimate's world by the first pose
  ApeResult ape;                    ///< SE(3)-aligned
  RpeResult rpe1, rpe10;            ///< per 1 and per 10 frames (of the sweeps that were processed)
  EndDriftResult drift;
  ParkedCarResult parked;
  /// Against the OXTS poses at the scanner's times (evaluate_odometry's `scanner_gt`), when given.
  Trajectory reference_scanner;
  RpeResult rpe1_scanner, rpe10_scanner;
  double median_ms = 0.0, p95_ms = 0.0;  ///< LioOdometry::process() per sweep (wall)
  double cpu_median_ms = 0.0, cpu_p95_ms = 0.0;  ///< the same in process CPU time
  PointCloud map;                   ///< the local map at the end
};

/// Runs LioOdometry over every frame of `dataset` and scores it; `name` names the row. The
/// parked-car consistency moves each frame's labels with the estimated pose of that frame's
/// sweep (the pose `estimate` holds at the frame's stamp); frames whose sweep was skipped
/// (OdometryStatus::Skipped) and frames left out of `dataset` (dropped sweeps) contribute none.
/// `scanner_gt`, when given, holds per frame index the ground truth at the scanner's time of
/// that sweep (the OXTS packet poses interpolated to steady_stamps()); rpe1_scanner and
/// rpe10_scanner score the estimate against it (each pose kept at its frame's stamp).
[[nodiscard]] OdometryEval evaluate_odometry(const std::string& name, const Dataset& dataset,
                                             const OdometryConfig& config, const WarningSink& warnings,
                                             const std::vector<std::optional<SE3>>* scanner_gt = nullptr);

/// The per-frame travelled distance of a trajectory against the OXTS speed times a period:
/// RMS over consecutive frames of | |p_{i+1} - p_i| - 0.5 (|v_i| + |v_{i+1}|) dt_i |, with
/// dt_i from `stamps` (one per pose of `traj`, may differ from its own stamps). Frames are
/// matched by index; |v| = |(vf, vl, vu)|.
[[nodiscard]] double speed_consistency_rms(const Trajectory& traj, const std::vector<double>& speeds,
                                           const std::vector<double>& stamps);

/// Tracking of several KITTI sequences with one pose source, scored per sequence and together.
struct TrackingEval {
  std::string poses;                       ///< "oxts", "none", "lio"
  std::vector<std::string> sequences;
  std::optional<MotResult> combined;       ///< all sequences together
  std::vector<std::optional<MotResult>> per_sequence;
  std::vector<std::vector<std::vector<Object3D>>> tracks_world;  ///< per sequence, per frame
};

/// `poses`: "oxts" or "none"; or "lio" with `lio_poses` (one per frame of the first sequence).
/// `stamps`: the frame stamps the tracker sees (KittiDatasetConfig::timestamps).
[[nodiscard]] TrackingEval evaluate_tracking(const std::filesystem::path& root, const std::vector<std::string>& sequences,
                                             std::size_t max_frames, const std::string& poses,
                                             const Trajectory* lio_poses, const WarningSink& warnings,
                                             KittiTimestamps stamps = KittiTimestamps::Period);

// ---- Camera-LiDAR fusion on KITTI (shared with `liotrack fuse --kitti`).

/// The 2D boxes of a KITTI sequence as COCO boxes with image_id = frame index: the label_02
/// boxes (`labels`, track_id = the label's id) or the image boxes of the data set's detections
/// (KittiDatasetConfig::detections); DontCare and objects without an image box left out.
[[nodiscard]] std::vector<Detection2D> kitti_image_boxes(const KittiTrackingDataset& data, bool labels);

/// kitti_image_boxes written to `json` (COCO results layout) and read back through
/// read_coco_detections, clipped to the camera image: the path a camera detector's output takes.
/// InputError when the file cannot be written or read; std::invalid_argument without a camera.
[[nodiscard]] std::vector<Detection2D> kitti_coco_round_trip(const KittiTrackingDataset& data, bool labels,
                                                             const std::filesystem::path& json,
                                                             const WarningSink& warnings);

/// The scoring of KITTI obstacles (docs/benchmarks.md, "Camera-LiDAR fusion"): Car, Van,
/// Pedestrian, Cyclist with an image box within 40 m, range bins of 10 m.
[[nodiscard]] ObstacleEvalConfig kitti_obstacle_evaluation();

/// One row of an ObstacleEvaluation as JSON (NaN as null; heading in deg): `fuse`'s
/// summary.json and eval_kitti.json.
[[nodiscard]] nlohmann::json obstacle_row_json(const ObstacleEvalRow& row);

/// One run of the camera-LiDAR obstacle tracker on a KITTI sequence, scored.
struct FusionEval {
  std::string boxes;       ///< "labels" or "pointrcnn"
  std::string poses;       ///< "telemetry" (OXTS lat/lon/alt + attitude -> UTM -> NED) or "oxts"
  std::size_t boxes_read = 0;  ///< 2D boxes read back from the COCO file
  EvaluatedFusion run;     ///< frames, histories, platform, labels, evaluation
  double ms_per_frame = 0.0;  ///< FusionTiming::total per frame (wall, without reading the data)
};

/// `liotrack fuse --kitti root --sequence seq --boxes B --poses P` as a function: the boxes
/// through kitti_coco_round_trip (file `json_dir`/boxes_<boxes>.json), `config.poses` from
/// `poses`, scored with `evaluation`. `boxes`: labels | pointrcnn; `poses`: telemetry | oxts
/// (std::invalid_argument otherwise).
[[nodiscard]] FusionEval evaluate_fusion_kitti(const std::filesystem::path& root, const std::string& sequence,
                                               std::size_t max_frames, const std::string& boxes,
                                               const std::string& poses, FusionRunConfig config,
                                               const ObstacleEvalConfig& evaluation,
                                               const std::filesystem::path& json_dir, const WarningSink& warnings);

/// Total absolute heading change of a sequence's OXTS packets (the first `max_frames`, 0 = all),
/// deg: the sum of |yaw steps| (how much the ego car turns).
[[nodiscard]] double heading_change_deg(const std::filesystem::path& root, const std::string& sequence,
                                        std::size_t max_frames = 0);

}  // namespace liotrack::cli
