#include "liotrack/eval/reference_free.hpp"

#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

#include "liotrack/eval/assignment.hpp"

namespace liotrack {

void ReferenceFreeConfig::validate() const {
  require(std::isfinite(match_threshold) && match_threshold > 0.0 && match_threshold <= 1.0,
          "match_threshold", "must be in (0, 1]");
  require(std::isfinite(zero_distance) && zero_distance > 0.0, "zero_distance",
          "must be finite and > 0");
  require(std::isfinite(jump_threshold) && jump_threshold > 0.0, "jump_threshold",
          "must be finite and > 0");
  for (const auto& c : classes) {
    require(class_from_string(c).has_value(), "classes", "must be class names in KITTI spelling");
  }
}

ReferenceFreeResult evaluate_reference_free(std::span<const std::vector<Object3D>> tracks,
                                            std::span<const std::vector<Object3D>> detections,
                                            const ReferenceFreeConfig& config) {
  config.validate();
  if (!detections.empty() && detections.size() != tracks.size()) {
    throw std::invalid_argument("reference-free metrics: " + std::to_string(tracks.size()) +
                                " frames of tracks but " + std::to_string(detections.size()) +
                                " of detections");
  }
  std::set<ObjectClass> wanted;
  for (const auto& c : config.classes) wanted.insert(*class_from_string(c));
  const auto counted = [&](const Object3D& o) { return wanted.empty() || wanted.contains(o.cls); };
  const auto finite_box = [](const Box3& b) {
    return b.center.allFinite() && b.size.allFinite() && std::isfinite(b.yaw);
  };
  MotConfig sim_config;
  sim_config.similarity = config.similarity;
  sim_config.zero_distance = config.zero_distance;

  // Per track id: its box in each frame where it is output.
  std::map<int, std::map<std::size_t, const Box3*>> per_track;
  ReferenceFreeResult r;
  for (std::size_t f = 0; f < tracks.size(); ++f) {
    std::vector<const Object3D*> frame_tracks;
    std::set<int> ids;
    for (const Object3D& t : tracks[f]) {
      if (!counted(t)) continue;
      if (!finite_box(t.box)) {
        throw std::invalid_argument("reference-free metrics: frame " + std::to_string(f) + " track " +
                                    std::to_string(t.id) + " has a non-finite box");
      }
      if (!ids.insert(t.id).second) {
        throw std::invalid_argument("reference-free metrics: frame " + std::to_string(f) +
                                    ": track id " + std::to_string(t.id) + " appears twice");
      }
      per_track[t.id][f] = &t.box;
      frame_tracks.push_back(&t);
    }
    if (detections.empty()) continue;
    std::vector<const Object3D*> frame_dets;
    for (const Object3D& d : detections[f]) {
      if (counted(d)) frame_dets.push_back(&d);
    }
    r.detections += frame_dets.size();
    if (frame_dets.empty() || frame_tracks.empty()) continue;
    Eigen::MatrixXd s(static_cast<Eigen::Index>(frame_dets.size()),
                      static_cast<Eigen::Index>(frame_tracks.size()));
    for (std::size_t i = 0; i < frame_dets.size(); ++i) {
      for (std::size_t j = 0; j < frame_tracks.size(); ++j) {
        const double v = mot_similarity(*frame_dets[i], *frame_tracks[j], sim_config);
        s(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = v >= config.match_threshold ? v : 0.0;
      }
    }
    const std::vector<int> match = max_score_assignment(s);
    for (std::size_t i = 0; i < frame_dets.size(); ++i) {
      if (match[i] >= 0 && s(static_cast<Eigen::Index>(i), match[i]) > 0.0) ++r.matched_detections;
    }
  }

  double instability_sum = 0.0;
  for (const auto& [id, frames] : per_track) {
    ++r.tracks;
    r.track_frames += frames.size();
    std::size_t runs = 0;
    std::size_t prev = 0;
    bool first = true;
    for (const auto& [f, box] : frames) {
      if (first || f != prev + 1) ++runs;
      first = false;
      prev = f;
      const auto next = frames.find(f + 1);
      if (next != frames.end()) {
        const double n = box->size.norm();
        if (n > 0.0) {
          ++r.size_pairs;
          instability_sum += (next->second->size - box->size).norm() / n;
        }
        const auto before = frames.find(f - 1);
        if (f > 0 && before != frames.end()) {
          ++r.triplets;
          const Vec3 residual = next->second->center - 2.0 * box->center + before->second->center;
          if (residual.norm() > config.jump_threshold) ++r.jumps;
        }
      }
    }
    r.resumptions += runs - 1;
  }
  if (r.tracks > 0) {
    const auto n = static_cast<double>(r.tracks);
    r.average_track_length = static_cast<double>(r.track_frames) / n;
    r.fragmentation_rate = static_cast<double>(r.resumptions) / n;
  }
  if (r.detections > 0) {
    r.match_ratio = static_cast<double>(r.matched_detections) / static_cast<double>(r.detections);
  }
  if (r.triplets > 0) r.jump_rate = static_cast<double>(r.jumps) / static_cast<double>(r.triplets);
  if (r.size_pairs > 0) r.size_instability = instability_sum / static_cast<double>(r.size_pairs);
  return r;
}

}  // namespace liotrack
