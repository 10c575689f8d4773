#pragma once
// One tracked object: its lifecycle, its motion state (the ESKF of LIO-Track and its ablations,
// or the AB3DMOT Kalman filter) and its spatial-temporal corridor (seed 000, Eq. 14).
//
// Lifecycle: a detection that matches no track starts a Tentative track (hits = 1). A track is
// Confirmed once it has min_hits hits; a confirmed track that misses a frame is Lost (it coasts
// on its motion model) and Confirmed again at its next hit. A track is deleted when its
// consecutive misses reach max_age (tentative_max_age while tentative). Ids are handed out
// in birth order from 0 and never reused within a Tracker.

#include <cstdint>
#include <variant>
#include <vector>

#include "liotrack/io/object.hpp"
#include "liotrack/tracking/ab3dmot_filter.hpp"
#include "liotrack/tracking/association.hpp"
#include "liotrack/tracking/box_size_filter.hpp"
#include "liotrack/tracking/object_eskf.hpp"

namespace liotrack {

enum class TrackStatus : std::uint8_t { Tentative, Confirmed, Lost };

/// One point of the spatial-temporal corridor T = {T_world_obj^i, BBox_i, t_i} (Eq. 14), in the
/// tracking frame, recorded at every update (posterior state).
struct CorridorPoint {
  SE3 T_world_obj;
  Box3 box;
  double t = 0.0;  ///< s
  bool fast = false;  ///< the fast/slow flag at that time
};

struct Track {
  int id = -1;
  ObjectClass cls = ObjectClass::Unknown;
  TrackStatus status = TrackStatus::Tentative;
  int hits = 0;          ///< updates with a detection, birth included
  int misses = 0;        ///< consecutive frames without a detection
  int age = 0;           ///< frames since birth
  int moving_updates = 0;  ///< updates at which the track was fast (the corridor's "in motion" count)
  double t_birth = 0.0;  ///< s
  double t_update = 0.0; ///< s, last update
  double t_predict = 0.0;///< s, time of the current state
  double score = 0.0;    ///< score of the last detection
  double score_sum = 0.0;  ///< sum of the scores of its detections (mean: score_sum / hits)
  FastSlowState motion_class;  ///< fast/slow with hysteresis (slow: NDD, fast: pose difference)
  int backward_updates = 0;    ///< consecutive updates moving backwards (heading consistency)
  Vec3 p_birth = Vec3::Zero(); ///< birth detection's centre in the tracking frame (motion confirmation)
  int motion_streak = 0;       ///< consecutive updates that passed the motion test
  bool motion_confirmed = false; ///< passed it motion_updates times in a row once (latched until death)

  std::variant<ObjectEskf, Ab3dmotFilter> filter;  ///< ESKF family, or the AB3DMOT baseline
  BoxSizeFilter size;                               ///< ESKF family only (AB3DMOT keeps it in x)
  SE3 T_world_last;      ///< posterior (or observed) pose at t_update, for finite differences
  std::vector<CorridorPoint> corridor;

  [[nodiscard]] bool fast() const { return motion_class.fast; }
  /// Current pose in the tracking frame (upright from the box for AB3DMOT).
  [[nodiscard]] SE3 pose() const;
  /// Current box in the tracking frame.
  [[nodiscard]] Box3 box() const;
  /// Linear velocity in the tracking frame (m/s); `frame_period` converts AB3DMOT's units.
  [[nodiscard]] Vec3 velocity(double frame_period) const;
  [[nodiscard]] const ObjectEskf* eskf() const { return std::get_if<ObjectEskf>(&filter); }
  [[nodiscard]] const Ab3dmotFilter* ab3dmot() const { return std::get_if<Ab3dmotFilter>(&filter); }
};

}  // namespace liotrack
