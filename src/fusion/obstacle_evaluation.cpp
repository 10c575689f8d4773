#include "liotrack/fusion/obstacle_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

#include "liotrack/core/assignment.hpp"

namespace liotrack {

namespace {


// Linear interpolation between the order statistics (numpy's default quantile).
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

double mean(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  double s = 0.0;
  for (const double x : v) s += x;
  return s / static_cast<double>(v.size());
}

// Accumulates one row: scored samples, matches and the per-object id sequences.
struct RowAccumulator {
  std::size_t labelled = 0;
  std::vector<double> centre, heading, length, width;
  std::set<int> objects, tracked, obstacle_ids;
  std::size_t id_switches = 0;

  void add_scored(int label_id) {
    ++labelled;
    objects.insert(label_id);
  }
  void add_match(const ObstacleMatch& m, bool id_switch) {
    centre.push_back(m.centre_error);
    heading.push_back(m.heading_error);
    length.push_back(std::abs(m.length_error));
    width.push_back(std::abs(m.width_error));
    tracked.insert(m.label_id);
    obstacle_ids.insert(m.obstacle_id);
    if (id_switch) ++id_switches;
  }
  [[nodiscard]] ObstacleEvalRow row(std::string name) const {
    ObstacleEvalRow r;
    r.name = std::move(name);
    r.labelled = labelled;
    r.matched = centre.size();
    r.objects = objects.size();
    r.tracked_objects = tracked.size();
    r.obstacle_ids = obstacle_ids.size();
    r.id_switches = id_switches;
    r.centre_median = quantile(centre, 0.5);
    r.centre_mean = mean(centre);
    r.centre_p90 = quantile(centre, 0.9);
    r.heading_median = quantile(heading, 0.5);
    r.length_median = quantile(length, 0.5);
    r.width_median = quantile(width, 0.5);
    return r;
  }
};

struct ObjectAccumulator {
  ObjectClass cls = ObjectClass::Unknown;
  bool moving = false;
  std::size_t frames = 0;
  std::vector<int> ids;
  int last_id = -1;
  std::size_t switches = 0;
  double min_range = std::numeric_limits<double>::infinity();
  std::vector<double> centre, heading;
};

}  // namespace

void ObstacleEvalConfig::validate() const {
  require(std::isfinite(max_range) && max_range > 0.0, "max_range", "must be > 0 m");
  require(std::isfinite(match_distance) && match_distance > 0.0, "match_distance", "must be > 0 m");
  require(std::isfinite(moving_speed) && moving_speed >= 0.0, "moving_speed", "must be >= 0 m/s");
  for (const std::string& c : classes) {
    const auto cls = class_from_string(c);
    if (!cls || *cls == ObjectClass::DontCare) throw ConfigError("classes", "unknown class '" + c + "'");
  }
  require(range_edges.size() >= 2, "range_edges", "needs at least two edges");
  for (std::size_t i = 0; i < range_edges.size(); ++i) {
    require(std::isfinite(range_edges[i]) && range_edges[i] >= 0.0, "range_edges", "must be finite and >= 0 m");
    if (i > 0) require(range_edges[i] > range_edges[i - 1], "range_edges", "must increase");
  }
}

ObstacleEvaluation evaluate_obstacles(std::span<const ObstacleFrame> frames,
                                      std::span<const std::vector<Object3D>> labels, const ObstacleEvalConfig& config) {
  config.validate();
  if (frames.size() != labels.size()) {
    throw std::invalid_argument("evaluate_obstacles: " + std::to_string(frames.size()) + " frames but " +
                                std::to_string(labels.size()) + " label lists");
  }
  std::set<ObjectClass> classes;
  for (const std::string& c : config.classes) classes.insert(*class_from_string(c));
  auto evaluated = [&](ObjectClass c) { return c != ObjectClass::DontCare && (classes.empty() || classes.count(c)); };
  const std::size_t n_bins = config.range_edges.size() - 1;
  auto bin_of = [&](double r) -> int {
    for (std::size_t b = 0; b < n_bins; ++b) {
      if (r >= config.range_edges[b] && r < config.range_edges[b + 1]) return static_cast<int>(b);
    }
    return -1;
  };

  ObstacleEvaluation out;
  RowAccumulator all;
  RowAccumulator movers;
  std::map<ObjectClass, RowAccumulator> per_class;
  std::vector<RowAccumulator> per_bin(n_bins);
  std::map<int, ObjectAccumulator> per_object;
  std::set<int> reported_ids;
  std::set<int> false_moving;

  for (std::size_t k = 0; k < frames.size(); ++k) {
    const ObstacleFrame& of = frames[k];
    const SE3& T = of.T_inertial_lidar;
    // Labels taking part in the matching (all but DontCare) and which of them are scored.
    std::vector<const Object3D*> gts;
    for (const Object3D& g : labels[k]) {
      if (g.cls != ObjectClass::DontCare && g.box.center.allFinite()) gts.push_back(&g);
    }
    std::vector<const Obstacle*> obs;
    if (of.has_pose) {
      for (const Obstacle& o : of.obstacles) {
        if (o.state == TrackState::Confirmed || (config.include_coasting && o.state == TrackState::Coasting)) {
          obs.push_back(&o);
        }
      }
    }
    std::vector<Vec2> gt_xy(gts.size());
    for (std::size_t j = 0; j < gts.size(); ++j) gt_xy[j] = (T * gts[j]->box.center).head<2>();
    Eigen::MatrixXd cost(static_cast<Eigen::Index>(obs.size()), static_cast<Eigen::Index>(gts.size()));
    for (std::size_t i = 0; i < obs.size(); ++i) {
      for (std::size_t j = 0; j < gts.size(); ++j) {
        const double d = (obs[i]->position - gt_xy[j]).norm();
        cost(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = d <= config.match_distance ? d : kForbidden;
      }
    }
    const Assignment a = solve_assignment(cost);
    auto speed_of = [](const Object3D& g) { return g.velocity.head<2>().norm(); };

    for (std::size_t i = 0; i < obs.size(); ++i) {
      ++out.reported;
      reported_ids.insert(obs[i]->id);
      if (a.col_of_row[i] < 0) ++out.unmatched_reports;
      if (obs[i]->motion != MotionState::Moving) continue;
      // A moving report needs a moving label near it (a second track on a moving boat is not
      // static structure; the assignment leaves it unmatched, so this is a distance test).
      const bool near_moving = std::any_of(gts.begin(), gts.end(), [&](const Object3D* g) {
        return speed_of(*g) >= config.moving_speed &&
               (obs[i]->position - (T * g->box.center).head<2>()).norm() <= config.match_distance;
      });
      if (near_moving) continue;
      // Its box's ground-truth id (boxes from labels) names a moving label of this frame, or of
      // the previous one when the label vanished (the simulator removes a boat while its last
      // box is still in the image): a moving object's track more than match_distance off its
      // label (a position error, counted apart), not static structure.
      if (obs[i]->state == TrackState::Confirmed && obs[i]->label_track_id >= 0) {
        const int id = obs[i]->label_track_id;
        auto moving_id = [&](const std::vector<Object3D>& list) -> std::optional<bool> {
          for (const Object3D& g : list) {
            if (g.id == id) return speed_of(g) >= config.moving_speed;
          }
          return std::nullopt;
        };
        std::optional<bool> m = moving_id(labels[k]);
        if (!m && k > 0) m = moving_id(labels[k - 1]);
        if (m && *m) {
          ++out.misplaced_moving_reports;
          continue;
        }
      }
      if (obs[i]->state == TrackState::Coasting) {
        ++out.false_moving_coasting;  // a prediction, e.g. after its label vanished
      } else {
        ++out.false_moving_reports;
        false_moving.insert(obs[i]->id);
      }
    }
    for (std::size_t j = 0; j < gts.size(); ++j) {
      const Object3D& g = *gts[j];
      const double range = g.box.center.head<2>().norm();
      if (!evaluated(g.cls) || range > config.max_range || (config.require_in_image && !g.image_box)) continue;
      const bool moving = speed_of(g) >= config.moving_speed;
      const int b = bin_of(range);
      all.add_scored(g.id);
      if (moving) movers.add_scored(g.id);
      per_class[g.cls].add_scored(g.id);
      if (b >= 0) per_bin[static_cast<std::size_t>(b)].add_scored(g.id);
      ObjectAccumulator& acc = per_object[g.id];
      acc.cls = g.cls;
      acc.moving = acc.moving || moving;
      ++acc.frames;
      acc.min_range = std::min(acc.min_range, range);
      const int i = a.row_of_col[j];
      if (i < 0) continue;
      const Obstacle& o = *obs[static_cast<std::size_t>(i)];
      ObstacleMatch m;
      m.frame = k;
      m.label_id = g.id;
      m.obstacle_id = o.id;
      m.cls = g.cls;
      m.moving = moving;
      m.range = range;
      m.centre_error = (o.position - gt_xy[j]).norm();
      const double gt_yaw = g.box.transformed(T).yaw;
      m.heading_error = std::abs(moving ? angle_diff(o.heading, gt_yaw) : angle_diff_mod_pi(o.heading, gt_yaw));
      m.length_error = o.length - g.box.size.x();
      m.width_error = o.width - g.box.size.y();
      const bool id_switch = acc.last_id >= 0 && acc.last_id != o.id;
      if (id_switch) ++acc.switches;
      acc.last_id = o.id;
      if (std::find(acc.ids.begin(), acc.ids.end(), o.id) == acc.ids.end()) acc.ids.push_back(o.id);
      acc.centre.push_back(m.centre_error);
      acc.heading.push_back(m.heading_error);
      all.add_match(m, id_switch);
      if (moving) movers.add_match(m, id_switch);
      per_class[g.cls].add_match(m, id_switch);
      if (b >= 0) per_bin[static_cast<std::size_t>(b)].add_match(m, id_switch);
      out.matches.push_back(m);
    }
  }

  out.all = all.row("all");
  out.moving = movers.row("moving");
  for (const auto& [cls, acc] : per_class) out.by_class.push_back(acc.row(std::string(to_string(cls))));
  for (std::size_t b = 0; b < n_bins; ++b) {
    char name[64];
    std::snprintf(name, sizeof(name), "%g-%g m", config.range_edges[b], config.range_edges[b + 1]);
    out.by_range.push_back(per_bin[b].row(name));
  }
  for (const auto& [id, acc] : per_object) {
    LabelledObjectSummary s;
    s.id = id;
    s.cls = acc.cls;
    s.moving = acc.moving;
    s.frames = acc.frames;
    s.matched = acc.centre.size();
    s.obstacle_ids = acc.ids;
    s.id_switches = acc.switches;
    s.min_range = acc.min_range;
    s.centre_median = quantile(acc.centre, 0.5);
    s.heading_median = quantile(acc.heading, 0.5);
    out.objects.push_back(std::move(s));
  }
  out.reported_ids = reported_ids.size();
  out.false_moving_ids.assign(false_moving.begin(), false_moving.end());
  return out;
}

}  // namespace liotrack
