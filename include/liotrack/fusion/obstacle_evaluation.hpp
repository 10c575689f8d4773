#pragma once
// The obstacle tracker's output against labelled 3D boxes, in the bird's-eye plane of the
// inertial frame (what `liotrack fuse` prints and writes to summary.json).
//
// Per frame:
//  1. every reported obstacle (confirmed; coasting too with include_coasting) is matched one to
//     one to the labelled objects of the frame (every class but DontCare, at any range: an
//     obstacle on an unscored object is not a false report) by optimal assignment on the
//     bird's-eye centre distance, pairs farther than match_distance forbidden;
//  2. scored labels: the evaluated classes, within max_range of the sensor (horizontal distance
//     in the LiDAR frame) and, with require_in_image, with an image box (in the camera's view);
//  3. per match of a scored label: centre error |p_obstacle - p_label|; heading error, the full
//     angle for a moving label (speed >= moving_speed: the course is known) and modulo 180 deg
//     otherwise (a box is symmetric); length and width errors (estimate - label);
//  4. per labelled object over its scored frames: frames matched, distinct obstacle ids, id
//     switches (the matched id differs from the one of its previous match, as CLEAR MOT);
//  5. false moving reports: measured obstacles (Confirmed: updated this frame) reported Moving
//     with no moving label (speed >= moving_speed) within match_distance: static structure, a
//     moored boat or a ghost reported as moving (a second track on a moving boat is not
//     counted). Coasting ones are counted apart: a prediction, e.g. of a track whose label
//     vanished (the simulator removes boats that would collide once they are > 40 m away). So
//     are measured ones whose box carries the ground-truth id (Detection2D::track_id) of a label
//     that is moving in this frame, or in the previous one when it vanished in this one: a
//     moving boat's track farther than match_distance from its label (misplaced_moving_reports,
//     a position error, not static structure).
// A frame without a platform pose (ObstacleFrame::has_pose false) scores its labels as misses.

#include <span>
#include <string>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/fusion/obstacle.hpp"
#include "liotrack/io/object.hpp"

namespace liotrack {

struct ObstacleEvalConfig {
  double max_range = 50.0;         ///< m, labels farther from the sensor are not scored
  double match_distance = 3.0;     ///< m, largest centre distance of a match
  double moving_speed = 0.5;       ///< m/s, a label at least this fast is moving
  bool require_in_image = true;    ///< score only labels with an image box
  bool include_coasting = true;    ///< coasting obstacles are matched and scored too
  std::vector<std::string> classes;  ///< evaluated classes (KITTI spelling); empty = all
  std::vector<double> range_edges{0.0, 10.0, 20.0, 30.0, 40.0, 50.0};  ///< m, bins [e_k, e_k+1)

  template <class V>
  void fields(V& v) {
    v("max_range", max_range, "m, labels farther from the sensor are not scored");
    v("match_distance", match_distance, "m, largest obstacle-to-label centre distance of a match");
    v("moving_speed", moving_speed, "m/s, labels at least this fast count as moving");
    v("require_in_image", require_in_image, "score only labels seen by the camera (with an image box)");
    v("include_coasting", include_coasting, "match and score coasting obstacles too");
    v("classes", classes, "evaluated classes (empty = all), e.g. [Car, Van, Pedestrian, Cyclist]");
    v("range_edges", range_edges, "m, increasing edges of the range bins");
  }
  void validate() const;
};

/// One scored label matched to an obstacle.
struct ObstacleMatch {
  std::size_t frame = 0;          ///< index into the evaluated frames
  int label_id = -1;
  int obstacle_id = -1;
  ObjectClass cls = ObjectClass::Unknown;
  bool moving = false;            ///< the label's speed >= moving_speed
  double range = 0.0;             ///< m
  double centre_error = 0.0;      ///< m
  double heading_error = 0.0;     ///< rad, >= 0 (full angle when moving, else modulo pi)
  double length_error = 0.0;      ///< m, estimate - label
  double width_error = 0.0;       ///< m
};

/// A row of the evaluation table (all, one class or one range bin).
struct ObstacleEvalRow {
  std::string name;
  std::size_t labelled = 0;          ///< scored label samples
  std::size_t matched = 0;
  std::size_t objects = 0;           ///< distinct scored label ids
  std::size_t tracked_objects = 0;   ///< of them matched at least once
  std::size_t obstacle_ids = 0;      ///< distinct obstacle ids matched to them
  std::size_t id_switches = 0;
  double centre_median = 0.0;        ///< m (NaN without matches, as every statistic below)
  double centre_mean = 0.0;          ///< m
  double centre_p90 = 0.0;           ///< m, 90th percentile (linear interpolation)
  double heading_median = 0.0;       ///< rad
  double length_median = 0.0;        ///< m, median |length error|
  double width_median = 0.0;         ///< m, median |width error|
  [[nodiscard]] double recall() const { return labelled ? double(matched) / double(labelled) : 0.0; }
};

/// One labelled object over its scored frames.
struct LabelledObjectSummary {
  int id = -1;
  ObjectClass cls = ObjectClass::Unknown;
  bool moving = false;               ///< moving in any scored frame
  std::size_t frames = 0;            ///< scored frames
  std::size_t matched = 0;
  std::vector<int> obstacle_ids;     ///< distinct, in order of first match
  std::size_t id_switches = 0;
  double min_range = 0.0;            ///< m
  double centre_median = 0.0;        ///< m, NaN when never matched
  double heading_median = 0.0;       ///< rad
};

struct ObstacleEvaluation {
  ObstacleEvalRow all;
  ObstacleEvalRow moving;                  ///< the label samples at least moving_speed fast
  std::vector<ObstacleEvalRow> by_class;   ///< classes in ObjectClass order
  std::vector<ObstacleEvalRow> by_range;   ///< one per bin of range_edges
  std::vector<LabelledObjectSummary> objects;  ///< by increasing id
  std::vector<ObstacleMatch> matches;
  std::size_t reported = 0;                ///< obstacle samples taking part in the matching
  std::size_t reported_ids = 0;            ///< their distinct ids
  std::size_t unmatched_reports = 0;       ///< samples matched to no label
  std::size_t false_moving_reports = 0;    ///< measured Moving samples without a moving label near
  std::vector<int> false_moving_ids;       ///< their distinct obstacle ids, increasing
  std::size_t false_moving_coasting = 0;   ///< coasting Moving samples without a moving label near
  std::size_t misplaced_moving_reports = 0;  ///< measured Moving samples off their box's moving label
};

/// `labels[k]` are the labelled objects of `frames[k]` in its LiDAR frame (Frame::objects_gt,
/// with velocity for the moving test). Throws std::invalid_argument for different lengths and
/// ConfigError for a bad configuration.
[[nodiscard]] ObstacleEvaluation evaluate_obstacles(std::span<const ObstacleFrame> frames,
                                                    std::span<const std::vector<Object3D>> labels,
                                                    const ObstacleEvalConfig& config = {});

}  // namespace liotrack
