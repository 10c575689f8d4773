#pragma once
// Evaluation helpers of a LIO-Track run on recorded data: per-point labels from labelled boxes
// (KITTI has no point labels), the static-object consistency of the labels moved into the world
// by the estimated poses, and the before/after top view of the map (seed 000, Fig. 4).

#include <filesystem>
#include <memory>
#include <set>

#include "liotrack/io/dataset.hpp"
#include "liotrack/pipeline/lio_track.hpp"

namespace liotrack {

/// Ids of the labelled objects (Frame::objects_gt, classes Car Van Truck Pedestrian Cyclist)
/// whose world centres, placed with the data set's ground-truth poses, span at least
/// `min_span` m (largest distance from their first centre). Frames without a pose are skipped.
[[nodiscard]] std::set<int> moving_object_ids(const Dataset& dataset, double min_span);

/// The data set with cloud.label filled: id + 1 for points inside (grown by `margin` m) the box
/// of a moving object (moving_object_ids) in that frame, kStaticLabel otherwise; with a camera
/// in the calibration, kUnlabelled for points outside its image (KITTI labels objects there
/// only, so a mover elsewhere would count as static). Frames are read from `dataset` on
/// demand; it must outlive the returned view.
[[nodiscard]] std::shared_ptr<const Dataset> label_moving_objects(const Dataset& dataset, double min_span,
                                                                  double margin);

struct StaticConsistency {
  double median_rms = -1.0;  ///< m, median over the static tracks of their RMS spread (-1: none)
  std::size_t num_tracks = 0;
};

/// For the Car/Van label tracks seen in >= 5 frames whose world centres with the ground-truth
/// poses span less than `max_span` m: each track's RMS deviation from its mean world position
/// with the centres moved into the world by `estimate` (T_world_lidar at the frame stamps;
/// frames without an estimate skipped); the median over the tracks.
[[nodiscard]] StaticConsistency static_object_consistency(const Dataset& dataset, const Trajectory& estimate,
                                                          double max_span);

/// Top views of the accumulated map within `radius` m of the first pose: `path` with the map
/// before cleaning (static points gray, labelled dynamic points red when the map has labels)
/// and the same name with "_after" before the extension with the static map, the removed
/// points in light red. Throws std::runtime_error when a file cannot be written.
void write_map_cleaning_figure(const LioTrackResult& result, const std::filesystem::path& path, double radius);

}  // namespace liotrack
