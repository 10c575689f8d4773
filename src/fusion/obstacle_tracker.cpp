#include "liotrack/fusion/obstacle_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "liotrack/core/stopwatch.hpp"

namespace liotrack {

namespace {

void check_camera(const Camera& c) {
  if (!c.P.allFinite() || std::abs(c.P.leftCols<3>().determinant()) < 1e-12) {
    throw std::invalid_argument("ObstacleTracker: camera P is not finite or its left 3x3 block is singular");
  }
  if (c.width <= 0 || c.height <= 0) throw std::invalid_argument("ObstacleTracker: camera image size must be > 0");
  if (!c.T_cam_lidar.matrix().allFinite()) throw std::invalid_argument("ObstacleTracker: non-finite T_cam_lidar");
}

std::vector<Box2> whole_image(const Camera& c) { return {Box2{0.0, 0.0, double(c.width), double(c.height)}}; }

// Whether p lies in the rectangle r grown by `grow` on every side.
bool inside_rect(const BevRect& r, const Vec2& p, double grow) {
  const Vec2 u(std::cos(r.heading), std::sin(r.heading));
  const Vec2 d = p - r.center;
  return std::abs(d.dot(u)) <= 0.5 * r.length + grow && std::abs(d.x() * u.y() - d.y() * u.x()) <= 0.5 * r.width + grow;
}

}  // namespace

void ObstacleTrackerConfig::validate() const {
  detections.validate();
  frustum.validate();
  merger.validate();
  ground.validate();
  measurement.validate();
  tracks.validate();
  require(std::isfinite(duplicate_distance) && duplicate_distance >= 0.0, "duplicate_distance",
          "must be finite and >= 0");
  require(std::isfinite(exclusive_overlap) && exclusive_overlap >= 0.0 && exclusive_overlap <= 1.0,
          "exclusive_overlap", "must be in [0, 1]");
}

ObstacleTracker::ObstacleTracker(const Camera& camera, const ObstacleTrackerConfig& config)
    : camera_(camera), config_(config), merger_(config.merger), tracks_(config.tracks) {
  config_.validate();
  check_camera(camera_);
  FrustumConfig view_cfg = config_.frustum;
  view_cfg.inflate_px = 0.0;
  view_cfg.inflate_ratio = 0.0;
  view_ = FrustumSet(whole_image(camera_), camera_, view_cfg);
}

CompletedRect ObstacleTracker::refine(const ObstacleMeasurement& m, const TrackHint& hint) const {
  BevRect visible = m.visible;
  if (config_.compensate_object_motion && hint.confirmed &&
      std::any_of(m.age.begin(), m.age.end(), [](float a) { return a > 0.0f; })) {
    // An older sweep saw the object where it was `age` seconds ago; the extents are refitted
    // along the fitted heading (the shape barely turns in 0.1-0.2 s).
    std::vector<Vec2> pts = m.points;
    for (std::size_t i = 0; i < pts.size(); ++i) pts[i] += hint.velocity * static_cast<double>(m.age[i]);
    visible = rect_along(pts, m.visible.heading);
  }
  // The reference extent: the class prior, or the track's filtered visible size when larger
  // (a boat bigger than the prior, seen whole once).
  Vec2 reference = m.prior;
  if (config_.measurement.complete_hidden_extent && hint.confirmed) reference = reference.cwiseMax(hint.size);
  const CompletedRect r = complete_rect(visible, m.sensor_xy, reference, hint.heading, m.face_view);
  // Cut by the image border: the track's size (or the prior) is the best guess of the extent.
  CompletedRect out = complete_cut(r, visible, m.cut, m.sensor_xy, m.prior.cwiseMax(hint.size));
  if (hint.confirmed) {
    // A face seen squarely but shorter than the track's own size is a partial view.
    out.partial_length = std::max(out.partial_length, out.seen_length * std::max(0.0, hint.size.x() - out.visible_length));
    out.partial_width = std::max(out.partial_width, out.seen_width * std::max(0.0, hint.size.y() - out.visible_width));
  }
  return centre_on_box(m, out);
}

ObstacleFrame ObstacleTracker::process(const Frame& frame, const SE3& T_inertial_lidar, const WarningSink& sink) {
  ObstacleFrame out;
  out.frame_index = frame.index;
  out.stamp = frame.stamp;
  out.T_inertial_lidar = T_inertial_lidar;
  measurements_.clear();
  std::ostringstream where;
  where.precision(10);
  where << "frame " << frame.index << " (t=" << frame.stamp << " s)";
  if (!std::isfinite(frame.stamp) || !T_inertial_lidar.matrix().allFinite()) {
    warn(sink, where.str() + ": non-finite stamp or pose; frame skipped");
    out.has_pose = false;
    return out;
  }
  if (last_stamp_ && !(frame.stamp > *last_stamp_)) {
    warn(sink, where.str() + ": stamp not after the previous frame's; tracks and merged sweeps restarted");
    tracks_.reset();
    merger_.reset();
  }
  last_stamp_ = frame.stamp;
  if (trajectory_.empty() || frame.stamp > trajectory_.poses().back().t) trajectory_.push_back(frame.stamp, T_inertial_lidar);

  Stopwatch watch;
  // Merge: only what the camera can see is kept from each sweep.
  const auto in_view = view_.select(frame.cloud.points);
  std::vector<Vec3> visible_points;
  visible_points.reserve(in_view[0].size());
  for (const std::uint32_t i : in_view[0]) visible_points.push_back(frame.cloud.points[i]);
  merger_.add(std::move(visible_points), T_inertial_lidar, frame.stamp, sink);
  const MergedSweeps merged = merger_.merged();
  const std::vector<UsableDetection> dets =
      usable_detections(frame.detections_2d, camera_.width, camera_.height, config_.detections, sink);
  out.num_detections = dets.size();
  std::vector<Box2> boxes;
  boxes.reserve(dets.size());
  for (const UsableDetection& d : dets) boxes.push_back(d.box);
  const FrustumSet frustums(boxes, camera_, config_.frustum);
  const auto selected = frustums.select(merged.points);
  out.timing.frustum = watch.lap();

  // Measurements, one per box at most.
  const Vec3 up = config_.inertial_z_up ? Vec3::UnitZ() : Vec3(-Vec3::UnitZ());
  auto measure = [&](std::size_t b, std::span<const std::uint32_t> indices) {
    auto m = measure_box(merged.points, merged.age, indices, frustums[b].box(), dets[b].cls, camera_,
                         T_inertial_lidar, up, config_.ground, config_.measurement);
    if (m) {
      m->detection_index = static_cast<int>(dets[b].index);
      m->score = dets[b].detection.score;
      m->label_track_id = dets[b].detection.track_id;
    }
    return m;
  };
  std::vector<std::pair<ObstacleMeasurement, std::size_t>> meas;  // with its box
  for (std::size_t b = 0; b < dets.size(); ++b) {
    if (!frustums.valid(b)) continue;
    if (auto m = measure(b, selected[b])) meas.emplace_back(std::move(*m), b);
  }
  // Visit by decreasing image fit (then score). A measurement whose centre lies within
  // duplicate_distance of a kept one is a duplicate (two boxes on one cluster) and dropped.
  // One with at least exclusive_overlap of its points inside a kept one's rectangle (grown by
  // the clustering tolerance) took part of that object, e.g. of a boat passing in front of a
  // moored one: its box is measured again without the points in the kept rectangles.
  std::stable_sort(meas.begin(), meas.end(), [](const auto& a, const auto& b) {
    if (a.first.fit_iou != b.first.fit_iou) return a.first.fit_iou > b.first.fit_iou;
    return a.first.score > b.first.score;
  });
  const double grow = config_.measurement.clustering.tolerance;
  auto claimed = [&](const Vec2& p) {
    return std::any_of(measurements_.begin(), measurements_.end(),
                       [&](const ObstacleMeasurement& k) { return inside_rect(k.visible, p, grow); });
  };
  auto conflicts = [&](const ObstacleMeasurement& m) {
    for (const ObstacleMeasurement& k : measurements_) {
      if ((k.visible.center - m.visible.center).norm() < config_.duplicate_distance) return true;
    }
    return false;
  };
  auto overlap = [&](const ObstacleMeasurement& m) {
    std::size_t n = 0;
    for (const Vec2& p : m.points) n += claimed(p) ? 1 : 0;
    return m.points.empty() ? 0.0 : static_cast<double>(n) / static_cast<double>(m.points.size());
  };
  for (auto& [m, b] : meas) {
    if (conflicts(m)) continue;
    if (config_.exclusive_overlap > 0.0 && overlap(m) >= config_.exclusive_overlap) {
      std::vector<std::uint32_t> rest;
      rest.reserve(selected[b].size());
      for (const std::uint32_t i : selected[b]) {
        if (!claimed((T_inertial_lidar * merged.points[i]).head<2>())) rest.push_back(i);
      }
      auto again = measure(b, rest);
      if (!again || conflicts(*again) || overlap(*again) >= config_.exclusive_overlap) continue;
      m = std::move(*again);
    }
    measurements_.push_back(std::move(m));
  }
  out.num_measurements = measurements_.size();
  out.timing.clustering = watch.lap();

  out.obstacles = tracks_.step(frame.stamp, measurements_,
                               [this](const ObstacleMeasurement& m, const TrackHint& h) { return refine(m, h); });
  out.timing.tracking = watch.lap();
  return out;
}

}  // namespace liotrack
