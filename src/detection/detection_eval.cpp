#include "liotrack/detection/detection_eval.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "liotrack/geometry/overlap.hpp"

namespace liotrack {

namespace {

double bev_range(const Box3& b) { return b.center.head<2>().norm(); }

// Match quality of a detection and a label: larger is better; nullopt when they do not match.
std::optional<double> quality(const Box3& det, const Box3& label, const DetectionEvalConfig& c) {
  if (c.criterion == MatchCriterion::BevIou) {
    const double iou = iou_bev(det, label);
    if (iou >= c.min_iou) return iou;
    return std::nullopt;
  }
  const double d = (det.center.head<2>() - label.center.head<2>()).norm();
  if (d <= c.max_center_distance) return -d;
  return std::nullopt;
}

std::optional<Vec2> pixel_of(const Vec3& p_lidar, const Camera& camera) {
  return camera.project(camera.T_cam_lidar * p_lidar);
}

bool inside(const Vec2& px, const Box2& b) { return px.x() >= b.x1 && px.x() <= b.x2 && px.y() >= b.y1 && px.y() <= b.y2; }

}  // namespace

void DetectionEvalConfig::validate() const {
  require(std::isfinite(min_iou) && min_iou > 0.0 && min_iou <= 1.0, "min_iou", "must be in (0, 1]");
  require(std::isfinite(max_center_distance) && max_center_distance > 0.0, "max_center_distance", "must be finite and > 0");
  require(std::isfinite(max_range) && max_range > 0.0, "max_range", "must be finite and > 0");
}

DetectionCounts& DetectionCounts::operator+=(const DetectionCounts& o) {
  tp += o.tp;
  fp += o.fp;
  fn += o.fn;
  ignored += o.ignored;
  return *this;
}

GroundCounts& GroundCounts::operator+=(const GroundCounts& o) {
  tp += o.tp;
  fp += o.fp;
  fn += o.fn;
  tn += o.tn;
  return *this;
}

std::vector<std::size_t> points_in_boxes(std::span<const Vec3> points, std::span<const Object3D> objects) {
  std::vector<std::size_t> count(objects.size(), 0);
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const Box3& b = objects[k].box;
    const double reach = 0.5 * b.size.head<2>().norm();
    for (const Vec3& p : points) {
      if (!p.allFinite() || (p.head<2>() - b.center.head<2>()).squaredNorm() > reach * reach) continue;
      if (b.contains(p)) ++count[k];
    }
  }
  return count;
}

DetectionMatches evaluate_detections(std::span<const Object3D> detections, std::span<const Object3D> labels,
                                     std::span<const Vec3> cloud, ObjectClass cls,
                                     std::span<const ObjectClass> equivalent, const DetectionEvalConfig& config,
                                     const std::optional<Camera>& camera) {
  config.validate();
  DetectionMatches out;
  out.label_of.assign(detections.size(), -1);
  out.false_positive.assign(detections.size(), false);

  const std::vector<std::size_t> inside_count = points_in_boxes(cloud, labels);
  std::vector<std::size_t> care;
  std::vector<std::size_t> ignore;
  std::vector<const Box2*> dont_care;
  for (std::size_t k = 0; k < labels.size(); ++k) {
    const Object3D& l = labels[k];
    if (l.cls == ObjectClass::DontCare) {
      if (l.image_box) dont_care.push_back(&*l.image_box);
      continue;
    }
    const bool same = l.cls == cls;
    const bool alike = std::find(equivalent.begin(), equivalent.end(), l.cls) != equivalent.end();
    if (same && bev_range(l.box) <= config.max_range && inside_count[k] >= config.min_points) {
      care.push_back(k);
    } else if (same || alike) {
      ignore.push_back(k);
    }
  }

  std::vector<std::size_t> order;
  for (std::size_t d = 0; d < detections.size(); ++d) {
    if (detections[d].cls == cls) order.push_back(d);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return detections[a].score > detections[b].score; });
  std::vector<bool> taken(labels.size(), false);
  for (const std::size_t d : order) {
    const Box3& det = detections[d].box;
    std::optional<double> best;
    std::size_t best_k = 0;
    for (const std::size_t k : care) {
      if (taken[k]) continue;
      const auto q = quality(det, labels[k].box, config);
      if (q && (!best || *q > *best)) {
        best = q;
        best_k = k;
      }
    }
    if (best) {
      taken[best_k] = true;
      out.label_of[d] = static_cast<int>(best_k);
      ++out.counts.tp;
      continue;
    }
    bool ignored = bev_range(det) > config.max_range;
    if (!ignored && camera) {
      const auto px = pixel_of(det.center, *camera);
      ignored = !px || px->x() < 0.0 || px->x() > camera->width || px->y() < 0.0 || px->y() > camera->height;
      if (!ignored) {
        ignored = std::any_of(dont_care.begin(), dont_care.end(), [&](const Box2* b) { return inside(*px, *b); });
      }
    }
    if (!ignored) {
      ignored = std::any_of(ignore.begin(), ignore.end(),
                            [&](std::size_t k) { return quality(det, labels[k].box, config).has_value(); });
    }
    if (ignored) {
      ++out.counts.ignored;
    } else {
      ++out.counts.fp;
      out.false_positive[d] = true;
    }
  }
  for (const std::size_t k : care) {
    if (!taken[k]) ++out.counts.fn;
  }
  return out;
}

GroundCounts evaluate_ground(std::span<const std::uint8_t> ground, const PointCloud& cloud, double max_range,
                             bool water_is_ground) {
  if (ground.size() != cloud.size() || cloud.semantic.size() != cloud.size()) {
    throw std::invalid_argument("evaluate_ground: mask, points and semantic labels differ in size");
  }
  GroundCounts c;
  const double r2 = max_range * max_range;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Vec3& p = cloud.points[i];
    if (!p.allFinite() || p.head<2>().squaredNorm() > r2) continue;
    const Semantic s = cloud.semantic[i];
    const bool truth = s == Semantic::Ground || (water_is_ground && s == Semantic::Water);
    const bool said = ground[i] != 0;
    if (truth && said) ++c.tp;
    else if (!truth && said) ++c.fp;
    else if (truth) ++c.fn;
    else ++c.tn;
  }
  return c;
}

}  // namespace liotrack
