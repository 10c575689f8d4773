#pragma once
// Inputs of `liotrack track`: one sequence of 3D detections (LiDAR frame), optional ego poses
// and optional ground truth, read from a KITTI tracking folder, a simulator output folder,
// an in-memory simulator, or an AB3DMOT-format detections file alone.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "liotrack/core/warnings.hpp"
#include "liotrack/io/calibration.hpp"
#include "liotrack/io/kitti_dataset.hpp"
#include "liotrack/sim/scenario_config.hpp"

namespace liotrack::cli {

/// Which ground truth rules evaluate the sequence (KITTI 2D benchmark or 3D simulator).
enum class InputKind { Kitti, Simulator, Detections };

struct TrackInput {
  std::string name;                                // file stem of the outputs ("0000", "urban-1")
  InputKind kind = InputKind::Kitti;
  std::vector<double> stamps;                      // s, one per frame, increasing
  std::vector<std::vector<Object3D>> detections;   // per frame, LiDAR frame, id -1
  std::vector<std::optional<SE3>> T_world_lidar;   // one per frame, or empty: no poses
  std::vector<std::vector<Object3D>> gt;           // per frame, LiDAR frame; empty: no labels
  std::optional<Camera> camera;                    // image boxes of the outputs
  std::string poses_source = "none";               // "oxts", "gt", a file, or "none"

  [[nodiscard]] std::size_t frames() const { return stamps.size(); }
  [[nodiscard]] bool has_poses() const { return !T_world_lidar.empty(); }
  [[nodiscard]] bool has_gt() const { return !gt.empty(); }
};

/// `--poses`: the data set's own poses ("oxts" for KITTI, "gt" for the simulator; either
/// name is accepted for both), "none", or a trajectory file of T_world_lidar (TUM: matched to
/// the frame stamps within max_time_diff; KITTI 3x4 poses: line i is frame i).
struct PoseSource {
  std::string value = "oxts";
  double max_time_diff = 0.02;  // s, TUM pose to frame stamp
};

/// KITTI tracking sequence `sequence` under `root` with its PointRCNN detections, labels
/// (when present) and OXTS poses. InputError for missing or malformed files.
TrackInput load_kitti_input(const std::filesystem::path& root, const std::string& sequence,
                            KittiDatasetConfig config, const PoseSource& poses, const WarningSink& warnings);

/// A simulator output folder (io/sim_layout.hpp). Ground-truth classes are mapped to the
/// classes the simulated detector reports (Van, Truck -> Car), as the detector cannot tell them.
TrackInput load_sim_input(const std::filesystem::path& dir, const PoseSource& poses, const WarningSink& warnings);

/// The simulator in memory (no disk): detections, ground truth and poses of every frame. The
/// LiDAR sweep is not needed for tracking: it is rendered with `cheap_lidar` (2 beams, 90
/// columns) unless false, which does not change detections or ground truth.
TrackInput simulate_input(ScenarioConfig scenario, const PoseSource& poses, bool cheap_lidar = true);

/// An AB3DMOT-format detections file (io/kitti_detections.hpp) with its KITTI calib file;
/// optional label_02 file; stamps frame * frame_period. Poses only from a file.
TrackInput load_detections_input(const std::filesystem::path& detections, const std::filesystem::path& calib,
                                 const std::filesystem::path& labels, double frame_period,
                                 const PoseSource& poses, const WarningSink& warnings);

/// Maps simulator ground-truth classes to those the simulated detector reports (Van, Truck ->
/// Car; DetectorModel::detected_class): else every truck tracked as a Car would be a false
/// positive and a missed Truck. Every simulator input (folder, in memory, `liotrack run`) uses it.
void to_detector_classes(std::vector<std::vector<Object3D>>& gt);

/// Columns of the first non-comment line of a pose file: 8 for TUM, 12 for KITTI 3x4. Throws
/// InputError naming the file when it cannot be read or has no pose line.
std::size_t pose_file_columns(const std::filesystem::path& path);

/// Reads a T_world_lidar trajectory file (TUM or KITTI 3x4) for the frames of `input`.
/// Frames without a pose within max_time_diff get nullopt (the tracker coasts through them).
void attach_pose_file(TrackInput& input, const std::filesystem::path& file, double max_time_diff,
                      const WarningSink& warnings);

}  // namespace liotrack::cli
