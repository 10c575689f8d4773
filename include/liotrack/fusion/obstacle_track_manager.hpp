#pragma once
// Multi-target tracking of bird's-eye obstacle measurements (every obstacle, not only the
// nearest as in seed 001, Sec. IV-B2): one ObstacleKalmanFilter per track, association by
// optimal assignment (tracking/assignment.hpp) on the Mahalanobis distance of the centre,
// births, deaths, heading resolved by the motion, and a static/moving classification.
//
// Per step (time t, measurements of one frame):
//   1. predict every track to t;
//   2. cost(i, j) = d^T S^-1 d with d the residual of the measurement's centre completed
//      along track i's axes (complete_rect with its heading) and S = (C P C^T + R)_xy
//      + completion_sigma^2 I; forbidden when > gate_chi2, farther than max_distance, or the
//      classes differ (class_gate); with partial_view_gate, for a confirmed track the part of
//      d along an object axis within half the extent the view leaves unexplained (track size -
//      visible extent, for a face seen squarely; the guessed part of a cut box) is dropped:
//      the visible part of a hull may be any part of it;
//   3. matched: the refiner (if any) gives the final rectangle from the measurement and the
//      track; its heading is taken modulo pi nearest the track's; Kalman update with
//      y = [completed centre, visible width, visible length, heading] (w and l filter the
//      visible extents as in the seed; the reported size is max(class prior, filtered));
//      unmatched tracks: misses + 1, deleted after max_misses (tentative ones after
//      tentative_max_misses); unmatched measurements: new tentative tracks, except from boxes
//      truncated by the image border (unless birth_from_truncated): their cluster is cut by
//      the frustum, so their centre and size would start the track wrong;
//   4. tentative -> confirmed after min_hits updates; orientation: above heading_speed the
//      length axis follows the course (a turn by pi/2, swapping w and l, when the heading is
//      nearer the course's normal, e.g. a track born from an end-on view; a turn by pi when it
//      points backwards); slower tracks keep l >= w (turn by pi/2 when w > reorient_ratio l +
//      reorient_margin);
//   5. motion, from measured frames only (coasting predictions are no evidence): Moving after
//      moving_frames consecutive updates with speed >= moving_speed and a velocity significant
//      at chi-square(2) > moving_chi2, and a net displacement >= min_displacement between the
//      mean of the first and of the latest `displacement_samples` measured centres (a static
//      object whose centre jumps with its visible part has none); Static after static_frames
//      consecutive updates with speed < static_speed. Tracks fed by clusters longer than
//      structure_length are structure and never Moving (the pier edges of the seed's Fig. 8).

#include <deque>
#include <functional>
#include <optional>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/fusion/obstacle.hpp"
#include "liotrack/fusion/obstacle_kalman_filter.hpp"
#include "liotrack/fusion/obstacle_measurement.hpp"
#include "liotrack/core/assignment.hpp"

namespace liotrack {

struct ObstacleTrackManagerConfig {
  ObstacleKfConfig kf;
  double gate_chi2 = 13.8;            ///< Mahalanobis^2 gate (chi-square 2 dof, 99.9 %)
  double completion_sigma = 0.5;      ///< m, extra centre uncertainty of a measurement in the gate
  double max_distance = 6.0;          ///< m, hard centre-distance gate
  bool class_gate = true;             ///< only same-class pairs
  AssignmentMethod assignment = AssignmentMethod::Optimal;
  int min_hits = 3;                   ///< updates to confirm
  int max_misses = 5;                 ///< frames a confirmed track coasts before deletion
  int tentative_max_misses = 0;       ///< frames a tentative track may miss
  double heading_speed = 1.0;         ///< m/s, above it the heading follows the course
  double moving_speed = 1.0;          ///< m/s
  double moving_chi2 = 9.2;           ///< velocity significance (chi-square 2 dof, 99 %)
  int moving_frames = 5;
  double min_displacement = 2.0;      ///< m, net motion of the measured centres to be Moving
  int displacement_samples = 5;       ///< measured centres averaged at each end
  double static_speed = 0.5;          ///< m/s
  int static_frames = 5;
  double structure_length = 15.0;     ///< m, visible length that marks structure
  double reorient_ratio = 1.2;        ///< a slow track turns by pi/2 when w > ratio * l + margin
  double reorient_margin = 0.3;       ///< m
  bool report_tentative = false;      ///< also report tentative tracks
  bool birth_from_truncated = false;  ///< start tracks from boxes cut by the image border
  bool partial_view_gate = true;      ///< a partial view of a confirmed track may lie anywhere on it

  template <class V>
  void fields(V& v) {
    v("kf", kf, "Kalman filter noise");
    v("gate_chi2", gate_chi2, "Mahalanobis^2 association gate");
    v("completion_sigma", completion_sigma, "m, extra centre uncertainty in the gate");
    v("max_distance", max_distance, "m, hard centre-distance gate");
    v("class_gate", class_gate, "associate same-class pairs only");
    v("assignment", assignment, "optimal|greedy", kAssignmentMethodNames);
    v("min_hits", min_hits, "updates to confirm a track");
    v("max_misses", max_misses, "frames a confirmed track coasts");
    v("tentative_max_misses", tentative_max_misses, "frames a tentative track may miss");
    v("heading_speed", heading_speed, "m/s, speed above which the heading follows the course");
    v("moving_speed", moving_speed, "m/s, speed of a moving obstacle");
    v("moving_chi2", moving_chi2, "chi-square(2) significance of the velocity to be moving");
    v("moving_frames", moving_frames, "consecutive frames to become moving");
    v("min_displacement", min_displacement, "m, net motion of the measured centres to be moving");
    v("displacement_samples", displacement_samples, "measured centres averaged at each end");
    v("static_speed", static_speed, "m/s, speed below which a track counts as at rest");
    v("static_frames", static_frames, "consecutive frames to become static");
    v("structure_length", structure_length, "m, visible length that marks static structure");
    v("reorient_ratio", reorient_ratio, "a slow track turns by 90 deg when w > ratio * l + margin");
    v("reorient_margin", reorient_margin, "m, margin of the re-orientation test");
    v("report_tentative", report_tentative, "report tentative tracks too");
    v("birth_from_truncated", birth_from_truncated, "start tracks from boxes cut by the image border");
    v("partial_view_gate", partial_view_gate, "gate: a partial view of a confirmed track may lie anywhere along it");
  }
  void validate() const;
};

/// What a refiner may use of a matched track.
struct TrackHint {
  int id = -1;
  Vec2 position = Vec2::Zero();   ///< m, predicted
  Vec2 velocity = Vec2::Zero();   ///< m/s
  double heading = 0.0;           ///< rad
  Vec2 size = Vec2::Zero();       ///< m, filtered visible (length, width)
  bool confirmed = false;
};

/// Gives the rectangle a matched measurement updates its track with (e.g. moving the older
/// sweeps' points by the track's velocity and completing the hidden extent with its heading).
using MeasurementRefiner = std::function<CompletedRect(const ObstacleMeasurement&, const TrackHint&)>;

class ObstacleTrackManager {
 public:
  explicit ObstacleTrackManager(const ObstacleTrackManagerConfig& config = {});

  /// One frame at time t (s). Uses m.completed of each measurement for association and, without
  /// a refiner, for the update. Throws std::invalid_argument when t is not finite; a t not after
  /// the previous step restarts the tracker (documented skip: the caller warns).
  std::vector<Obstacle> step(double t, const std::vector<ObstacleMeasurement>& measurements,
                             const MeasurementRefiner& refine = {});

  /// Tracks alive after the last step, reported or not.
  [[nodiscard]] std::vector<Obstacle> tracks() const;
  [[nodiscard]] const ObstacleHistories& histories() const { return histories_; }
  [[nodiscard]] const ObstacleTrackManagerConfig& config() const { return config_; }
  void reset();

 private:
  struct Track {
    explicit Track(const ObstacleKfConfig& kf_config) : kf(kf_config) {}
    int id = -1;
    ObjectClass cls = ObjectClass::Unknown;
    ObstacleKalmanFilter kf;
    bool confirmed = false;
    bool structure = false;
    int hits = 0;
    int misses = 0;
    int moving_count = 0;
    int static_count = 0;
    MotionState motion = MotionState::Unknown;
    std::vector<Vec2> first_centres;       // the first displacement_samples measured centres
    std::deque<Vec2> last_centres;         // the latest ones
    Vec2 prior = Vec2::Zero();            // class footprint (length, width)
    int detection_index = -1;
    int label_track_id = -1;
    double score = 0.0;
    std::vector<ObstacleSample> pending;  // samples before confirmation
  };
  [[nodiscard]] Obstacle to_obstacle(const Track& tr) const;
  void update_motion(Track& tr, bool measured);
  static void reorient(Track& tr, double quarter);
  void record(Track& tr, double t, bool measured);

  ObstacleTrackManagerConfig config_;
  std::vector<Track> tracks_;
  ObstacleHistories histories_;
  std::optional<double> t_;
  int next_id_ = 1;
};

}  // namespace liotrack
