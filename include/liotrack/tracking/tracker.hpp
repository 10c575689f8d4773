#pragma once
// The multi-object tracker: detections (+ optional ego poses) in, tracks out.
//
//   auto tracks = track_sequence(detections, stamps, poses, TrackerConfig{});   // one call
//   Tracker tracker(config, warnings);                                          // per frame
//   TrackerStep step = tracker.update(t, detections_lidar, T_world_lidar);
//
// Tracking frame: the world when ego poses are given (the first frame decides; T_world_obs =
// T_world_lidar * T_lidar_obj), the LiDAR frame otherwise. A world-frame tracker given a frame
// without a pose coasts through it (its detections are skipped with a warning); a LiDAR-frame
// tracker ignores poses.
//
// Each frame: predict every track to t; split the valid detections by score; assign (per class)
// high-score detections to confirmed/lost tracks, then low-score detections to the confirmed/
// lost tracks left, then the high-score detections left to tentative tracks (ByteTrack's
// order); update, coast, delete; start tentative tracks from the unmatched high-score
// detections; report.
// Documented skips (WarningSink): detections with a non-finite value, a size that is not
// positive, or an untracked class (Unknown, DontCare); frames without a pose in world mode;
// gaps longer than 1.5 frame periods (reported; the missing frames count as misses).
// Errors (std::invalid_argument): non-finite or non-increasing stamps, a non-finite pose.

#include <optional>
#include <vector>

#include "liotrack/core/warnings.hpp"
#include "liotrack/tracking/track.hpp"
#include "liotrack/tracking/tracker_config.hpp"

namespace liotrack {

struct TrackerStep {
  double t = 0.0;                       ///< s
  int frame = 0;                        ///< index of this update (0-based)
  bool world_frame = false;             ///< tracking frame = world (else the LiDAR frame)
  std::vector<Object3D> objects;        ///< reported tracks, box and velocity in the tracking frame
  std::vector<Object3D> objects_lidar;  ///< the same in this sweep's LiDAR frame
  std::vector<int> detection_track_ids; ///< per input detection: the track it updated or started, or -1
  int num_skipped_detections = 0;       ///< invalid or untracked (warned)
  int num_missed_frames = 0;            ///< frames missing before this one (time gap)
};

class Tracker {
 public:
  explicit Tracker(const TrackerConfig& config, WarningSink warnings = {});

  /// Processes the detections of one sweep (LiDAR frame) taken at t (s).
  TrackerStep update(double t, const std::vector<Object3D>& detections_lidar,
                     const std::optional<SE3>& T_world_lidar);

  /// Every live track (tentative, confirmed and lost), in birth order.
  [[nodiscard]] const std::vector<Track>& tracks() const { return tracks_; }
  [[nodiscard]] const TrackerConfig& config() const { return config_; }
  /// Ids handed out so far (the next track gets this id).
  [[nodiscard]] int next_id() const { return next_id_; }
  /// Joint optimiser hook (External velocity): xi = [R^T v; omega] of track `id` (Eq. 2).
  /// Returns false when there is no such ESKF track.
  bool set_track_velocity(int id, const Vec6& xi);

 private:
  struct Prepared;
  void associate(const std::vector<Prepared>& dets, const std::vector<int>& det_indices,
                 const std::vector<int>& track_indices, std::vector<int>& det_of_track,
                 std::vector<int>& track_of_det) const;
  double pair_cost(const Track& track, const Prepared& det) const;
  void update_track(Track& track, const Prepared& det, double t);
  Track start_track(const Prepared& det, double t);

  TrackerConfig config_;
  WarningSink warnings_;
  std::vector<Track> tracks_;
  int next_id_ = 0;
  int frame_ = -1;
  std::optional<double> last_t_;
  std::optional<bool> world_frame_;
};

/// One call: runs a Tracker over a sequence and returns, per frame, the reported tracks in that
/// frame's LiDAR frame. T_world_lidar is either empty (no poses) or one entry per frame.
/// Throws std::invalid_argument when the sizes disagree or stamps do not increase.
[[nodiscard]] std::vector<std::vector<Object3D>> track_sequence(
    const std::vector<std::vector<Object3D>>& detections_per_frame, const std::vector<double>& stamps,
    const std::vector<std::optional<SE3>>& T_world_lidar, const TrackerConfig& config,
    const WarningSink& warnings = {});

}  // namespace liotrack
