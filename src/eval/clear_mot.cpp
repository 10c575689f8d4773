#include "liotrack/eval/clear_mot.hpp"

#include <cmath>
#include <map>
#include <unordered_map>

#include "liotrack/eval/assignment.hpp"
#include "mot_common.hpp"

namespace liotrack {
namespace detail {
namespace {

// One entry per frame in which a ground-truth id is present: the id of its matched track (-1
// when unmatched) and whether the object is ignored in that frame.
struct TrajectoryEntry {
  int track = -1;
  bool ignored = false;
};

struct TrajectoryCounts {
  std::size_t id_switches = 0, fragmentations = 0, mt = 0, pt = 0, ml = 0, ignored = 0;
};

// The devkit's loop over one ground-truth trajectory, statement by statement (including its
// quirks: a switch or resumption is only counted when the previous entry was tracked and not
// ignored, and a resumption in the middle only when the next entry is tracked too).
void count_trajectory(const std::vector<TrajectoryEntry>& traj, TrajectoryCounts& c) {
  const std::size_t n = traj.size();
  std::size_t n_ignored = 0;
  bool any_tracked = false;
  for (const auto& e : traj) {
    n_ignored += e.ignored ? 1 : 0;
    any_tracked = any_tracked || e.track != -1;
  }
  if (n_ignored == n) {
    ++c.ignored;
    return;
  }
  if (!any_tracked) {
    ++c.ml;
    return;
  }
  const auto g = [&](std::size_t f) { return traj[f].track; };
  int last_id = g(0);
  std::size_t tracked = g(0) >= 0 ? 1 : 0;
  for (std::size_t f = 1; f < n; ++f) {
    if (traj[f].ignored) {
      last_id = -1;
      continue;
    }
    if (last_id != g(f) && last_id != -1 && g(f) != -1 && g(f - 1) != -1) ++c.id_switches;
    if (f < n - 1 && g(f - 1) != g(f) && last_id != -1 && g(f) != -1 && g(f + 1) != -1) {
      ++c.fragmentations;
    }
    if (g(f) != -1) {
      ++tracked;
      last_id = g(f);
    }
  }
  // "handle last frame": f is the loop's last value, n - 1.
  if (n > 1 && g(n - 2) != g(n - 1) && last_id != -1 && g(n - 1) != -1 && !traj[n - 1].ignored) {
    ++c.fragmentations;
  }
  const double ratio = static_cast<double>(tracked) / static_cast<double>(n - n_ignored);
  if (ratio > 0.8) {
    ++c.mt;
  } else if (ratio < 0.2) {
    ++c.ml;
  } else {
    ++c.pt;
  }
}

}  // namespace

ClearMotResult run_kitti_clear(std::span<const MotSequence> sequences, ObjectClass cls,
                               const MotConfig& config, double min_track_score,
                               double recall_threshold, std::vector<double>* tp_scores,
                               const WarningSink& warnings) {
  config.validate();
  const auto distractor = [&](ObjectClass c) { return is_distractor(c, cls, config, MotRules::Devkit); };
  const KittiFilterConfig& kf = config.kitti;
  ClearMotResult r;
  double motp_sum = 0.0;  // similarity of every match, ignored ones included
  double modp_sum = 0.0;  // sum over frames of MODP_t
  TrajectoryCounts tc;

  for (std::size_t s = 0; s < sequences.size(); ++s) {
    const auto frames = select_class(sequences[s], s, cls, config, MotRules::Devkit, warnings);
    r.frames += frames.size();

    // AB3DMOT: the score of a track is the mean score of its objects in the sequence.
    std::unordered_map<int, std::pair<double, std::size_t>> score_acc;
    for (const auto& cf : frames) {
      for (const Object3D* t : cf.tracks) {
        auto& acc = score_acc[t->id];
        acc.first += t->score;
        ++acc.second;
      }
    }
    std::unordered_map<int, double> mean_score;
    for (const auto& [id, acc] : score_acc) mean_score[id] = acc.first / static_cast<double>(acc.second);

    std::map<int, std::vector<TrajectoryEntry>> trajectories;  // by ground-truth id
    for (std::size_t f = 0; f < frames.size(); ++f) {
      ClassFrame cf = frames[f];
      std::erase_if(cf.tracks, [&](const Object3D* t) { return mean_score[t->id] < min_track_score; });
      const auto& g = cf.gt;
      const auto& t = cf.tracks;
      r.tracker_objects += t.size();

      // Hungarian on cost 1 - similarity, gated at the match threshold. The devkit's munkres
      // gives gated pairs the cost 1e9; any cost above min(n, m) (the largest possible sum of
      // allowed costs) gives the same optimum: first most allowed pairs, then least cost.
      const Eigen::MatrixXd sim = similarity_matrix(cf, config);
      Eigen::MatrixXd cost = 1.0 - sim.array();
      const double gated = static_cast<double>(std::min(g.size(), t.size())) + 1.0;
      const auto allowed = [&](Eigen::Index i, Eigen::Index j) {
        return cost(i, j) <= 1.0 - config.match_threshold;
      };
      for (Eigen::Index i = 0; i < cost.rows(); ++i) {
        for (Eigen::Index j = 0; j < cost.cols(); ++j) {
          if (!allowed(i, j)) cost(i, j) = gated;
        }
      }
      std::vector<int> match = min_cost_assignment(cost);
      std::vector<char> track_matched(t.size(), 0);
      for (std::size_t i = 0; i < g.size(); ++i) {
        const int j = match[i];
        if (j < 0 || !allowed(static_cast<Eigen::Index>(i), j)) {
          match[i] = -1;
          continue;
        }
        track_matched[static_cast<std::size_t>(j)] = 1;
        ++r.tp;
        motp_sum += sim(static_cast<Eigen::Index>(i), j);
        if (tp_scores) tp_scores->push_back(mean_score[t[static_cast<std::size_t>(j)]->id]);
      }

      // Ignored tracks: unmatched and of the distractor class, too small, or inside DontCare.
      std::size_t ignored_tracks = 0;
      if (kf.enabled) {
        for (std::size_t j = 0; j < t.size(); ++j) {
          if (track_matched[j]) continue;
          const Box2& b = required_image_box(*t[j], s, f, "track");
          bool ignore = distractor(t[j]->cls) || std::abs(b.y1 - b.y2) <= kf.min_height;
          for (std::size_t d = 0; !ignore && d < cf.dontcare.size(); ++d) {
            ignore = intersection_over_area(b, cf.dontcare[d]) > kf.dontcare_overlap;
          }
          ignored_tracks += ignore ? 1 : 0;
        }
      }

      // Ignored ground truth: distractor class, too occluded or truncated.
      std::size_t ignored_fn = 0;
      std::size_t ignored_tp = 0;
      std::size_t fn = 0;
      double counted_sim = 0.0;
      for (std::size_t i = 0; i < g.size(); ++i) {
        const Object3D& o = *g[i];
        const bool ignore = kf.enabled && (o.occlusion > kf.max_occlusion ||
                                           level(o.truncation) > kf.max_truncation ||
                                           distractor(o.cls));
        if (match[i] < 0) {
          (ignore ? ignored_fn : fn) += 1;
        } else if (ignore) {
          ++ignored_tp;
        } else {
          counted_sim += sim(static_cast<Eigen::Index>(i), match[i]);
        }
        trajectories[o.id].push_back(
            {match[i] < 0 ? -1 : t[static_cast<std::size_t>(match[i])]->id, ignore});
      }
      std::size_t matched = 0;
      for (const char m : track_matched) matched += m ? 1 : 0;
      const std::size_t counted_tp = matched - ignored_tp;
      r.ignored_tp += ignored_tp;
      r.ignored_fn += ignored_fn;
      r.ignored_tracks += ignored_tracks;
      r.fn += fn;
      r.fp += t.size() - matched - ignored_tracks;
      r.gt_objects += g.size() - ignored_fn - ignored_tp;
      modp_sum += counted_tp > 0 ? counted_sim / static_cast<double>(counted_tp) : 1.0;
    }
    r.gt_trajectories += trajectories.size();
    for (const auto& [id, traj] : trajectories) count_trajectory(traj, tc);
  }

  r.id_switches = tc.id_switches;
  r.fragmentations = tc.fragmentations;
  r.mostly_tracked = tc.mt;
  r.partly_tracked = tc.pt;
  r.mostly_lost = tc.ml;
  r.ignored_trajectories = tc.ignored;
  const std::size_t counted_traj = r.gt_trajectories - r.ignored_trajectories;
  if (counted_traj > 0) {
    r.mt_ratio = static_cast<double>(r.mostly_tracked) / static_cast<double>(counted_traj);
    r.pt_ratio = static_cast<double>(r.partly_tracked) / static_cast<double>(counted_traj);
    r.ml_ratio = static_cast<double>(r.mostly_lost) / static_cast<double>(counted_traj);
  }
  const auto tp = static_cast<double>(r.tp);
  const auto fp = static_cast<double>(r.fp);
  const auto fn = static_cast<double>(r.fn);
  const auto ids = static_cast<double>(r.id_switches);
  if (r.tp + r.fp > 0 && r.tp + r.fn > 0) {
    r.recall = tp / (tp + fn);
    r.precision = tp / (tp + fp);
  }
  if (r.recall + r.precision > 0.0) r.f1 = 2.0 * r.precision * r.recall / (r.precision + r.recall);
  if (r.frames > 0) {
    r.false_alarm_rate = fp / static_cast<double>(r.frames);
    r.modp = modp_sum / static_cast<double>(r.frames);
  }
  if (r.gt_objects > 0) {
    const auto n_gt = static_cast<double>(r.gt_objects);
    r.mota = 1.0 - (fn + fp + ids) / n_gt;
    r.moda = 1.0 - (fn + fp) / n_gt;
    r.motal = 1.0 - (fn + fp + (r.id_switches > 0 ? std::log10(ids) : 0.0)) / n_gt;
    r.smota = std::min(1.0, std::max(0.0, 1.0 - (fn + fp + ids - (1.0 - recall_threshold) * n_gt) /
                                               (recall_threshold * n_gt)));
  }
  if (r.tp > 0) r.motp = motp_sum / tp;
  return r;
}

}  // namespace detail

ClearMotResult evaluate_clear_mot(std::span<const MotSequence> sequences, ObjectClass cls,
                                  const MotConfig& config, const WarningSink& warnings) {
  return detail::run_kitti_clear(sequences, cls, config, -std::numeric_limits<double>::infinity(),
                                 1.0, nullptr, warnings);
}

}  // namespace liotrack
