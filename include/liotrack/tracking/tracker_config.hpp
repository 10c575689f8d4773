#pragma once
// Configuration of the multi-object tracker: the method (LIO-Track, its Table III ablations,
// the AB3DMOT baseline), per-class lifecycle and gates, and the shared parts.

#include <cstdint>

#include "liotrack/geometry/box_gaussian.hpp"
#include "liotrack/io/object.hpp"
#include "liotrack/tracking/ab3dmot_filter.hpp"
#include "liotrack/core/assignment.hpp"
#include "liotrack/tracking/object_eskf.hpp"

namespace liotrack {

enum class TrackerMethod : std::uint8_t {
  LioTrack,     ///< ESKF + NDD for slow / pose difference for fast objects (the full method)
  NoEskf,       ///< Table III "w/o ESKF, w/ NDD": CLAV prediction, the state jumps to each detection
  NoNdd,        ///< Table III "w/ ESKF, w/o NDD": pose difference for every object
  NoEskfNoNdd,  ///< Table III "w/o ESKF, w/o NDD"
  Ab3dmot,      ///< linear KF on the box, 3D GIoU (or centre distance), AB3DMOT's lifecycle
};

inline constexpr EnumNames<TrackerMethod, 5> kTrackerMethodNames{{
    {TrackerMethod::LioTrack, "lio_track"},
    {TrackerMethod::NoEskf, "no_eskf"},
    {TrackerMethod::NoNdd, "no_ndd"},
    {TrackerMethod::NoEskfNoNdd, "no_eskf_no_ndd"},
    {TrackerMethod::Ab3dmot, "ab3dmot"},
}};

/// AB3DMOT's affinity per class: 3D GIoU (cars, pedestrians) or 3D centre distance (cyclists).
enum class BaselineMetric : std::uint8_t { Giou3d, Distance3d };
inline constexpr EnumNames<BaselineMetric, 2> kBaselineMetricNames{{
    {BaselineMetric::Giou3d, "giou_3d"},
    {BaselineMetric::Distance3d, "dist_3d"},
}};

/// Parameters of one class group (car: Car Van Truck Tram; pedestrian: Pedestrian
/// Person_sitting; cyclist: Cyclist; other: Misc Boat Buoy).
struct ClassTrackingConfig {
  int min_hits = 3;          ///< detections (birth included) before a track is confirmed
  int max_age = 5;           ///< consecutive missed frames at which a track is deleted
  int tentative_max_age = 1; ///< the same for a tentative track
  double max_center_distance = 6.0;  ///< m, bird's-eye centre distance beyond which no pair is tried
  double ndd_gate = 4.0;             ///< NDD above which a slow pair is forbidden
  double mahalanobis_gate = 18.47;   ///< r_F^T S^-1 r_F above which a fast pair is forbidden (chi2 4 dof, 99.9 %)
  double fast_speed_enter = 2.0;     ///< m/s, a slow track becomes fast above this speed
  double fast_speed_exit = 1.0;      ///< m/s, a fast track becomes slow below this speed
  double heading_flip_speed = 1.5;   ///< m/s, moving backwards faster than this ...
  int heading_flip_frames = 3;       ///< ... for this many updates turns the track's heading by pi
  double size_obs_sigma = 0.3;       ///< m, detection size noise
  double size_process_sigma = 0.02;  ///< m per update, random walk of the filtered size
  AssignmentMethod assignment = AssignmentMethod::Optimal;
  BaselineMetric baseline_metric = BaselineMetric::Giou3d;  ///< ab3dmot only
  double giou_gate = -0.2;           ///< ab3dmot: GIoU below which a pair is forbidden
  double distance_gate = 2.0;        ///< m, ab3dmot with dist_3d: centre distance gate
  // Score thresholds of the class, each combined with the global one of TrackerConfig (the
  // larger applies); -1e9 adds nothing.
  double high_score = -1e9;    ///< detections scoring at least max(this, global) start tracks (stage 1)
  double low_score = -1e9;     ///< detections scoring below max(this, global) are dropped
  double report_score = -1e9;  ///< a track is reported only while the mean score of its detections
                               ///< is at least this (an online form of AB3DMOT's track filter)
  // Motion confirmation (off while motion_updates is 0): a track is reported only once it has
  // passed the motion test at motion_updates consecutive updates, and from then on until it
  // dies, whatever it does. The test, bird's-eye in the tracking frame, at an update with
  // filtered position p_k and velocity v_k: |p_k - p_birth| > motion_displacement (p_birth: the
  // birth detection), |v_k| > motion_speed, and the filtered position over the last
  // motion_window updates moved along v_k by at least motion_consistency * |v_k| * (t_k - t_k-w)
  // (the velocity is borne out by the positions: a jump of the box centre, a partial view
  // completed, makes the ESKF speed high for a while but not the displacement that follows).
  // Static objects are never reported: meant for the world frame (with ego poses).
  int motion_updates = 0;            ///< consecutive moving updates before the first report; 0 = off
  double motion_displacement = 1.0;  ///< m, filtered position from the birth detection
  double motion_speed = 1.0;         ///< m/s, filtered (ESKF) speed
  int motion_window = 3;             ///< updates over which the displacement must bear out the speed
  double motion_consistency = 0.5;   ///< fraction of |v| * dt the displacement must reach along v
  EskfConfig eskf;                   ///< motion and observation noise of the class

  template <class V>
  void fields(V& v) {
    v("min_hits", min_hits, "detections before a track is confirmed (birth included)");
    v("max_age", max_age, "consecutive missed frames at which a track is deleted");
    v("tentative_max_age", tentative_max_age, "missed frames at which a tentative track is deleted");
    v("max_center_distance", max_center_distance, "m, BEV centre distance pre-gate");
    v("ndd_gate", ndd_gate, "NDD gate for slow objects (Eq. 17)");
    v("mahalanobis_gate", mahalanobis_gate, "squared Mahalanobis gate of the pose difference");
    v("fast_speed_enter", fast_speed_enter, "m/s, slow -> fast above");
    v("fast_speed_exit", fast_speed_exit, "m/s, fast -> slow below");
    v("heading_flip_speed", heading_flip_speed, "m/s, backward speed that turns the heading");
    v("heading_flip_frames", heading_flip_frames, "updates of backward motion before turning");
    v("size_obs_sigma", size_obs_sigma, "m, detection size noise");
    v("size_process_sigma", size_process_sigma, "m per update, size random walk");
    v("assignment", assignment, "optimal|greedy", kAssignmentMethodNames);
    v("baseline_metric", baseline_metric, "giou_3d|dist_3d (ab3dmot)", kBaselineMetricNames);
    v("giou_gate", giou_gate, "GIoU gate (ab3dmot)");
    v("distance_gate", distance_gate, "m, centre distance gate (ab3dmot dist_3d)");
    v("high_score", high_score, "class score from which detections start tracks (max with the global)");
    v("low_score", low_score, "class score below which detections are dropped (max with the global)");
    v("report_score", report_score, "smallest mean detection score of a reported track");
    v("motion_updates", motion_updates, "consecutive moving updates before a track is reported, 0 = off");
    v("motion_displacement", motion_displacement, "m, BEV distance from the birth detection that counts as moving");
    v("motion_speed", motion_speed, "m/s, BEV filtered speed that counts as moving");
    v("motion_window", motion_window, "updates over which the displacement must bear out the speed");
    v("motion_consistency", motion_consistency, "fraction of speed * time the displacement must reach");
    v("eskf", eskf, "ESKF noise");
  }
  /// Throws ConfigError naming the field, prefixed with `prefix` ("car" -> "car.max_age").
  void validate(const char* prefix = "") const;
};

ClassTrackingConfig default_car_config();
ClassTrackingConfig default_pedestrian_config();
ClassTrackingConfig default_cyclist_config();

struct TrackerConfig {
  TrackerMethod method = TrackerMethod::LioTrack;
  double frame_period = 0.1;  ///< s, nominal frame spacing; longer gaps count as missed frames
  double high_score = 1.0;    ///< detections scoring at least this start tracks (stage 1)
  double low_score = -1e9;    ///< detections below are dropped; [low, high) extend tracks (stage 2)
  bool second_stage = true;   ///< associate low-score detections to unmatched confirmed tracks
  bool confirmed_first = true; ///< confirmed/lost tracks take high-score detections before tentative ones
  bool report_lost = false;   ///< also report coasting (lost) tracks, with their prediction
  bool report_warmup = false; ///< report tentative tracks in the first min_hits frames (AB3DMOT)
  int max_corridor_length = 0;  ///< corridor points kept per track (Eq. 14); 0 keeps all
  BoxGaussianConfig ndd;        ///< box -> Gaussian for NDD (Eqs. 15-16)
  Ab3dmotFilterConfig ab3dmot;  ///< the baseline's Kalman filter
  ClassTrackingConfig car = default_car_config();
  ClassTrackingConfig pedestrian = default_pedestrian_config();
  ClassTrackingConfig cyclist = default_cyclist_config();
  ClassTrackingConfig other = default_car_config();

  template <class V>
  void fields(V& v) {
    v("method", method, "lio_track|no_eskf|no_ndd|no_eskf_no_ndd|ab3dmot", kTrackerMethodNames);
    v("frame_period", frame_period, "s, nominal frame spacing");
    v("high_score", high_score, "score from which detections start tracks");
    v("low_score", low_score, "score below which detections are dropped");
    v("second_stage", second_stage, "associate low-score detections to confirmed tracks");
    v("confirmed_first", confirmed_first, "confirmed tracks before tentative ones in stage 1");
    v("report_lost", report_lost, "report coasting tracks");
    v("report_warmup", report_warmup, "report tentative tracks in the first min_hits frames");
    v("max_corridor_length", max_corridor_length, "corridor points per track, 0 = all");
    v("ndd", ndd, "box Gaussian of the NDD");
    v("ab3dmot", ab3dmot, "AB3DMOT Kalman filter");
    v("car", car, "Car, Van, Truck, Tram");
    v("pedestrian", pedestrian, "Pedestrian, Person_sitting");
    v("cyclist", cyclist, "Cyclist");
    v("other", other, "Misc, Boat, Buoy");
  }
  /// Throws ConfigError naming the field (e.g. "car.max_age").
  void validate() const;

  /// The parameters of a class; nullptr for Unknown and DontCare (not tracked).
  [[nodiscard]] const ClassTrackingConfig* for_class(ObjectClass cls) const;

  /// A complete configuration for a method; for ab3dmot, AB3DMOT's KITTI/PointRCNN values
  /// (car: Hungarian, GIoU >= -0.2, min_hits 3, max_age 2; pedestrian: greedy, GIoU >= -0.4,
  /// 1, 4; cyclist: Hungarian, distance <= 2 m, 3, 4), no score split, one joint assignment
  /// of all tracks, lost tracks reported.
  [[nodiscard]] static TrackerConfig preset(TrackerMethod method);

  /// preset(method) with the lifecycle and score thresholds tuned on KITTI tracking with the
  /// PointRCNN detections (car: min_hits 2, max_age 10, low_score 0, report_score 2;
  /// pedestrian: high_score 2, report_score 2). ab3dmot keeps AB3DMOT's own values. The
  /// default of `liotrack track`; the library defaults stay those of preset().
  [[nodiscard]] static TrackerConfig kitti_pointrcnn(TrackerMethod method);

  /// preset(method) for the classical detector's "harbour" preset on water (issue 12): Boat
  /// (class group other) tracks start from every detection (high_score 0) and are reported
  /// only once they have been seen moving (motion_updates 5, motion_displacement 1 m,
  /// motion_speed 1 m/s, motion_window 3, motion_consistency 0.5): pier edges, quay walls and
  /// moored boats do not become tracks. The other classes are preset(method)'s. ab3dmot is
  /// returned as preset(ab3dmot). = with_harbour_boats(preset(method)).
  [[nodiscard]] static TrackerConfig harbour(TrackerMethod method);
  /// `base` with the harbour's Boat rules above; the other classes keep base's start
  /// thresholds (the global one becomes their own). The tracker of `liotrack run --sim-scene
  /// harbour` is with_harbour_boats of the CLI's classical-detector tracker.
  [[nodiscard]] static TrackerConfig with_harbour_boats(TrackerConfig base);
};

}  // namespace liotrack
