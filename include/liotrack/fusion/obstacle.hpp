#pragma once
// What the camera-LiDAR obstacle tracker reports: per frame the obstacle list (id, position,
// velocity, heading, width, length, state) in the bird's-eye plane of the inertial frame, and
// per obstacle the time series that the report module plots (seed 001, Figs. 9, 11, 12).

#include <cstdint>
#include <map>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/geometry/se3.hpp"
#include "liotrack/io/object.hpp"

namespace liotrack {

enum class TrackState : std::uint8_t {
  Tentative,  ///< born, fewer than min_hits consecutive hits
  Confirmed,  ///< updated this frame
  Coasting,   ///< confirmed, missed this frame (predicted only)
};
inline constexpr EnumNames<TrackState, 3> kTrackStateNames{{
    {TrackState::Tentative, "tentative"}, {TrackState::Confirmed, "confirmed"}, {TrackState::Coasting, "coasting"}}};

enum class MotionState : std::uint8_t {
  Unknown,  ///< not enough evidence yet
  Static,   ///< at rest (moored boats, parked cars, structure)
  Moving,
};
inline constexpr EnumNames<MotionState, 3> kMotionStateNames{{
    {MotionState::Unknown, "unknown"}, {MotionState::Static, "static"}, {MotionState::Moving, "moving"}}};

struct Obstacle {
  int id = -1;                       ///< unique over the sequence, never reused
  ObjectClass cls = ObjectClass::Unknown;
  TrackState state = TrackState::Tentative;
  MotionState motion = MotionState::Unknown;
  Vec2 position = Vec2::Zero();      ///< m, inertial bird's-eye plane (filtered centre)
  Vec2 velocity = Vec2::Zero();      ///< m/s
  double heading = 0.0;              ///< rad, direction of the length axis (resolved by motion)
  double width = 0.0;                ///< m, size estimate: max(class prior, visible_width)
  double length = 0.0;               ///< m, max(class prior, visible_length)
  Mat2 position_cov = Mat2::Identity();  ///< m^2
  double visible_width = 0.0;        ///< m, filtered visible extent (the seed's filtered width)
  double visible_length = 0.0;       ///< m, filtered visible extent (the seed's filtered length)
  int detection_index = -1;          ///< the frame's detections_2d entry used this frame, or -1
  int label_track_id = -1;           ///< that detection's ground-truth track id, or -1
  int hits = 0;                      ///< updates so far
  int misses = 0;                    ///< consecutive frames without an update
  double score = 0.0;                ///< last detection score
  bool structure = false;            ///< flagged as static structure (never Moving)

  [[nodiscard]] double speed() const { return velocity.norm(); }
};

struct FusionTiming {
  double frustum = 0.0;      ///< s, merging and frustum selection
  double clustering = 0.0;   ///< s, thinning, ground removal, clustering, rectangle fits
  double tracking = 0.0;     ///< s, association and Kalman filtering
  [[nodiscard]] double total() const { return frustum + clustering + tracking; }
};

struct ObstacleFrame {
  std::size_t frame_index = 0;
  double stamp = 0.0;                ///< s
  SE3 T_inertial_lidar;              ///< the platform pose used
  bool has_pose = true;              ///< false: the frame was skipped (no or a non-finite pose)
  std::vector<Obstacle> obstacles;   ///< reported tracks (confirmed and coasting)
  std::size_t num_detections = 0;    ///< usable 2D boxes of the frame
  std::size_t num_measurements = 0;  ///< boxes that gave a cluster
  FusionTiming timing;
};

/// One sample of an obstacle's time series.
struct ObstacleSample {
  double t = 0.0;                    ///< s
  Vec2 position = Vec2::Zero();      ///< m
  Vec2 velocity = Vec2::Zero();      ///< m/s
  double heading = 0.0;              ///< rad
  double width = 0.0;                ///< m, size estimate (see Obstacle)
  double length = 0.0;               ///< m
  double visible_width = 0.0;        ///< m, filtered visible extent (the seed's Figs. 11-12)
  double visible_length = 0.0;       ///< m
  bool measured = false;             ///< updated at this sample (else coasting)
  MotionState motion = MotionState::Unknown;
};

struct ObstacleHistory {
  int id = -1;
  ObjectClass cls = ObjectClass::Unknown;
  std::vector<ObstacleSample> samples;  ///< time-ordered, from confirmation on
};

using ObstacleHistories = std::map<int, ObstacleHistory>;

}  // namespace liotrack
