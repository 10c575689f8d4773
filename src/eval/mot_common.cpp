#include "mot_common.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include "liotrack/geometry/overlap.hpp"

namespace liotrack {

void KittiFilterConfig::validate() const {
  require(std::isfinite(min_height) && min_height >= 0.0, "min_height", "must be finite and >= 0");
  require(max_occlusion >= 0, "max_occlusion", "must be >= 0");
  require(std::isfinite(max_truncation) && max_truncation >= 0.0, "max_truncation",
          "must be finite and >= 0");
  require(std::isfinite(dontcare_overlap) && dontcare_overlap >= 0.0 && dontcare_overlap <= 1.0,
          "dontcare_overlap", "must be in [0, 1]");
}

void MotConfig::validate() const {
  require(std::isfinite(match_threshold) && match_threshold > 0.0 && match_threshold <= 1.0,
          "match_threshold", "must be in (0, 1]");
  require(std::isfinite(zero_distance) && zero_distance > 0.0, "zero_distance",
          "must be finite and > 0");
  kitti.validate();
  require(!classes.empty(), "classes", "must name at least one class");
  for (const auto& c : classes) {
    const auto cls = class_from_string(c);
    require(cls.has_value() && *cls != ObjectClass::DontCare, "classes",
            "must be object classes in KITTI spelling (Car, Pedestrian, Cyclist, ...)");
  }
}

MotConfig MotConfig::kitti_3d() {
  MotConfig c;
  c.similarity = MotSimilarity::Iou3d;
  c.match_threshold = 0.25;
  return c;
}

MotConfig MotConfig::simulator() {
  MotConfig c = kitti_3d();
  c.kitti.enabled = false;
  return c;
}

double mot_similarity(const Object3D& gt, const Object3D& track, const MotConfig& config) {
  double s = 0.0;
  switch (config.similarity) {
    case MotSimilarity::Iou2d:
      if (!gt.image_box || !track.image_box) {
        throw std::invalid_argument("MOT 2D IoU needs image boxes (object id " +
                                    std::to_string(!gt.image_box ? gt.id : track.id) + " has none)");
      }
      s = iou_2d(*gt.image_box, *track.image_box);
      break;
    case MotSimilarity::Iou3d:
      s = iou_3d(gt.box, track.box);
      break;
    case MotSimilarity::IouBev:
      s = iou_bev(gt.box, track.box);
      break;
    case MotSimilarity::CenterDistance:
      s = std::max(0.0, 1.0 - (gt.box.center - track.box.center).norm() / config.zero_distance);
      break;
  }
  if (!std::isfinite(s)) {
    throw std::invalid_argument("MOT similarity of ground truth " + std::to_string(gt.id) +
                                " and track " + std::to_string(track.id) +
                                " is not finite (non-finite box?)");
  }
  return s;
}

namespace detail {

bool is_distractor(ObjectClass obj, ObjectClass cls, const MotConfig& config, MotRules rules) {
  if (!config.kitti.enabled || !config.kitti.distractors) return false;
  if (cls == ObjectClass::Car) return obj == ObjectClass::Van;
  if (cls == ObjectClass::Pedestrian) {
    return obj == ObjectClass::PersonSitting || (rules == MotRules::TrackEval && obj == ObjectClass::Person);
  }
  return false;
}

std::vector<ClassFrame> select_class(const MotSequence& seq, std::size_t seq_index, ObjectClass cls,
                                     const MotConfig& config, MotRules rules, const WarningSink& warnings) {
  const auto wanted = [&](ObjectClass c) { return c == cls || is_distractor(c, cls, config, rules); };
  const bool distractor_tracks = rules == MotRules::Devkit;
  std::vector<ClassFrame> out(seq.size());
  std::size_t skipped_gt = 0;
  std::size_t skipped_tracks = 0;
  for (std::size_t f = 0; f < seq.size(); ++f) {
    ClassFrame& cf = out[f];
    std::set<int> gt_ids;
    std::set<int> track_ids;
    for (const Object3D& o : seq[f].gt) {
      if (o.cls == ObjectClass::DontCare) {
        if (config.kitti.enabled) cf.dontcare.push_back(required_image_box(o, seq_index, f, "DontCare region"));
        continue;
      }
      if (!wanted(o.cls)) continue;
      if (o.id < 0) {
        ++skipped_gt;
        continue;
      }
      if (!gt_ids.insert(o.id).second) {
        throw std::invalid_argument("sequence " + std::to_string(seq_index) + " frame " +
                                    std::to_string(f) + ": ground-truth id " + std::to_string(o.id) +
                                    " appears twice");
      }
      cf.gt.push_back(&o);
    }
    for (const Object3D& o : seq[f].tracks) {
      if (!(o.cls == cls || (distractor_tracks && is_distractor(o.cls, cls, config, rules)))) continue;
      if (o.id < 0) {
        ++skipped_tracks;
        continue;
      }
      if (!track_ids.insert(o.id).second) {
        throw std::invalid_argument("sequence " + std::to_string(seq_index) + " frame " +
                                    std::to_string(f) + ": track id " + std::to_string(o.id) +
                                    " appears twice");
      }
      if (!std::isfinite(o.score)) {
        throw std::invalid_argument("sequence " + std::to_string(seq_index) + " frame " +
                                    std::to_string(f) + ": track " + std::to_string(o.id) +
                                    " has a non-finite score");
      }
      cf.tracks.push_back(&o);
    }
  }
  if (skipped_gt + skipped_tracks > 0) {
    warn(warnings, "MOT evaluation of " + std::string(to_string(cls)) + ", sequence " +
                       std::to_string(seq_index) + ": skipped " + std::to_string(skipped_gt) +
                       " ground-truth objects and " + std::to_string(skipped_tracks) +
                       " tracks with a negative id");
  }
  return out;
}

Eigen::MatrixXd similarity_matrix(const ClassFrame& frame, const MotConfig& config) {
  Eigen::MatrixXd s(static_cast<Eigen::Index>(frame.gt.size()),
                    static_cast<Eigen::Index>(frame.tracks.size()));
  for (std::size_t i = 0; i < frame.gt.size(); ++i) {
    for (std::size_t j = 0; j < frame.tracks.size(); ++j) {
      s(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          mot_similarity(*frame.gt[i], *frame.tracks[j], config);
    }
  }
  return s;
}

double intersection_over_area(const Box2& box, const Box2& region) {
  const double w = std::min(box.x2, region.x2) - std::max(box.x1, region.x1);
  const double h = std::min(box.y2, region.y2) - std::max(box.y1, region.y1);
  const double area = (box.x2 - box.x1) * (box.y2 - box.y1);
  if (w <= 0.0 || h <= 0.0 || area <= kEps) return 0.0;
  return w * h / area;
}

const Box2& required_image_box(const Object3D& o, std::size_t seq, std::size_t frame, const char* who) {
  if (!o.image_box) {
    throw std::invalid_argument("sequence " + std::to_string(seq) + " frame " + std::to_string(frame) +
                                ": " + who + " " + std::to_string(o.id) +
                                " has no image box, which the KITTI rules need (project the boxes "
                                "or set kitti.enabled = false)");
  }
  const Box2& b = *o.image_box;
  if (!(std::isfinite(b.x1) && std::isfinite(b.y1) && std::isfinite(b.x2) && std::isfinite(b.y2))) {
    throw std::invalid_argument("sequence " + std::to_string(seq) + " frame " + std::to_string(frame) +
                                ": " + who + " " + std::to_string(o.id) + " has a non-finite image box");
  }
  return b;
}

}  // namespace detail
}  // namespace liotrack
