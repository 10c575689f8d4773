#include "liotrack/pipeline/lio_track.hpp"

#include <algorithm>
#include <deque>
#include <map>
#include <set>
#include <stdexcept>

#include "liotrack/core/stopwatch.hpp"
#include "liotrack/odometry/smoother.hpp"
#include "liotrack/pipeline/object_window.hpp"
#include "liotrack/tracking/association.hpp"
#include "liotrack/tracking/tracker.hpp"

namespace liotrack {

void LioTrackConfig::validate() const {
  odometry.validate();
  tracker.validate();
  detector.validate();
  joint.validate();
  corridor.validate();
  map.validate();
  free_space.validate();
}

bool LioTrackConfig::corridors_online() const {
  return map.enabled && corridor.online && detections != DetectionSource::None;
}
bool LioTrackConfig::corridors_offline() const {
  return map.enabled && corridor.offline && detections != DetectionSource::None;
}
bool LioTrackConfig::free_space_online() const {
  return map.enabled && free_space.enabled && free_space.online && corridor.map_latency > 0.0;
}
bool LioTrackConfig::free_space_offline() const { return map.enabled && free_space.enabled; }

namespace {

Object3D with_pose(Object3D o, const SE3& T_world_obj, const Vec6& xi) {
  o.box.center = T_world_obj.translation();
  o.box.yaw = heading(T_world_obj.so3());
  o.velocity = T_world_obj.so3() * Vec3(xi.head<3>());
  return o;
}

bool is_pedestrian(ObjectClass c) {
  return c == ObjectClass::Pedestrian || c == ObjectClass::PersonSitting || c == ObjectClass::Person;
}

Object3D to_lidar(Object3D o, const SE3& T_lidar_world) {
  o.box = o.box.transformed(T_lidar_world);
  o.velocity = T_lidar_world.so3() * o.velocity;
  return o;
}

}  // namespace

struct LioTrack::Impl {
  LioTrackConfig cfg;
  Calibration calib;
  WarningSink sink;
  LioOdometry odom;
  Tracker tracker;
  std::optional<ClassicalDetector> detector;
  ObjectWindow window;
  CorridorFilter corridor;      // registration input (and which tracks are dynamic)
  CorridorFilter map_corridor;  // the map's flags: corridor.for_map()
  LabelledMap map;
  std::map<int, ObjectCorridor> corridors;
  std::vector<SE3> poses;  // final T_world_lidar of the processed sweeps (detector prediction)

  // Per-sweep scratch filled by the hooks.
  const Frame* frame = nullptr;
  std::vector<Object3D> detections;
  TrackerStep track_step;
  bool tracked = false;
  std::vector<int> coupled;
  int num_objects = 0;
  PointCloud sweep_copy;
  std::vector<std::uint8_t> removed_copy;
  bool have_sweep = false;
  LioTrackTiming timing;
  struct MapRange {  // one sweep's points in the labelled map, awaiting the latency check
    double stamp;
    std::size_t begin;
    std::size_t end;
  };
  std::deque<MapRange> pending;
  std::vector<RangeView> views;  // free space: the range images of every keyframe_step-th mapped sweep
  std::size_t mapped_sweeps = 0;
  std::optional<GroundHeightGrid> ground;  // free space online: the ground heights of the map so far

  Impl(const LioTrackConfig& c, const Calibration& cal, WarningSink s)
      : cfg(c), calib(cal), sink(std::move(s)), odom(odometry_config(c), cal, sink), tracker(c.tracker, sink),
        window(c.joint, c.tracker.ndd, cal.T_lidar_imu), corridor(c.corridor), map_corridor(corridor.for_map()), map(c.map) {
    if (cfg.detections == DetectionSource::Classical) detector.emplace(cfg.detector);
    if (cfg.free_space_online()) ground.emplace(cfg.free_space.ground_cell, cfg.free_space.ground_percentile);
    odom.set_point_filter([this](const PointCloud& sweep, double stamp, const SE3& T_pred) {
      return filter(sweep, stamp, T_pred);
    });
    odom.set_window_hook([this](Smoother& s, std::size_t k) { hook(s, k); });
  }

  static OdometryConfig odometry_config(const LioTrackConfig& c) {
    OdometryConfig o = c.odometry;
    if (c.joint.coupling != CouplingMode::None) o.smoother.linear_solver = LinearSolver::Sparse;
    return o;
  }

  [[nodiscard]] bool tracking_on() const { return cfg.detections != DetectionSource::None; }

  // The online corridor filter (Eq. 14) on the de-skewed sweep, before registration.
  std::vector<std::uint8_t> filter(const PointCloud& sweep, double stamp, const SE3& T_pred) {
    Stopwatch w;
    std::vector<std::uint8_t> keep;
    std::vector<std::uint8_t> keep_registration;
    std::vector<MovingObject> moving;
    if (cfg.corridor.online && tracking_on()) {
      std::vector<MovingObject> standing;  // registration_all_tracks: the other recent tracks
      for (const Track& tr : tracker.tracks()) {
        if (!tr.eskf() || stamp - tr.t_update > cfg.corridor.max_coast) continue;
        const auto c = corridors.find(tr.id);
        const bool dynamic = c != corridors.end() && corridor.dynamic(c->second.moving_updates);
        MovingObject m{tr.id, tr.eskf()->pose(), tr.eskf()->velocity(), tr.box().size, tr.t_predict};
        if (!dynamic) {
          if (cfg.corridor.registration_all_tracks) standing.push_back(m);
          continue;
        }
        const auto it = window.objects().find(tr.id);
        if (it != window.objects().end() && !it->second.states.empty() &&
            it->second.states.back().t >= tr.t_update) {
          m.T_world_obj = it->second.states.back().T_world_obj;  // the optimised state
          m.xi = it->second.states.back().xi;
          m.t = it->second.states.back().t;
        }
        moving.push_back(m);
      }
      keep = corridor.filter_sweep(sweep, stamp, T_pred, moving);
      if (!standing.empty()) {
        keep_registration = corridor.filter_sweep(sweep, stamp, T_pred, standing);
        for (std::size_t i = 0; i < keep.size(); ++i) keep_registration[i] &= keep[i];
      }
    }
    if (cfg.map.enabled) {
      sweep_copy = sweep;
      removed_copy.assign(sweep.size(), 0);
      std::vector<std::size_t> gone;
      for (std::size_t i = 0; i < keep.size(); ++i) {
        if (!keep[i]) gone.push_back(i);
      }
      // The map's rule differs only near the ground (map_ground_margin): the removed points
      // once more with it.
      const bool same = cfg.corridor.map_ground_margin == cfg.corridor.ground_margin;
      const std::vector<std::uint8_t> map_keep =
          same || gone.empty() ? std::vector<std::uint8_t>(gone.size(), 0)
                               : map_corridor.filter_sweep(sweep.select(gone), stamp, T_pred, moving);
      for (std::size_t j = 0; j < gone.size(); ++j) removed_copy[gone[j]] = map_keep[j] ? 0 : 1;
      have_sweep = true;
    }
    timing.corridor += w.elapsed();
    return keep_registration.empty() ? keep : keep_registration;
  }

  // The window hook: association at the registered pose, then the object states and factors.
  void hook(Smoother& s, std::size_t k) {
    if (cfg.joint.coupling == CouplingMode::None || !tracking_on()) return;
    Stopwatch w;
    const SE3 T_wl = s.pose(LioOdometry::state_block(k, "pose")) * window.body_lidar(s, k);
    track_step = tracker.update(frame->stamp, detections, T_wl);
    tracked = true;
    timing.tracking += w.lap();
    coupled = window.add_sweep(s, k, frame->stamp, tracker.tracks(), track_step, detections);
    num_objects = static_cast<int>(window.observed_at(k).size());
    timing.joint += w.lap();
  }

  void record_corridors(const TrackerStep& step, std::size_t k) {
    for (const int id : step.detection_track_ids) {
      if (id < 0) continue;
      for (const Track& tr : tracker.tracks()) {
        if (tr.id != id) continue;
        ObjectCorridor& c = corridors[id];
        c.id = id;
        c.cls = tr.cls;
        // In motion: the ESKF speed (the tracker's fast class without an ESKF).
        const bool moving = tr.eskf() ? tr.eskf()->velocity().head<3>().norm() > cfg.corridor.moving_speed : tr.fast();
        if (moving) ++c.moving_updates;
        c.points.push_back({tr.pose(), tr.box(), frame->stamp, tr.fast()});
      }
    }
    // Refine with the optimised states of the object window (Eq. 14 with the smoothed poses).
    for (const WindowObject* o : window.observed_at(k)) {
      auto it = corridors.find(o->id);
      if (it == corridors.end()) continue;
      for (const ObjectState& st : o->states) {
        for (auto p = it->second.points.rbegin(); p != it->second.points.rend(); ++p) {
          if (p->t < st.t) break;
          if (p->t == st.t) {
            p->T_world_obj = st.T_world_obj;
            p->box = Box3::from_pose(st.T_world_obj, p->box.size);
            break;
          }
        }
      }
    }
  }

  LioTrackStep process(const Frame& f) {
    Stopwatch total;
    Stopwatch w;
    timing = {};
    tracked = false;
    have_sweep = false;
    coupled.clear();
    num_objects = 0;
    frame = &f;
    LioTrackStep out;

    // 1. Detections.
    detections.clear();
    if (cfg.detections == DetectionSource::Dataset) {
      detections = f.detections;
    } else if (detector) {
      std::optional<SE3> T_pred;
      if (poses.size() >= 2) T_pred = poses.back() * (poses[poses.size() - 2].inverse() * poses.back());
      if (poses.size() == 1) T_pred = poses.back();
      detections = detector->detect(f.cloud, T_pred).objects;
    }
    out.num_detections = static_cast<int>(detections.size());
    out.detections = detections;
    timing.detection = w.lap();

    // 2-3. Odometry with the hooks, and the solve.
    try {
      out.odometry = odom.process(f);
    } catch (...) {
      // The window hook may have added object blocks and factors before the throw: take them
      // out again, so that a caller who catches and streams on finds a consistent smoother.
      window.read_back(odom_smoother());
      frame = nullptr;
      throw;
    }
    const double hooks = timing.corridor + timing.tracking + timing.joint;
    timing.odometry = std::max(0.0, out.odometry.timing.total - hooks);
    timing.solve = std::max(0.0, out.odometry.timing.optimization - timing.tracking - timing.joint);
    w.restart();
    out.T_world_lidar = out.odometry.T_world_lidar;
    out.num_removed_online = out.odometry.num_filtered_points;
    if (out.odometry.status == OdometryStatus::Skipped) {
      frame = nullptr;
      timing.total = total.elapsed();
      out.timing = timing;
      return out;
    }
    poses.push_back(out.T_world_lidar);

    // 4. Tracking (coupling none: on the final pose), feedback, reports, corridors.
    if (tracking_on() && !tracked) {
      Stopwatch wt;
      track_step = tracker.update(f.stamp, detections, out.T_world_lidar);
      tracked = true;
      timing.tracking += wt.elapsed();
      w.restart();
    }
    if (tracked) {
      window.read_back(odom_smoother());
      std::map<int, const ObjectState*> newest;
      for (const WindowObject* o : window.observed_at(f.index)) newest[o->id] = &o->states.back();
      std::set<int> pedestrians;  // track ids of the pedestrian class group
      for (const Track& tr : tracker.tracks()) {
        if (is_pedestrian(tr.cls)) pedestrians.insert(tr.id);
      }
      if (cfg.joint.velocity_feedback) {
        for (const auto& [id, s] : newest) {
          if (!cfg.joint.velocity_feedback_pedestrians && pedestrians.count(id)) continue;
          tracker.set_track_velocity(id, s->xi);
        }
      }
      const SE3 T_lw = out.T_world_lidar.inverse();
      for (const Object3D& o : track_step.objects) {
        const auto it = newest.find(o.id);
        const bool optimized =
            cfg.joint.report_optimized && (cfg.joint.report_optimized_pedestrians || !is_pedestrian(o.cls));
        Object3D r = (optimized && it != newest.end()) ? with_pose(o, it->second->T_world_obj, it->second->xi) : o;
        out.tracks_world.push_back(r);
        out.tracks_lidar.push_back(to_lidar(r, T_lw));
      }
      record_corridors(track_step, f.index);
      timing.joint += w.lap();
    }
    out.num_objects = num_objects;
    out.num_coupled = static_cast<int>(coupled.size());

    // 5. The labelled world map at the final pose.
    if (have_sweep) {
      const std::size_t begin = map.size();
      map.insert(sweep_copy, removed_copy, out.T_world_lidar, f.stamp, f.index);
      if (cfg.free_space.enabled && mapped_sweeps++ % static_cast<std::size_t>(cfg.free_space.keyframe_step) == 0) {
        views.push_back({out.T_world_lidar, RangeImage(cfg.free_space.image, sweep_copy.points), f.stamp});
      }
      if (ground) ground->add(std::span<const Vec3>(map.cloud().points).subspan(begin));
      if (latency_check_on()) pending.push_back({f.stamp, begin, map.size()});
      check_pending(f.stamp);
      timing.map = w.lap();
    }
    frame = nullptr;
    timing.total = total.elapsed();
    out.timing = timing;
    return out;
  }

  Smoother& odom_smoother() { return odom.smoother(); }

  // The online map's second check runs for the corridors, the free-space check, or both.
  [[nodiscard]] bool latency_check_on() const {
    return cfg.corridor.map_latency > 0.0 && (cfg.corridors_online() || cfg.free_space_online());
  }
  // The map's second online check: the sweeps captured map_latency ago (all of them at the
  // end of the run) against the corridors of the tracks that are dynamic now.
  void check_pending(std::optional<double> now) {
    const auto due = [&] { return !pending.empty() && (!now || *now - pending.front().stamp >= cfg.corridor.map_latency - 1e-9); };
    if (!due()) return;
    // Corridors that reach the sweeps due (their ends extrapolated by max_extrapolation; 1 s
    // of slack for the points' capture times within a sweep).
    const double t_lo = pending.front().stamp - cfg.corridor.max_extrapolation - 1.0;
    const double t_hi = (now ? *now - cfg.corridor.map_latency : pending.back().stamp) + cfg.corridor.max_extrapolation + 1.0;
    // Only the stretch of each corridor in [t_lo, t_hi] (plus one point on either side, so
    // that the segments across the edges stay as they are): the copy, and filter_map's work,
    // do not grow with the age of a long track. The stretch's ends are at least
    // max_extrapolation + 1 s from the points tested, so its extrapolated ends do not reach them.
    // The tracklets are stitched first (stitch_corridors, causal: only what is known now), on
    // their last kStitchHistory s, so that an object seen only now and then counts as moving.
    constexpr double kStitchHistory = 10.0;  // s
    const auto cut = [](const ObjectCorridor& c, double lo_t, double hi_t) {
      const auto by_t = [](const CorridorPoint& p, double t) { return p.t < t; };
      auto lo = std::lower_bound(c.points.begin(), c.points.end(), lo_t, by_t);
      auto hi = std::lower_bound(lo, c.points.end(), hi_t, by_t);
      if (lo != c.points.begin()) --lo;
      if (hi != c.points.end()) ++hi;
      ObjectCorridor part;
      part.id = c.id;
      part.cls = c.cls;
      part.moving_updates = c.moving_updates;
      part.points.assign(lo, hi);
      return part;
    };
    const bool stitch = cfg.corridor.stitch_gate > 0.0;
    const double t_from = stitch ? t_lo - kStitchHistory : t_lo;
    std::vector<ObjectCorridor> parts;
    for (const auto& [id, c] : corridors) {
      if (!cfg.corridors_online()) break;
      if (c.points.empty() || (!stitch && !corridor.dynamic(c.moving_updates))) continue;
      if (c.points.back().t < t_from || c.points.front().t > t_hi) continue;
      parts.push_back(cut(c, t_from, t_hi));
    }
    std::vector<ObjectCorridor> dynamic;
    for (const ObjectCorridor& c : stitch ? stitch_corridors(parts, cfg.corridor) : parts) {
      if (!corridor.dynamic(c.moving_updates) || c.points.empty()) continue;
      if (c.points.back().t < t_lo) continue;
      dynamic.push_back(stitch ? cut(c, t_lo, t_hi) : c);
    }
    while (due()) {
      const MapRange r = pending.front();
      pending.pop_front();
      if (r.end == r.begin) continue;
      const std::size_t n = r.end - r.begin;
      const auto points = std::span<const Vec3>(map.cloud().points).subspan(r.begin, n);
      const auto times = std::span<const double>(map.times()).subspan(r.begin, n);
      if (!dynamic.empty()) map.mark_removed_online(r.begin, map_corridor.filter_map(points, times, dynamic));
      // Then the free-space check of what is left, with the views captured until now.
      if (ground) {
        const auto removed = std::span<const std::uint8_t>(map.removed_online()).subspan(r.begin, n);
        map.mark_removed_online(r.begin, free_space_removal(points, times, views, *ground, cfg.free_space, removed));
      }
    }
  }

  void finish(LioTrackResult& r) {
    check_pending(std::nullopt);
    r.corridors.clear();
    for (const auto& [id, c] : corridors) r.corridors.push_back(c);
    // The map moves into the result (it can hold millions of points; finish runs once).
    map.release(r.map, r.map_times, r.removed_online);
    r.removed_offline.clear();
    if (cfg.corridors_offline()) {
      r.removed_offline = map_corridor.filter_map(r.map.points, r.map_times, stitch_corridors(r.corridors, cfg.corridor));
    }
    r.removed_free_space.clear();
    if (cfg.free_space_offline() && !views.empty()) {
      // The online check's ground grid holds every map point by now (the same heights as one
      // built at once: GroundHeightGrid's test); without it, one is built here.
      r.removed_free_space = ground ? free_space_removal(r.map.points, r.map_times, views, *ground, cfg.free_space, r.removed_offline)
                                    : free_space_removal(r.map.points, r.map_times, views, cfg.free_space, r.removed_offline);
      if (r.removed_offline.empty()) r.removed_offline.assign(r.map.size(), 0);
      for (std::size_t i = 0; i < r.map.size(); ++i) r.removed_offline[i] |= r.removed_free_space[i];
    }
    views.clear();
    views.shrink_to_fit();
    ground.reset();
    std::vector<std::size_t> kept;
    std::vector<std::size_t> removed;
    for (std::size_t i = 0; i < r.map.size(); ++i) {
      const bool gone = r.removed_online[i] || (!r.removed_offline.empty() && r.removed_offline[i]);
      (gone ? removed : kept).push_back(i);
    }
    r.static_map = r.map.select(kept);
    r.removed_points = cfg.keep_removed ? r.map.select(removed) : PointCloud{};
  }
};

LioTrack::LioTrack(const LioTrackConfig& config, const Calibration& calibration, WarningSink warnings) {
  config.validate();
  impl_ = std::make_unique<Impl>(config, calibration, std::move(warnings));
}
LioTrack::~LioTrack() = default;
LioTrack::LioTrack(LioTrack&&) noexcept = default;
LioTrack& LioTrack::operator=(LioTrack&&) noexcept = default;

LioTrackStep LioTrack::process(const Frame& frame) { return impl_->process(frame); }
void LioTrack::finish(LioTrackResult& result) { impl_->finish(result); }
const LioOdometry& LioTrack::odometry() const { return impl_->odom; }
const LabelledMap& LioTrack::map() const { return impl_->map; }
const LioTrackConfig& LioTrack::config() const { return impl_->cfg; }
std::vector<ObjectCorridor> LioTrack::corridors() const {
  std::vector<ObjectCorridor> out;
  for (const auto& [id, c] : impl_->corridors) out.push_back(c);
  return out;
}

LioTrackResult run_lio_track(const Dataset& dataset, const LioTrackConfig& config, const WarningSink& warnings,
                             const ProgressSink& progress) {
  LioTrackConfig cfg = config;
  if (!dataset.info().has_imu) cfg.odometry.mode = OdometryMode::LidarOnly;
  if (cfg.detections == DetectionSource::Dataset && !dataset.info().has_detections) {
    warn(warnings, "run_lio_track: the data set has no 3D detections: objects are not tracked");
    cfg.detections = DetectionSource::None;
  }
  LioTrack lt(cfg, dataset.calibration(), warnings);
  LioTrackResult r;
  const std::size_t n = dataset.size();
  for (std::size_t i = 0; i < n; ++i) {
    LioTrackStep s = lt.process(dataset.frame(i));
    r.status.push_back(s.odometry.status);
    r.tracks_world.push_back(std::move(s.tracks_world));
    r.tracks_lidar.push_back(std::move(s.tracks_lidar));
    r.timing.push_back(s.timing);
    r.num_objects.push_back(s.num_objects);
    r.num_coupled.push_back(s.num_coupled);
    report_progress(progress, i + 1, n);
  }
  r.trajectory = lt.odometry().trajectory();
  lt.finish(r);
  return r;
}

MapCleaningResult map_cleaning(const LioTrackResult& result, CleaningMode mode) {
  if (!result.map.has_label()) throw std::invalid_argument("map_cleaning: the map has no point labels");
  std::vector<bool> kept(result.map.size(), true);
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const bool on = result.removed_online.size() == kept.size() && result.removed_online[i];
    const bool off = result.removed_offline.size() == kept.size() && result.removed_offline[i];
    const bool free = result.removed_free_space.size() == kept.size() && result.removed_free_space[i];
    switch (mode) {
      case CleaningMode::Online: kept[i] = !on; break;
      case CleaningMode::Offline: kept[i] = !off; break;
      case CleaningMode::Both: kept[i] = !(on || off); break;
      case CleaningMode::OfflineCorridors: kept[i] = !(off && !free); break;
    }
  }
  return evaluate_map_cleaning(result.map.label, kept);
}

}  // namespace liotrack
