#pragma once
// Dynamic-point removal with the objects' spatial-temporal corridors (seed 000, Sec. III-C,
// Eq. 14): T = {T_world_obj^i, BBox_i, t_i}. Once a track has been in motion for more
// than k updates, points inside its boxes (grown by a margin) at the points' own capture times
// are removed:
//   online   per sweep, before registration and map insertion: the boxes of the moving tracks
//            predicted to each point's time with the CLAV model (Eq. 1);
//   offline  over the finished map: the box at a point's time interpolated along the whole
//            corridor, which also covers the times the object stood still, before and after
//            it moved (stop-and-go at a junction, the paper's Fig. 4); beyond the corridor's
//            ends (before the track was born, after it was lost) the end box moves on with the
//            end segment's velocity (Eq. 1) for max_extrapolation s. Online filtering cannot
//            remove a stop that came before the track was known to move. The accumulated map
//            checks each sweep once more map_latency s later (a fixed lag, as the smoother's
//            window): the first k updates of a track that turned dynamic since then go too.
// "In motion" is the corridor's own test (ESKF speed above moving_speed), not the tracker's
// fast/slow class: pedestrians rarely exceed the fast threshold (2 m/s) but do move.

#include <cstdint>
#include <span>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/geometry/point_cloud.hpp"
#include "liotrack/tracking/track.hpp"

namespace liotrack {

struct CorridorConfig {
  bool online = true;          ///< filter every sweep before registration
  bool offline = true;         ///< filter the finished map
  int k_steps = 3;             ///< a track is dynamic once it moved at more than k updates
  double moving_speed = 0.5;   ///< m/s, an update counts as "in motion" above this ESKF speed
  double margin = 0.5;         ///< m, boxes grow by this on every side
  /// m: outside the box's footprint grown by ground_margin a point is removed only this far
  /// above the box's bottom or higher, so that the ground around a vehicle stays; under that
  /// footprint the box reaches down by the full margin (wheels, a low box estimate).
  double ground_clearance = 0.1;
  double ground_margin = 0.2;  ///< m, footprint growth within which low points are still removed (registration input)
  /// m, the same for the map (its online flags and the offline filter): the ground next to a
  /// vehicle is static structure the map keeps, while registration loses nothing by leaving it
  /// out; 5 cm still takes the feet and wheels just outside a noisy footprint (docs/lio_track.md).
  double map_ground_margin = 0.05;
  double time_margin = 0.1;    ///< s, boxes also grow by |v| times this along their axes
  double max_coast = 0.5;      ///< s, online: tracks not updated for longer are not used
  double max_extrapolation = 1.0;   ///< s, offline: a corridor reaches this far before/after its ends (CLAV)
  double max_gap = 1.0;        ///< s, offline: longer gaps between corridor points are not bridged
  /// s, online: the accumulated map checks each sweep's points once more, this long after
  /// capture, against the corridors known by then (the tracks that turned dynamic in the
  /// meantime; 0 = at capture only). The registration input is filtered at capture either way.
  double map_latency = 1.0;
  /// online: registration also leaves out the points in the boxes of every track updated within
  /// max_coast, moving or not (the map still loses only the dynamic ones). A vehicle that is
  /// about to move, or moves before its track has k updates in motion, cannot drag the ego;
  /// standing objects constrain the ego through their detection factors instead.
  bool registration_all_tracks = true;
  /// m, offline and in the online map's latency check: corridors that follow one another (the
  /// later starts within max_gap after the earlier ends, of the same class, within this
  /// distance of where the earlier one was heading) are joined into one (0 = off); see
  /// stitch_corridors(). The registration input is not affected.
  double stitch_gate = 2.0;
  /// m: a joined corridor whose first and last centres are this far apart, at a mean
  /// speed above moving_speed, is dynamic even if its tracks never were.
  double stitch_displacement = 3.0;
  /// s: where a corridor heads, for stitching, is its chain's mean velocity over this long
  /// before its end (its earlier parts included; 0 = its own last segment).
  double stitch_velocity_window = 1.0;

  template <class V>
  void fields(V& v) {
    v("online", online, "remove dynamic points before registration");
    v("offline", offline, "remove dynamic points from the finished map");
    v("k_steps", k_steps, "updates in motion before a track's points are removed");
    v("moving_speed", moving_speed, "m/s, speed from which an update counts as in motion");
    v("margin", margin, "m, box growth on every side");
    v("ground_clearance", ground_clearance, "m, above the box bottom: lowest point removed outside the footprint");
    v("ground_margin", ground_margin, "m, footprint growth within which low points are still removed (registration)");
    v("map_ground_margin", map_ground_margin, "m, the same for the map (online flags, offline filter)");
    v("time_margin", time_margin, "s, box growth by |velocity| times this (detection timing)");
    v("max_coast", max_coast, "s, online: age of the last update of a track used");
    v("max_extrapolation", max_extrapolation, "s, offline: reach beyond the corridor's ends");
    v("max_gap", max_gap, "s, offline: longest gap bridged by interpolation");
    v("map_latency", map_latency, "s, online: delay of the map's second corridor check (0 = none)");
    v("registration_all_tracks", registration_all_tracks, "online: registration leaves out every tracked box, moving or not");
    v("stitch_gate", stitch_gate, "m, map: distance within which consecutive corridors are joined (0 = off)");
    v("stitch_displacement", stitch_displacement, "m, map: net travel that makes a joined corridor dynamic");
    v("stitch_velocity_window", stitch_velocity_window, "s, map: a corridor's heading is its chain's mean velocity over this span");
  }
  void validate() const;
};

/// A moving track's state for the online filter: its pose at t, body velocity xi (Eq. 2) and size.
struct MovingObject {
  int id = -1;
  SE3 T_world_obj;
  Vec6 xi = Vec6::Zero();
  Vec3 size = Vec3::Ones();  ///< m (l, w, h)
  double t = 0.0;            ///< s
};

/// The corridor of one track (Eq. 14), time-ordered, and at how many updates it was in motion
/// (ESKF speed > CorridorConfig::moving_speed).
struct ObjectCorridor {
  int id = -1;
  ObjectClass cls = ObjectClass::Unknown;
  std::vector<CorridorPoint> points;
  int moving_updates = 0;
};

/// Tracklet stitching (for the map: offline, and the online latency check on the corridors
/// known at the time). A track that is detected only now and then dies as a tentative
/// track at its first miss and is born again under a new id, so none of its short corridors
/// ever counts as moving. A corridor P may precede a corridor C when P ends before C begins, at
/// most max_gap earlier, both of the same class, and P's end, moved on at P's heading, lies
/// within stitch_gate of C's first centre in the ground plane. P's heading is the mean velocity
/// of the chain that ends in P (P and the corridors already joined before it) over its last
/// stitch_velocity_window seconds; a single point without predecessor stands. The corridors
/// are linked in order of their start times, those that start at the same time nearest
/// first; each corridor has at most one predecessor and one successor. A joined corridor carries the id of its first part, every
/// point in time order and the sum of the moving updates; when its first and last centres lie at least stitch_displacement apart and its
/// mean speed between them exceeds moving_speed, it gets at least k_steps + 1 (dynamic).
/// Corridors without a partner are returned as they are. stitch_gate 0 returns the input.
[[nodiscard]] std::vector<ObjectCorridor> stitch_corridors(std::span<const ObjectCorridor> corridors,
                                                           const CorridorConfig& config);

class CorridorFilter {
 public:
  /// Throws ConfigError for an invalid config.
  explicit CorridorFilter(const CorridorConfig& config);

  /// Online: flags (1 keep, 0 remove) for a sweep in the LiDAR frame at `stamp`, its points at
  /// T_world_lidar; point i was captured at stamp + sweep.time[i] (at the stamp without times).
  [[nodiscard]] std::vector<std::uint8_t> filter_sweep(const PointCloud& sweep, double stamp,
                                                       const SE3& T_world_lidar,
                                                       std::span<const MovingObject> objects) const;

  /// Offline: flags (1 removed) for world points captured at `times` (s), from the corridors of
  /// the tracks with more than k_steps moving updates. Throws std::invalid_argument when the
  /// lengths differ.
  [[nodiscard]] std::vector<std::uint8_t> filter_map(std::span<const Vec3> points_world,
                                                     std::span<const double> times,
                                                     std::span<const ObjectCorridor> corridors) const;

  /// The filter of the map: this one with ground_margin = map_ground_margin.
  [[nodiscard]] CorridorFilter for_map() const;

  /// Whether a track with this many moving updates is dynamic (moving_updates > k_steps).
  [[nodiscard]] bool dynamic(int moving_updates) const { return moving_updates > config_.k_steps; }
  [[nodiscard]] const CorridorConfig& config() const { return config_; }
  /// Growth of a box moving with body velocity xi: time_margin |v| per axis (m).
  [[nodiscard]] Vec3 motion_margin(const Vec6& xi) const;

 private:
  CorridorConfig config_;
  Vec2 ground_;  // ground_clearance, ground_margin
};

}  // namespace liotrack
