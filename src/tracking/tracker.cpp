#include "liotrack/tracking/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "liotrack/geometry/box_gaussian.hpp"
#include "liotrack/geometry/overlap.hpp"

namespace liotrack {

namespace {


bool is_ab3dmot(TrackerMethod m) { return m == TrackerMethod::Ab3dmot; }
// The ESKF update of Eqs. 8-13 (else the state jumps to the detection: "w/o ESKF").
bool uses_eskf_update(TrackerMethod m) {
  return m == TrackerMethod::LioTrack || m == TrackerMethod::NoNdd;
}
// NDD for slow objects (else the pose difference for all: "w/o NDD").
bool uses_ndd(TrackerMethod m) { return m == TrackerMethod::LioTrack || m == TrackerMethod::NoEskf; }

// The ESKF configuration a track of this method runs with: without the ESKF there is no
// velocity state; the velocity comes from finite differences (the CLAV model of Eq. 1).
EskfConfig eskf_config_for(TrackerMethod m, EskfConfig c) {
  if (!uses_eskf_update(m)) c.velocity = EskfVelocity::External;
  return c;
}

SE3 turned(const SE3& T) { return T * SE3(SO3::rot_z(kPi), Vec3::Zero()); }

std::string fmt_t(double t) {
  std::ostringstream s;
  s.precision(9);
  s << t;
  return s.str();
}

const char* invalid_reason(const Object3D& d) {
  if (!d.box.center.allFinite() || !d.box.size.allFinite() || !std::isfinite(d.box.yaw) ||
      !std::isfinite(d.score)) {
    return "a non-finite value";
  }
  if (!(d.box.size.minCoeff() > 0.0)) return "a size that is not positive";
  return nullptr;
}

// Finite-difference velocity xi = Log(T_a^-1 T_b) / dt (Eq. 2 form): the stand-in for the joint
// optimiser's velocity in the External mode, and the CLAV model's velocity without the ESKF.
Vec6 finite_difference(const SE3& T_a, const SE3& T_b, double dt) {
  return T_a.between(T_b).log() / dt;
}

// Motion confirmation (ClassTrackingConfig::motion_*), at an update at t with the posterior
// velocity v (the corridor still ends at the previous update): the track has left its birth
// detection, the filter says it moves, and its positions over the last motion_window updates
// moved along v by the share motion_consistency of what v predicts.
bool passes_motion_test(const Track& tr, double t, const Vec3& v, const ClassTrackingConfig& p) {
  const Vec2 p_now = tr.pose().translation().head<2>();
  const Vec2 v_xy = v.head<2>();
  const double speed = v_xy.norm();
  if ((p_now - tr.p_birth.head<2>()).norm() <= p.motion_displacement || speed <= p.motion_speed) return false;
  const auto w = static_cast<std::size_t>(p.motion_window);
  if (tr.corridor.size() < w) return false;
  const CorridorPoint& then = tr.corridor[tr.corridor.size() - w];
  const double along = (p_now - then.T_world_obj.translation().head<2>()).dot(v_xy / speed);
  return along >= p.motion_consistency * speed * (t - then.t);
}

}  // namespace

struct Tracker::Prepared {
  int index = 0;                    // in the input vector
  ObjectClass cls = ObjectClass::Unknown;
  const ClassTrackingConfig* params = nullptr;
  SE3 T_world_obs;                  // tracking frame
  Box3 box;                         // tracking frame
  double score = 0.0;
  Mat6 V = Mat6::Identity();        // observation covariance (Eq. 8), tracking frame
};

Tracker::Tracker(const TrackerConfig& config, WarningSink warnings)
    : config_(config), warnings_(std::move(warnings)) {
  config_.validate();
}

bool Tracker::set_track_velocity(int id, const Vec6& xi) {
  for (Track& tr : tracks_) {
    if (tr.id != id) continue;
    auto* f = std::get_if<ObjectEskf>(&tr.filter);
    if (!f) return false;
    f->set_velocity(xi);
    return true;
  }
  return false;
}

double Tracker::pair_cost(const Track& track, const Prepared& det) const {
  const ClassTrackingConfig& p = *det.params;
  const Box3 tb = track.box();
  const double distance_xy = (tb.center - det.box.center).head<2>().norm();

  if (track.ab3dmot()) {
    // AB3DMOT's affinity as a cost, not gated here (see associate()): -GIoU, or the centre
    // distance. Beyond the pre-gate GIoU is taken at its limit -1 (cost 1) without computing it.
    if (p.baseline_metric == BaselineMetric::Distance3d) return (tb.center - det.box.center).norm();
    return distance_xy > p.max_center_distance ? 1.0 : -giou_3d(tb, det.box);
  }
  if (distance_xy > p.max_center_distance) return kForbidden;

  // The ESKF family. A track whose velocity is still unknown (born one frame ago, or with a
  // velocity standard deviation above the fast threshold) is associated by the pose
  // difference, whose covariance carries the velocity uncertainty; NDD knows nothing of it.
  const ObjectEskf& f = *track.eskf();
  const Mat12& P = f.covariance();
  const bool external = f.config().velocity == EskfVelocity::External;
  const bool velocity_unknown =
      external ? track.hits < 2
               : std::sqrt(P.block<3, 3>(6, 6).diagonal().maxCoeff()) > p.fast_speed_enter;
  if (uses_ndd(config_.method) && !track.fast() && !velocity_unknown) {
    const double d = ndd(tb, det.box, config_.ndd);  // r_S, Eq. 17
    return d <= p.ndd_gate ? d / p.ndd_gate : kForbidden;
  }
  Mat6 S6 = P.topLeftCorner<6, 6>() + det.V;
  if (external && track.hits < 2) {
    // No velocity yet: the prior on it spreads the predicted position.
    const double dt = track.t_predict - track.t_update;
    const Mat3 R = f.pose().rotation();
    const Vec3 s = f.config().initial_sigma_velocity * dt;
    S6.topLeftCorner<3, 3>() += R * s.cwiseAbs2().asDiagonal() * R.transpose();
  }
  const Vec4 r = pose_difference(f.pose(), det.T_world_obs);  // r_F
  const double m2 = mahalanobis_squared(r, pose_difference_covariance(S6, f.pose().so3()));
  return m2 <= p.mahalanobis_gate ? m2 / p.mahalanobis_gate : kForbidden;
}

void Tracker::associate(const std::vector<Prepared>& dets, const std::vector<int>& det_indices,
                        const std::vector<int>& track_indices, std::vector<int>& det_of_track,
                        std::vector<int>& track_of_det) const {
  // One problem per class: pairs across classes are never allowed, so the joint problem is
  // block-diagonal and each block can use its class's assignment method.
  std::vector<ObjectClass> classes;
  for (const int j : det_indices) {
    if (std::find(classes.begin(), classes.end(), dets[j].cls) == classes.end()) {
      classes.push_back(dets[j].cls);
    }
  }
  for (const ObjectClass cls : classes) {
    std::vector<int> rows;
    std::vector<int> cols;
    for (const int k : track_indices) {
      if (tracks_[k].cls == cls) rows.push_back(k);
    }
    for (const int j : det_indices) {
      if (dets[j].cls == cls) cols.push_back(j);
    }
    if (rows.empty() || cols.empty()) continue;
    Eigen::MatrixXd cost(rows.size(), cols.size());
    for (std::size_t a = 0; a < rows.size(); ++a) {
      for (std::size_t b = 0; b < cols.size(); ++b) {
        cost(a, b) = pair_cost(tracks_[rows[a]], dets[cols[b]]);
      }
    }
    const ClassTrackingConfig& p = *dets[cols.front()].params;
    const Assignment result = solve_assignment(cost, p.assignment);
    // AB3DMOT assigns on the whole affinity matrix and drops the pairs below its threshold
    // afterwards (its data_association()); LIO-Track's costs are already gated (kForbidden).
    const double ab3dmot_max_cost =
        p.baseline_metric == BaselineMetric::Distance3d ? p.distance_gate : -p.giou_gate;
    for (std::size_t a = 0; a < rows.size(); ++a) {
      const int b = result.col_of_row[a];
      if (b < 0) continue;
      if (is_ab3dmot(config_.method) && cost(a, b) > ab3dmot_max_cost) continue;
      det_of_track[rows[a]] = cols[b];
      track_of_det[cols[b]] = rows[a];
    }
  }
}

Track Tracker::start_track(const Prepared& det, double t) {
  const ClassTrackingConfig& p = *det.params;
  Track tr;
  tr.id = next_id_++;
  tr.cls = det.cls;
  tr.hits = 1;
  tr.t_birth = tr.t_update = tr.t_predict = t;
  tr.score = det.score;
  tr.score_sum = det.score;
  if (is_ab3dmot(config_.method)) {
    tr.filter = Ab3dmotFilter(config_.ab3dmot, det.box);
  } else {
    tr.filter = ObjectEskf(eskf_config_for(config_.method, p.eskf), det.T_world_obs, det.V);
    tr.size = BoxSizeFilter(det.box.size, p.size_obs_sigma);
  }
  tr.T_world_last = tr.pose();
  tr.p_birth = det.box.center;
  tr.status = tr.hits >= p.min_hits ? TrackStatus::Confirmed : TrackStatus::Tentative;
  tr.corridor.push_back({tr.pose(), tr.box(), t, false});
  return tr;
}

void Tracker::update_track(Track& tr, const Prepared& det, double t) {
  const ClassTrackingConfig& p = *det.params;
  const double dt_update = t - tr.t_update;
  if (auto* kf = std::get_if<Ab3dmotFilter>(&tr.filter)) {
    kf->update(det.box);
  } else {
    ObjectEskf& f = std::get<ObjectEskf>(tr.filter);
    // Observation flip: a detection whose heading is closer to the predicted heading + pi is
    // the same box turned around (the detector's most common error, Sec. III-D).
    SE3 T_obs = det.T_world_obs;
    if (std::abs(angle_diff(heading(T_obs.so3()), heading(f.pose().so3()))) > 0.5 * kPi) {
      T_obs = turned(T_obs);
    }
    if (uses_eskf_update(config_.method)) {
      f.update(T_obs, det.V);  // Eqs. 8-13
      if (f.config().velocity == EskfVelocity::External) {
        f.set_velocity(finite_difference(tr.T_world_last, f.pose(), dt_update));
      }
    } else {
      f.reset_to(T_obs, det.V);
      f.set_velocity(finite_difference(tr.T_world_last, T_obs, dt_update));
    }
    tr.size.update(det.box.size, p.size_obs_sigma, p.size_process_sigma);
    tr.T_world_last = f.pose();
    // Heading consistent with the motion: a track that keeps moving backwards has the heading
    // of a flipped first detection; turn it (and everything expressed in its body frame).
    const double forward = f.velocity()[0];
    tr.backward_updates = forward < -p.heading_flip_speed ? tr.backward_updates + 1 : 0;
    if (tr.backward_updates >= p.heading_flip_frames) {
      f.flip_heading();
      tr.T_world_last = f.pose();
      tr.backward_updates = 0;
      for (CorridorPoint& c : tr.corridor) c.T_world_obj = turned(c.T_world_obj);
    }
  }
  ++tr.hits;
  tr.misses = 0;
  tr.t_update = t;
  tr.score = det.score;
  tr.score_sum += det.score;
  if (tr.hits >= p.min_hits) tr.status = TrackStatus::Confirmed;
  const Vec3 v = tr.velocity(config_.frame_period);
  if (tr.motion_class.update(v.norm(), p.fast_speed_enter, p.fast_speed_exit)) ++tr.moving_updates;
  if (p.motion_updates > 0 && !tr.motion_confirmed) {
    tr.motion_streak = passes_motion_test(tr, t, v, p) ? tr.motion_streak + 1 : 0;
    tr.motion_confirmed = tr.motion_streak >= p.motion_updates;
  }
  tr.corridor.push_back({tr.pose(), tr.box(), t, tr.fast()});
  if (config_.max_corridor_length > 0 &&
      tr.corridor.size() > static_cast<std::size_t>(config_.max_corridor_length)) {
    tr.corridor.erase(tr.corridor.begin());
  }
}

TrackerStep Tracker::update(double t, const std::vector<Object3D>& detections_lidar,
                            const std::optional<SE3>& T_world_lidar) {
  if (!std::isfinite(t)) throw std::invalid_argument("Tracker::update: stamp is not finite");
  if (last_t_ && !(t > *last_t_)) {
    throw std::invalid_argument("Tracker::update: frames out of order: t = " + fmt_t(t) +
                                " s is not after the previous frame at " + fmt_t(*last_t_) + " s");
  }
  if (T_world_lidar && !T_world_lidar->matrix().allFinite()) {
    throw std::invalid_argument("Tracker::update: T_world_lidar at t = " + fmt_t(t) +
                                " s is not finite");
  }
  ++frame_;
  if (!world_frame_) world_frame_ = T_world_lidar.has_value();
  const bool world = *world_frame_;
  TrackerStep step;
  step.t = t;
  step.frame = frame_;
  step.world_frame = world;
  step.detection_track_ids.assign(detections_lidar.size(), -1);

  // Time gap: the missing frames are misses for every track.
  if (last_t_) {
    const double dt = t - *last_t_;
    if (dt > 1.5 * config_.frame_period) {
      step.num_missed_frames = std::max(1, static_cast<int>(std::lround(dt / config_.frame_period))) - 1;
      warn(warnings_, "tracker: gap of " + fmt_t(dt) + " s before t = " + fmt_t(t) + " s (" +
                          std::to_string(step.num_missed_frames) + " frames missing)");
    }
  }
  last_t_ = t;
  const auto dead = [this](const Track& tr) {
    const ClassTrackingConfig& p = *config_.for_class(tr.cls);
    return tr.misses >= (tr.status == TrackStatus::Tentative ? p.tentative_max_age : p.max_age);
  };
  if (step.num_missed_frames > 0) {
    for (Track& tr : tracks_) {
      tr.misses += step.num_missed_frames;
      if (tr.status == TrackStatus::Confirmed) tr.status = TrackStatus::Lost;
    }
    std::erase_if(tracks_, dead);
  }

  // Predict every track to t (Eq. 1 / the constant-velocity model).
  for (Track& tr : tracks_) {
    const double dt = t - tr.t_predict;
    if (auto* f = std::get_if<ObjectEskf>(&tr.filter)) {
      f->predict(dt);
    } else {
      std::get<Ab3dmotFilter>(tr.filter).predict(dt / config_.frame_period);
    }
    tr.t_predict = t;
    tr.age += 1 + step.num_missed_frames;
  }

  // Detections into the tracking frame.
  const bool have_pose = !world || T_world_lidar.has_value();
  const SE3 T_wl = world && T_world_lidar ? *T_world_lidar : SE3::identity();
  std::vector<Prepared> dets;
  if (!have_pose) {
    step.num_skipped_detections = static_cast<int>(detections_lidar.size());
    warn(warnings_, "tracker: no ego pose at t = " + fmt_t(t) + " s in a world-frame tracker; " +
                        std::to_string(detections_lidar.size()) + " detections skipped, tracks coast");
  } else {
    dets.reserve(detections_lidar.size());
    for (std::size_t i = 0; i < detections_lidar.size(); ++i) {
      const Object3D& d = detections_lidar[i];
      const ClassTrackingConfig* params = config_.for_class(d.cls);
      const char* why = params ? invalid_reason(d) : "an untracked class";
      if (why) {
        ++step.num_skipped_detections;
        warn(warnings_, "tracker: t = " + fmt_t(t) + " s, detection " + std::to_string(i) + " (" +
                            std::string(to_string(d.cls)) + ") skipped: " + why);
        continue;
      }
      if (d.score < std::max(config_.low_score, params->low_score)) continue;  // below the lowest stage
      Prepared p;
      p.index = static_cast<int>(i);
      p.cls = d.cls;
      p.params = params;
      p.T_world_obs = world ? T_wl * d.box.pose() : d.box.pose();
      p.box = world ? d.box.transformed(T_wl) : d.box;
      p.score = d.score;
      p.V = params->eskf.observation_covariance(T_wl.so3());
      dets.push_back(p);
    }
  }

  // Association in the order of ByteTrack: (1) high-score detections to confirmed and lost
  // tracks, (2) low-score detections to the confirmed and lost tracks left, (3) the high-score
  // detections left to tentative tracks. An established track thus never loses its detection
  // to a newborn one whose unknown velocity makes its gate wide. Without confirmed_first,
  // (1) and (3) are one joint assignment over all tracks (AB3DMOT).
  std::vector<int> high;
  std::vector<int> low;
  for (int j = 0; j < static_cast<int>(dets.size()); ++j) {
    (dets[j].score >= std::max(config_.high_score, dets[j].params->high_score) ? high : low).push_back(j);
  }
  std::vector<int> det_of_track(tracks_.size(), -1);
  std::vector<int> track_of_det(dets.size(), -1);
  std::vector<int> established;
  std::vector<int> tentative;
  for (int k = 0; k < static_cast<int>(tracks_.size()); ++k) {
    const bool is_tentative = tracks_[k].status == TrackStatus::Tentative;
    (is_tentative && config_.confirmed_first ? tentative : established).push_back(k);
  }
  const auto unmatched = [&](const std::vector<int>& idx, const std::vector<int>& of) {
    std::vector<int> out;
    for (const int i : idx) {
      if (of[i] < 0) out.push_back(i);
    }
    return out;
  };
  associate(dets, high, established, det_of_track, track_of_det);
  if (config_.second_stage && !low.empty()) {
    std::vector<int> left;
    for (const int k : unmatched(established, det_of_track)) {
      if (tracks_[k].status != TrackStatus::Tentative) left.push_back(k);
    }
    associate(dets, low, left, det_of_track, track_of_det);
  }
  if (!tentative.empty()) {
    associate(dets, unmatched(high, track_of_det), tentative, det_of_track, track_of_det);
  }

  // Update, coast, delete.
  for (std::size_t k = 0; k < tracks_.size(); ++k) {
    Track& tr = tracks_[k];
    if (det_of_track[k] >= 0) {
      const Prepared& d = dets[det_of_track[k]];
      update_track(tr, d, t);
      step.detection_track_ids[d.index] = tr.id;
    } else {
      ++tr.misses;
      if (tr.status == TrackStatus::Confirmed) tr.status = TrackStatus::Lost;
    }
  }
  std::erase_if(tracks_, dead);

  // Birth from the unmatched high-score detections.
  for (const int j : high) {
    if (track_of_det[j] >= 0) continue;
    tracks_.push_back(start_track(dets[j], t));
    step.detection_track_ids[dets[j].index] = tracks_.back().id;
  }

  // Report.
  const SE3 T_lidar_world = T_wl.inverse();
  for (const Track& tr : tracks_) {
    const ClassTrackingConfig& p = *config_.for_class(tr.cls);
    const bool current = tr.misses == 0 || config_.report_lost;
    const bool report = (tr.status != TrackStatus::Tentative && current) ||
                        (config_.report_warmup && frame_ < p.min_hits && current);
    if (!report || tr.score_sum < p.report_score * tr.hits) continue;
    if (p.motion_updates > 0 && !tr.motion_confirmed) continue;  // not seen moving yet
    Object3D o;
    o.frame = frame_;
    o.id = tr.id;
    o.cls = tr.cls;
    o.box = tr.box();
    o.score = tr.score;
    o.velocity = tr.velocity(config_.frame_period);
    step.objects.push_back(o);
    if (have_pose) {
      Object3D l = o;
      if (world) {
        l.box = o.box.transformed(T_lidar_world);
        l.velocity = T_lidar_world.so3() * o.velocity;
      }
      step.objects_lidar.push_back(l);
    }
  }
  return step;
}

std::vector<std::vector<Object3D>> track_sequence(
    const std::vector<std::vector<Object3D>>& detections_per_frame, const std::vector<double>& stamps,
    const std::vector<std::optional<SE3>>& T_world_lidar, const TrackerConfig& config,
    const WarningSink& warnings) {
  const std::size_t n = detections_per_frame.size();
  if (stamps.size() != n) {
    throw std::invalid_argument("track_sequence: " + std::to_string(stamps.size()) + " stamps for " +
                                std::to_string(n) + " frames");
  }
  if (!T_world_lidar.empty() && T_world_lidar.size() != n) {
    throw std::invalid_argument("track_sequence: " + std::to_string(T_world_lidar.size()) +
                                " poses for " + std::to_string(n) + " frames");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(stamps[i]) || (i > 0 && !(stamps[i] > stamps[i - 1]))) {
      throw std::invalid_argument("track_sequence: stamps[" + std::to_string(i) + "] = " +
                                  fmt_t(stamps[i]) + " s is not finite or not after the previous one");
    }
  }
  Tracker tracker(config, warnings);
  std::vector<std::vector<Object3D>> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::optional<SE3> pose = T_world_lidar.empty() ? std::nullopt : T_world_lidar[i];
    TrackerStep step = tracker.update(stamps[i], detections_per_frame[i], pose);
    for (Object3D& o : step.objects_lidar) o.frame = static_cast<int>(i);
    out.push_back(std::move(step.objects_lidar));
  }
  return out;
}

}  // namespace liotrack
