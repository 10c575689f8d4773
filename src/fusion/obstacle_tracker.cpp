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
  return complete_rect(visible, m.sensor_xy, reference, hint.heading, m.face_view);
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
  std::vector<ObstacleMeasurement> meas;
  for (std::size_t b = 0; b < dets.size(); ++b) {
    if (!frustums.valid(b)) continue;
    auto m = measure_box(merged.points, merged.age, selected[b], frustums[b].box(), dets[b].cls, camera_,
                         T_inertial_lidar, up, config_.ground, config_.measurement);
    if (!m) continue;
    m->detection_index = static_cast<int>(dets[b].index);
    m->score = dets[b].detection.score;
    m->label_track_id = dets[b].detection.track_id;
    meas.push_back(std::move(*m));
  }
  // Duplicates (two boxes on one cluster): keep the better image fit, then the higher score.
  std::vector<std::size_t> order(meas.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (meas[a].fit_iou != meas[b].fit_iou) return meas[a].fit_iou > meas[b].fit_iou;
    return meas[a].score > meas[b].score;
  });
  std::vector<char> keep(meas.size(), 1);
  for (std::size_t oi = 0; oi < order.size(); ++oi) {
    if (!keep[order[oi]]) continue;
    for (std::size_t oj = oi + 1; oj < order.size(); ++oj) {
      const std::size_t i = order[oi];
      const std::size_t j = order[oj];
      if (keep[j] && (meas[i].visible.center - meas[j].visible.center).norm() < config_.duplicate_distance) keep[j] = 0;
    }
  }
  for (std::size_t i = 0; i < meas.size(); ++i) {
    if (keep[i]) measurements_.push_back(std::move(meas[i]));
  }
  out.num_measurements = measurements_.size();
  out.timing.clustering = watch.lap();

  out.obstacles = tracks_.step(frame.stamp, measurements_,
                               [this](const ObstacleMeasurement& m, const TrackHint& h) { return refine(m, h); });
  out.timing.tracking = watch.lap();
  return out;
}

}  // namespace liotrack
