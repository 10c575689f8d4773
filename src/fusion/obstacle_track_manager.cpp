#include "liotrack/fusion/obstacle_track_manager.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace liotrack {

namespace {


bool nonneg(double v) { return std::isfinite(v) && v >= 0.0; }

// The measurement vector [x y w l psi] of a completed rectangle (visible extents), psi taken
// modulo pi nearest `psi_ref`.
Vec5 to_measurement(const CompletedRect& r, double psi_ref) {
  double psi = r.heading;
  if (std::abs(angle_diff(psi, psi_ref)) > 0.5 * kPi) psi = wrap_angle(psi + kPi);
  Vec5 y;
  y << r.center.x(), r.center.y(), r.visible_width, r.visible_length, psi;
  return y;
}

// R of a measurement: the filter's, plus for a partial view its unexplained extent p along
// each object axis a: (p/2)^2 a a^T on the centre and p^2 on that visible extent.
Mat5 measurement_noise(const ObstacleKalmanFilter& kf, const CompletedRect& r) {
  Mat5 R = kf.measurement_noise();
  const Vec2 a_len(std::cos(r.heading), std::sin(r.heading));
  const Vec2 a_wid(-a_len.y(), a_len.x());
  R.topLeftCorner<2, 2>() += 0.25 * (r.partial_length * r.partial_length * a_len * a_len.transpose() +
                                     r.partial_width * r.partial_width * a_wid * a_wid.transpose());
  R(2, 2) += r.partial_width * r.partial_width;
  R(3, 3) += r.partial_length * r.partial_length;
  return R;
}

// The gate's offset of a partial view of a confirmed track. ObstacleTracker::refine gives the
// update of a face seen squarely (seen fraction s) but shorter than the track a centre
// uncertain by half the unexplained extent p = s * (track size - visible extent) along that
// object axis a: any centre within p/2 of the track along a is as likely as the track's own
// (the visible part may be any part of the hull), so the gate shrinks the offset's component
// along a by up to p/2 before the Mahalanobis test. Without it a partial view of a boat longer
// than the prior (a 14 m hull seen 8 m long) lies up to (size - visible)/2 from its track and
// starts a second one (harbour seed 3). Not for boxes cut by the image border: their cluster
// may be anything the frustum cut (a quay edge next to a moored boat), and complete_cut already
// placed their centre.
Vec2 partial_view_offset(const Vec2& d, const CompletedRect& c, const Vec2& size) {
  const double pl = c.seen_length * std::max(0.0, size.x() - c.visible_length);
  const double pw = c.seen_width * std::max(0.0, size.y() - c.visible_width);
  const Vec2 a_len(std::cos(c.heading), std::sin(c.heading));
  const Vec2 a_wid(-a_len.y(), a_len.x());
  auto shrink = [](double v, double by) { return std::copysign(std::max(0.0, std::abs(v) - by), v); };
  return shrink(d.dot(a_len), 0.5 * pl) * a_len + shrink(d.dot(a_wid), 0.5 * pw) * a_wid;
}

}  // namespace

void ObstacleTrackManagerConfig::validate() const {
  kf.validate();
  require(std::isfinite(gate_chi2) && gate_chi2 > 0.0, "gate_chi2", "must be finite and > 0");
  require(nonneg(completion_sigma), "completion_sigma", "must be finite and >= 0");
  require(std::isfinite(max_distance) && max_distance > 0.0, "max_distance", "must be finite and > 0");
  require(min_hits >= 1, "min_hits", "must be >= 1");
  require(max_misses >= 0, "max_misses", "must be >= 0");
  require(tentative_max_misses >= 0, "tentative_max_misses", "must be >= 0");
  require(nonneg(heading_speed), "heading_speed", "must be finite and >= 0");
  require(nonneg(moving_speed), "moving_speed", "must be finite and >= 0");
  require(nonneg(moving_chi2), "moving_chi2", "must be finite and >= 0");
  require(moving_frames >= 1, "moving_frames", "must be >= 1");
  require(nonneg(min_displacement), "min_displacement", "must be finite and >= 0");
  require(displacement_samples >= 1, "displacement_samples", "must be >= 1");
  require(nonneg(static_speed) && static_speed <= moving_speed, "static_speed",
          "must be finite, >= 0 and <= moving_speed");
  require(static_frames >= 1, "static_frames", "must be >= 1");
  require(std::isfinite(structure_length) && structure_length > 0.0, "structure_length", "must be finite and > 0");
  require(std::isfinite(reorient_ratio) && reorient_ratio >= 1.0, "reorient_ratio", "must be finite and >= 1");
  require(nonneg(reorient_margin), "reorient_margin", "must be finite and >= 0");
}

ObstacleTrackManager::ObstacleTrackManager(const ObstacleTrackManagerConfig& config) : config_(config) {
  config_.validate();
}

void ObstacleTrackManager::reset() {
  tracks_.clear();
  t_.reset();
}

Obstacle ObstacleTrackManager::to_obstacle(const Track& tr) const {
  const Vec7& x = tr.kf.state();
  Obstacle o;
  o.id = tr.id;
  o.cls = tr.cls;
  o.state = !tr.confirmed ? TrackState::Tentative : (tr.misses == 0 ? TrackState::Confirmed : TrackState::Coasting);
  o.motion = tr.motion;
  o.position = x.segment<2>(kX);
  o.velocity = x.segment<2>(kVx);
  o.heading = x(kPsi);
  o.width = std::max(x(kW), tr.prior.y());
  o.length = std::max(x(kL), tr.prior.x());
  o.position_cov = tr.kf.covariance().block<2, 2>(kX, kX);
  o.visible_width = x(kW);
  o.visible_length = x(kL);
  o.detection_index = tr.misses == 0 ? tr.detection_index : -1;
  o.label_track_id = tr.misses == 0 ? tr.label_track_id : -1;
  o.hits = tr.hits;
  o.misses = tr.misses;
  o.score = tr.score;
  o.structure = tr.structure;
  return o;
}

void ObstacleTrackManager::update_motion(Track& tr, bool measured) {
  const Vec7& x = tr.kf.state();
  const Vec2 v = x.segment<2>(kVx);
  const double speed = v.norm();
  const Mat2 Pv = tr.kf.covariance().block<2, 2>(kVx, kVx);
  if (measured) {
    const bool significant = v.dot(Pv.ldlt().solve(v)) > config_.moving_chi2;
    const auto k = static_cast<std::size_t>(config_.displacement_samples);
    const Vec2 c = x.segment<2>(kX);
    if (tr.first_centres.size() < k) tr.first_centres.push_back(c);
    tr.last_centres.push_back(c);
    if (tr.last_centres.size() > k) tr.last_centres.pop_front();
    Vec2 a = Vec2::Zero();
    Vec2 b = Vec2::Zero();
    for (const Vec2& p : tr.first_centres) a += p;
    for (const Vec2& p : tr.last_centres) b += p;
    const double displacement = (b / static_cast<double>(tr.last_centres.size()) -
                                 a / static_cast<double>(tr.first_centres.size())).norm();
    tr.moving_count = (speed >= config_.moving_speed && significant) ? tr.moving_count + 1 : 0;
    tr.static_count = speed < config_.static_speed ? tr.static_count + 1 : 0;
    if (tr.structure) {
      tr.motion = MotionState::Static;
    } else if (tr.moving_count >= config_.moving_frames && displacement >= config_.min_displacement) {
      tr.motion = MotionState::Moving;
    } else if (tr.static_count >= config_.static_frames) {
      tr.motion = MotionState::Static;
    }
  }
  // Orientation. A moving obstacle's length axis is its course: turn by a quarter when the
  // heading is closer to the course's normal (a track born from an end-on view), by a half
  // when it points backwards (Eq. 2 leaves the sign of psi open). A slow one keeps l >= w.
  // The course is evidence only when the velocity is significant (chi-square(2) > moving_chi2,
  // about 3 sigma: the course then within ~20 deg): a slow boat's noisy velocity just above
  // heading_speed turned its track by a quarter, away from its own measurements (harbour seed 3).
  const bool course_known = speed > config_.heading_speed && v.dot(Pv.ldlt().solve(v)) > config_.moving_chi2;
  if (course_known) {
    const double course = std::atan2(v.y(), v.x());
    const double d = angle_diff_mod_pi(course, tr.kf.state()(kPsi));
    if (std::abs(d) > 0.25 * kPi) reorient(tr, d > 0 ? 0.5 * kPi : -0.5 * kPi);
    if (std::abs(angle_diff(course, tr.kf.state()(kPsi))) > 0.5 * kPi) {
      Vec7 flipped = tr.kf.state();
      flipped(kPsi) += kPi;
      tr.kf.set_state(flipped, tr.kf.covariance());
    }
  } else if (x(kW) > config_.reorient_ratio * x(kL) + config_.reorient_margin) {
    reorient(tr, 0.5 * kPi);
  }
}

void ObstacleTrackManager::reorient(Track& tr, double quarter) {
  // psi += +-pi/2 and the length and width swap roles (state and covariance).
  Vec7 x = tr.kf.state();
  Mat7 P = tr.kf.covariance();
  x(kPsi) += quarter;
  std::swap(x(kW), x(kL));
  P.row(kW).swap(P.row(kL));
  P.col(kW).swap(P.col(kL));
  tr.kf.set_state(x, P);
}

void ObstacleTrackManager::record(Track& tr, double t, bool measured) {
  const Vec7& x = tr.kf.state();
  ObstacleSample s;
  s.t = t;
  s.position = x.segment<2>(kX);
  s.velocity = x.segment<2>(kVx);
  s.heading = x(kPsi);
  s.width = std::max(x(kW), tr.prior.y());
  s.length = std::max(x(kL), tr.prior.x());
  s.visible_width = x(kW);
  s.visible_length = x(kL);
  s.measured = measured;
  s.motion = tr.motion;
  if (!tr.confirmed) {
    tr.pending.push_back(s);
    return;
  }
  ObstacleHistory& h = histories_[tr.id];
  if (h.id < 0) {
    h.id = tr.id;
    h.cls = tr.cls;
    h.samples = std::move(tr.pending);
    tr.pending.clear();
  }
  h.samples.push_back(s);
}

std::vector<Obstacle> ObstacleTrackManager::step(double t, const std::vector<ObstacleMeasurement>& meas,
                                                 const MeasurementRefiner& refine) {
  if (!std::isfinite(t)) throw std::invalid_argument("ObstacleTrackManager::step: non-finite time");
  if (t_ && !(t > *t_)) tracks_.clear();  // time went back or stood still: restart
  const double dt = t_ ? t - *t_ : 0.0;
  t_ = t;
  // 1. Predict.
  for (Track& tr : tracks_) tr.kf.predict(dt);
  // 2. Costs.
  const auto n = static_cast<Eigen::Index>(tracks_.size());
  const auto m = static_cast<Eigen::Index>(meas.size());
  Eigen::MatrixXd cost = Eigen::MatrixXd::Constant(n, m, kForbidden);
  const double extra = config_.completion_sigma * config_.completion_sigma;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Track& tr = tracks_[static_cast<std::size_t>(i)];
    const Vec7& x = tr.kf.state();
    Mat2 S = tr.kf.covariance().block<2, 2>(kX, kX) + tr.kf.measurement_noise().topLeftCorner<2, 2>();
    S.diagonal().array() += extra;
    const Eigen::LDLT<Mat2> Sinv(S);
    for (Eigen::Index j = 0; j < m; ++j) {
      const ObstacleMeasurement& mj = meas[static_cast<std::size_t>(j)];
      if (config_.class_gate && mj.cls != tr.cls) continue;
      // A box cut by the image border neither starts nor grows a tentative track.
      if (mj.truncated && !tr.confirmed && !config_.birth_from_truncated) continue;
      // The measurement as this track would see it: completed along the track's axes.
      const Vec2 size(x(kL), x(kW));
      const Vec2 reference = tr.confirmed ? mj.prior.cwiseMax(size) : mj.prior;
      Vec2 d = mj.completed.center - x.segment<2>(kX);
      if (!mj.prior.isZero() || tr.confirmed) {
        const CompletedRect c =
            centre_on_box(mj, complete_cut(complete_rect(mj.visible, mj.sensor_xy, reference, x(kPsi), mj.face_view),
                                           mj.visible, mj.cut, mj.sensor_xy, mj.prior.cwiseMax(size)));
        d = c.center - x.segment<2>(kX);
        if (!d.allFinite() || d.norm() > config_.max_distance) continue;
        if (tr.confirmed && config_.partial_view_gate && !mj.truncated) d = partial_view_offset(d, c, size);
      }
      if (!d.allFinite() || d.norm() > config_.max_distance) continue;
      const double d2 = d.dot(Sinv.solve(d));
      if (d2 <= config_.gate_chi2) cost(i, j) = d2;
    }
  }
  const Assignment a = solve_assignment(cost, config_.assignment);
  // 3. Updates, misses, births.
  for (Eigen::Index i = 0; i < n; ++i) {
    Track& tr = tracks_[static_cast<std::size_t>(i)];
    const int j = a.col_of_row[static_cast<std::size_t>(i)];
    if (j < 0) {
      ++tr.misses;
      continue;
    }
    const ObstacleMeasurement& mj = meas[static_cast<std::size_t>(j)];
    const Vec7& x = tr.kf.state();
    TrackHint hint;
    hint.id = tr.id;
    hint.position = x.segment<2>(kX);
    hint.velocity = x.segment<2>(kVx);
    hint.heading = x(kPsi);
    hint.size = Vec2(x(kL), x(kW));
    hint.confirmed = tr.confirmed;
    const CompletedRect r = refine ? refine(mj, hint) : mj.completed;
    tr.kf.update(to_measurement(r, x(kPsi)), measurement_noise(tr.kf, r));
    ++tr.hits;
    tr.misses = 0;
    tr.prior = mj.prior;
    tr.detection_index = mj.detection_index;
    tr.label_track_id = mj.label_track_id;
    tr.score = mj.score;
    if (mj.visible.length > config_.structure_length) tr.structure = true;
    if (!tr.confirmed && tr.hits >= config_.min_hits) tr.confirmed = true;
  }
  for (Eigen::Index j = 0; j < m; ++j) {
    if (a.row_of_col[static_cast<std::size_t>(j)] >= 0) continue;
    const ObstacleMeasurement& mj = meas[static_cast<std::size_t>(j)];
    if (!mj.completed.center.allFinite() || (mj.truncated && !config_.birth_from_truncated)) continue;
    Track tr(config_.kf);
    tr.id = next_id_++;
    tr.cls = mj.cls;
    tr.kf.initialize(to_measurement(mj.completed, mj.completed.heading));
    tr.hits = 1;
    tr.prior = mj.prior;
    tr.detection_index = mj.detection_index;
    tr.label_track_id = mj.label_track_id;
    tr.score = mj.score;
    tr.structure = mj.visible.length > config_.structure_length;
    tr.confirmed = tr.hits >= config_.min_hits;
    tracks_.push_back(std::move(tr));
  }
  // Deaths.
  std::erase_if(tracks_, [&](const Track& tr) {
    return tr.misses > (tr.confirmed ? config_.max_misses : config_.tentative_max_misses);
  });
  // 4-5. Heading by motion, motion state, histories, report.
  std::vector<Obstacle> out;
  for (Track& tr : tracks_) {
    update_motion(tr, tr.misses == 0);
    record(tr, t, tr.misses == 0);
    if (tr.confirmed || config_.report_tentative) out.push_back(to_obstacle(tr));
  }
  return out;
}

std::vector<Obstacle> ObstacleTrackManager::tracks() const {
  std::vector<Obstacle> out;
  out.reserve(tracks_.size());
  for (const Track& tr : tracks_) out.push_back(to_obstacle(tr));
  return out;
}

}  // namespace liotrack
