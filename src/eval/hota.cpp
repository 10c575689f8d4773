#include "liotrack/eval/hota.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "liotrack/eval/assignment.hpp"
#include "mot_common.hpp"

namespace liotrack {
namespace {

using detail::kEps;

// One frame after TrackEval's KITTI preprocessing, ids relabelled to 0 .. n-1.
struct PFrame {
  std::vector<int> gt;
  std::vector<int> tr;
  Eigen::MatrixXd sim;  // gt x tr
};
struct PSequence {
  std::vector<PFrame> frames;
  int num_gt_ids = 0;
  int num_tr_ids = 0;
  std::size_t num_gt_dets = 0;
  std::size_t num_tr_dets = 0;
};

// kitti_2d_box.py get_preprocessed_seq_data(): tracks matched (Hungarian on IoU >= 0.5) to a
// distractor, occluded or truncated ground truth are removed; unmatched tracks of height
// <= 25 px or more than half inside a DontCare region are removed; only counted ground truth
// (the class itself, occlusion <= 2, truncation <= 0) remains.
PSequence preprocess(const MotSequence& seq, std::size_t s, ObjectClass cls, const MotConfig& config,
                     const WarningSink& warnings) {
  const auto frames = detail::select_class(seq, s, cls, config, detail::MotRules::TrackEval, warnings);
  const KittiFilterConfig& kf = config.kitti;
  std::vector<PFrame> raw(frames.size());
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const auto& cf = frames[f];
    const Eigen::MatrixXd sim = detail::similarity_matrix(cf, config);
    const auto ng = static_cast<Eigen::Index>(cf.gt.size());
    const auto nt = static_cast<Eigen::Index>(cf.tracks.size());
    std::vector<char> remove_track(cf.tracks.size(), 0);
    std::vector<char> keep_gt(cf.gt.size(), 1);
    if (kf.enabled) {
      const auto counted = [&](const Object3D& o) {
        return o.occlusion <= kf.max_occlusion && detail::level(o.truncation) <= kf.max_truncation &&
               o.cls == cls;
      };
      std::vector<char> matched(cf.tracks.size(), 0);
      if (ng > 0 && nt > 0) {
        Eigen::MatrixXd m = sim;
        for (Eigen::Index i = 0; i < ng; ++i) {
          for (Eigen::Index j = 0; j < nt; ++j) {
            if (m(i, j) < config.match_threshold - kEps) m(i, j) = 0.0;
          }
        }
        const std::vector<int> match = max_score_assignment(m);
        for (Eigen::Index i = 0; i < ng; ++i) {
          const int j = match[static_cast<std::size_t>(i)];
          if (j < 0 || !(m(i, j) > kEps)) continue;
          matched[static_cast<std::size_t>(j)] = 1;
          // Distractor classes or occluded/truncated objects: the match is removed. (TrackEval
          // compares with + eps; the levels are integers, so this is the same.)
          if (!counted(*cf.gt[static_cast<std::size_t>(i)])) remove_track[static_cast<std::size_t>(j)] = 1;
        }
      }
      for (std::size_t j = 0; j < cf.tracks.size(); ++j) {
        if (matched[j]) continue;
        const Box2& b = detail::required_image_box(*cf.tracks[j], s, f, "track");
        bool remove = (b.y2 - b.y1) <= kf.min_height + kEps;
        for (std::size_t d = 0; !remove && d < cf.dontcare.size(); ++d) {
          remove = detail::intersection_over_area(b, cf.dontcare[d]) > kf.dontcare_overlap + kEps;
        }
        remove_track[j] = remove ? 1 : 0;
      }
      for (std::size_t i = 0; i < cf.gt.size(); ++i) keep_gt[i] = counted(*cf.gt[i]) ? 1 : 0;
    }
    PFrame& pf = raw[f];
    std::vector<Eigen::Index> rows;
    std::vector<Eigen::Index> cols;
    for (std::size_t i = 0; i < cf.gt.size(); ++i) {
      if (!keep_gt[i]) continue;
      rows.push_back(static_cast<Eigen::Index>(i));
      pf.gt.push_back(cf.gt[i]->id);
    }
    for (std::size_t j = 0; j < cf.tracks.size(); ++j) {
      if (remove_track[j]) continue;
      cols.push_back(static_cast<Eigen::Index>(j));
      pf.tr.push_back(cf.tracks[j]->id);
    }
    pf.sim.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(cols.size()));
    for (std::size_t a = 0; a < rows.size(); ++a) {
      for (std::size_t b = 0; b < cols.size(); ++b) {
        pf.sim(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = sim(rows[a], cols[b]);
      }
    }
  }
  // Relabel ids to 0 .. n-1 in increasing order (TrackEval's id maps).
  std::map<int, int> gt_map;
  std::map<int, int> tr_map;
  for (const auto& pf : raw) {
    for (const int id : pf.gt) gt_map.emplace(id, 0);
    for (const int id : pf.tr) tr_map.emplace(id, 0);
  }
  int k = 0;
  for (auto& [id, v] : gt_map) v = k++;
  k = 0;
  for (auto& [id, v] : tr_map) v = k++;
  PSequence out;
  out.num_gt_ids = static_cast<int>(gt_map.size());
  out.num_tr_ids = static_cast<int>(tr_map.size());
  for (auto& pf : raw) {
    for (int& id : pf.gt) id = gt_map[id];
    for (int& id : pf.tr) id = tr_map[id];
    out.num_gt_dets += pf.gt.size();
    out.num_tr_dets += pf.tr.size();
  }
  out.frames = std::move(raw);
  return out;
}

double alpha_of(std::size_t a) { return 0.05 + static_cast<double>(a) * 0.05; }  // np.arange

struct HotaSums {
  std::array<std::size_t, kHotaAlphas> tp{}, fn{}, fp{};
  std::array<double, kHotaAlphas> assa{}, assre{}, asspr{}, loca{};
};

// metrics/hota.py eval_sequence().
void hota_sequence(const PSequence& seq, HotaSums& sums) {
  if (seq.num_tr_dets == 0) {
    for (auto& v : sums.fn) v += seq.num_gt_dets;
    return;
  }
  if (seq.num_gt_dets == 0) {
    for (auto& v : sums.fp) v += seq.num_tr_dets;
    return;
  }
  const int G = seq.num_gt_ids;
  const int T = seq.num_tr_ids;
  Eigen::MatrixXd potential = Eigen::MatrixXd::Zero(G, T);
  Eigen::VectorXd gt_count = Eigen::VectorXd::Zero(G);
  Eigen::VectorXd tr_count = Eigen::VectorXd::Zero(T);
  for (const auto& f : seq.frames) {
    const Eigen::VectorXd rows = f.sim.rowwise().sum();
    const Eigen::RowVectorXd cols = f.sim.colwise().sum();
    for (Eigen::Index i = 0; i < f.sim.rows(); ++i) {
      for (Eigen::Index j = 0; j < f.sim.cols(); ++j) {
        const double denom = rows(i) + cols(j) - f.sim(i, j);
        if (denom > kEps) potential(f.gt[static_cast<std::size_t>(i)], f.tr[static_cast<std::size_t>(j)]) += f.sim(i, j) / denom;
      }
    }
    for (const int g : f.gt) gt_count(g) += 1.0;
    for (const int t : f.tr) tr_count(t) += 1.0;
  }
  // Global alignment score: a Jaccard index of the ids over the whole sequence.
  Eigen::MatrixXd global(G, T);
  for (int g = 0; g < G; ++g) {
    for (int t = 0; t < T; ++t) global(g, t) = potential(g, t) / (gt_count(g) + tr_count(t) - potential(g, t));
  }
  // TP counts per (gt id, track id) pair and alpha; sparse, since few pairs ever match.
  std::map<std::pair<int, int>, std::array<double, kHotaAlphas>> matches;
  for (const auto& f : seq.frames) {
    const std::size_t ng = f.gt.size();
    const std::size_t nt = f.tr.size();
    if (ng == 0 || nt == 0) {
      for (std::size_t a = 0; a < kHotaAlphas; ++a) {
        sums.fp[a] += nt;
        sums.fn[a] += ng;
      }
      continue;
    }
    Eigen::MatrixXd score(f.sim.rows(), f.sim.cols());
    for (Eigen::Index i = 0; i < score.rows(); ++i) {
      for (Eigen::Index j = 0; j < score.cols(); ++j) {
        score(i, j) = global(f.gt[static_cast<std::size_t>(i)], f.tr[static_cast<std::size_t>(j)]) * f.sim(i, j);
      }
    }
    const std::vector<int> match = max_score_assignment(score);
    for (std::size_t a = 0; a < kHotaAlphas; ++a) {
      const double alpha = alpha_of(a);
      std::size_t k = 0;
      for (std::size_t i = 0; i < ng; ++i) {
        const int j = match[i];
        if (j < 0 || !(f.sim(static_cast<Eigen::Index>(i), j) >= alpha - kEps)) continue;
        ++k;
        sums.loca[a] += f.sim(static_cast<Eigen::Index>(i), j);
        auto [it, inserted] = matches.try_emplace({f.gt[i], f.tr[static_cast<std::size_t>(j)]});
        if (inserted) it->second.fill(0.0);
        it->second[a] += 1.0;
      }
      sums.tp[a] += k;
      sums.fn[a] += ng - k;
      sums.fp[a] += nt - k;
    }
  }
  for (const auto& [pair, counts] : matches) {
    const auto [g, t] = pair;
    for (std::size_t a = 0; a < kHotaAlphas; ++a) {
      const double c = counts[a];
      if (c == 0.0) continue;
      sums.assa[a] += c * c / std::max(1.0, gt_count(g) + tr_count(t) - c);
      sums.assre[a] += c * c / std::max(1.0, gt_count(g));
      sums.asspr[a] += c * c / std::max(1.0, tr_count(t));
    }
  }
}

HotaResult finish_hota(const HotaSums& s) {
  HotaResult r;
  for (std::size_t a = 0; a < kHotaAlphas; ++a) {
    HotaAtAlpha& h = r.per_alpha[a];
    const auto tp = static_cast<double>(s.tp[a]);
    const auto fn = static_cast<double>(s.fn[a]);
    const auto fp = static_cast<double>(s.fp[a]);
    h.alpha = alpha_of(a);
    h.tp = s.tp[a];
    h.fn = s.fn[a];
    h.fp = s.fp[a];
    h.assa = s.assa[a] / std::max(1.0, tp);
    h.assre = s.assre[a] / std::max(1.0, tp);
    h.asspr = s.asspr[a] / std::max(1.0, tp);
    h.loca = std::max(1e-10, s.loca[a]) / std::max(1e-10, tp);
    h.detre = tp / std::max(1.0, tp + fn);
    h.detpr = tp / std::max(1.0, tp + fp);
    h.deta = tp / std::max(1.0, tp + fn + fp);
    h.hota = std::sqrt(h.deta * h.assa);
    r.hota += h.hota;
    r.deta += h.deta;
    r.assa += h.assa;
    r.loca += h.loca;
    r.detre += h.detre;
    r.detpr += h.detpr;
    r.assre += h.assre;
    r.asspr += h.asspr;
  }
  const auto n = static_cast<double>(kHotaAlphas);
  for (double* v : {&r.hota, &r.deta, &r.assa, &r.loca, &r.detre, &r.detpr, &r.assre, &r.asspr}) *v /= n;
  r.hota0 = r.per_alpha[0].hota;
  r.loca0 = r.per_alpha[0].loca;
  r.hota_loca0 = r.hota0 * r.loca0;
  return r;
}

// metrics/identity.py: IDTP is the largest total co-occurrence (similarity >= threshold) of a
// one-to-one matching between ground-truth and tracker ids.
void identity_sequence(const PSequence& seq, double threshold, IdentityResult& r) {
  if (seq.num_tr_dets == 0) {
    r.idfn += seq.num_gt_dets;
    return;
  }
  if (seq.num_gt_dets == 0) {
    r.idfp += seq.num_tr_dets;
    return;
  }
  Eigen::MatrixXd potential = Eigen::MatrixXd::Zero(seq.num_gt_ids, seq.num_tr_ids);
  for (const auto& f : seq.frames) {
    for (Eigen::Index i = 0; i < f.sim.rows(); ++i) {
      for (Eigen::Index j = 0; j < f.sim.cols(); ++j) {
        if (f.sim(i, j) >= threshold) potential(f.gt[static_cast<std::size_t>(i)], f.tr[static_cast<std::size_t>(j)]) += 1.0;
      }
    }
  }
  const std::vector<int> match = max_score_assignment(potential);
  double idtp = 0.0;
  for (int g = 0; g < seq.num_gt_ids; ++g) {
    if (match[static_cast<std::size_t>(g)] >= 0) idtp += potential(g, match[static_cast<std::size_t>(g)]);
  }
  const auto tp = static_cast<std::size_t>(std::llround(idtp));
  r.idtp += tp;
  r.idfn += seq.num_gt_dets - tp;
  r.idfp += seq.num_tr_dets - tp;
}

struct ClearSums {
  TrackEvalClearResult r;
  double motp_sum = 0.0;
};

// metrics/clear.py eval_sequence().
void clear_sequence(const PSequence& seq, double threshold, ClearSums& sums) {
  TrackEvalClearResult& r = sums.r;
  if (seq.num_tr_dets == 0) {
    r.fn += seq.num_gt_dets;
    r.mostly_lost += static_cast<std::size_t>(seq.num_gt_ids);
    return;
  }
  if (seq.num_gt_dets == 0) {
    r.fp += seq.num_tr_dets;
    return;
  }
  const auto G = static_cast<std::size_t>(seq.num_gt_ids);
  std::vector<double> gt_count(G, 0.0);
  std::vector<double> matched_count(G, 0.0);
  std::vector<std::size_t> frag_count(G, 0);
  std::vector<int> prev_tracker(G, -1);           // last matched track, any frame before
  std::vector<int> prev_timestep_tracker(G, -1);  // matched track in the previous frame
  for (const auto& f : seq.frames) {
    if (f.gt.empty()) {
      r.fp += f.tr.size();
      continue;
    }
    if (f.tr.empty()) {
      r.fn += f.gt.size();
      for (const int g : f.gt) gt_count[static_cast<std::size_t>(g)] += 1.0;
      continue;
    }
    // First keep the previous frame's matches (fewest switches), then the best overlap.
    Eigen::MatrixXd score(f.sim.rows(), f.sim.cols());
    for (Eigen::Index i = 0; i < score.rows(); ++i) {
      for (Eigen::Index j = 0; j < score.cols(); ++j) {
        const bool same = prev_timestep_tracker[static_cast<std::size_t>(f.gt[static_cast<std::size_t>(i)])] ==
                          f.tr[static_cast<std::size_t>(j)];
        score(i, j) = f.sim(i, j) < threshold - kEps ? 0.0 : 1000.0 * (same ? 1.0 : 0.0) + f.sim(i, j);
      }
    }
    const std::vector<int> match = max_score_assignment(score);
    std::vector<int> matched_tracker(G, -1);
    std::size_t k = 0;
    for (std::size_t i = 0; i < f.gt.size(); ++i) {
      const int j = match[i];
      if (j < 0 || !(score(static_cast<Eigen::Index>(i), j) > kEps)) continue;
      const auto g = static_cast<std::size_t>(f.gt[i]);
      const int t = f.tr[static_cast<std::size_t>(j)];
      if (prev_tracker[g] >= 0 && prev_tracker[g] != t) ++r.id_switches;
      matched_tracker[g] = t;
      matched_count[g] += 1.0;
      sums.motp_sum += f.sim(static_cast<Eigen::Index>(i), j);
      ++k;
    }
    for (const int g : f.gt) gt_count[static_cast<std::size_t>(g)] += 1.0;
    for (std::size_t g = 0; g < G; ++g) {
      const bool was_tracked = prev_timestep_tracker[g] >= 0;
      if (matched_tracker[g] >= 0) prev_tracker[g] = matched_tracker[g];
      prev_timestep_tracker[g] = matched_tracker[g];
      if (!was_tracked && matched_tracker[g] >= 0) ++frag_count[g];
    }
    r.tp += k;
    r.fn += f.gt.size() - k;
    r.fp += f.tr.size() - k;
  }
  for (std::size_t g = 0; g < G; ++g) {
    if (frag_count[g] > 0) r.fragmentations += frag_count[g] - 1;
    if (gt_count[g] == 0.0) {
      ++r.mostly_lost;  // TrackEval: ML = num_gt_ids - MT - PT
      continue;
    }
    const double ratio = matched_count[g] / gt_count[g];
    if (ratio > 0.8) {
      ++r.mostly_tracked;
    } else if (ratio >= 0.2) {
      ++r.partly_tracked;
    } else {
      ++r.mostly_lost;
    }
  }
}

void finish_clear(ClearSums& s) {
  TrackEvalClearResult& r = s.r;
  const auto tp = static_cast<double>(r.tp);
  const auto fn = static_cast<double>(r.fn);
  const auto fp = static_cast<double>(r.fp);
  const auto ids = static_cast<double>(r.id_switches);
  r.recall = tp / std::max(1.0, tp + fn);
  r.precision = tp / std::max(1.0, tp + fp);
  r.moda = (tp - fp) / std::max(1.0, tp + fn);
  r.mota = (tp - fp - ids) / std::max(1.0, tp + fn);
  r.motp = s.motp_sum / std::max(1.0, tp);
  r.smota = (s.motp_sum - fp - ids) / std::max(1.0, tp + fn);
}

}  // namespace

TrackEvalResult evaluate_trackeval(std::span<const MotSequence> sequences, ObjectClass cls,
                                   const MotConfig& config, const WarningSink& warnings) {
  config.validate();
  HotaSums hota;
  ClearSums clear;
  TrackEvalResult out;
  for (std::size_t s = 0; s < sequences.size(); ++s) {
    const PSequence seq = preprocess(sequences[s], s, cls, config, warnings);
    out.gt_dets += seq.num_gt_dets;
    out.tracker_dets += seq.num_tr_dets;
    hota_sequence(seq, hota);
    identity_sequence(seq, config.match_threshold, out.identity);
    clear_sequence(seq, config.match_threshold, clear);
  }
  out.hota = finish_hota(hota);
  IdentityResult& id = out.identity;
  const auto idtp = static_cast<double>(id.idtp);
  id.idr = idtp / std::max(1.0, idtp + static_cast<double>(id.idfn));
  id.idp = idtp / std::max(1.0, idtp + static_cast<double>(id.idfp));
  id.idf1 = idtp / std::max(1.0, idtp + 0.5 * static_cast<double>(id.idfp) + 0.5 * static_cast<double>(id.idfn));
  finish_clear(clear);
  out.clear = clear.r;
  return out;
}

}  // namespace liotrack
