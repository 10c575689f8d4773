#include "track_eval.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "liotrack/core/stopwatch.hpp"
#include "liotrack/io/box_projection.hpp"
#include "liotrack/tracking/tracker.hpp"

namespace liotrack::cli {

MotConfig TrackEvalConfig::mot_for(InputKind kind) const {
  switch (preset) {
    case MotPreset::Auto: return kind == InputKind::Simulator ? MotConfig::simulator() : MotConfig::kitti_2d();
    case MotPreset::Kitti2d: return MotConfig::kitti_2d();
    case MotPreset::Kitti3d: return MotConfig::kitti_3d();
    case MotPreset::Simulator: return MotConfig::simulator();
    case MotPreset::Custom: return custom;
  }
  return custom;
}

TrackRun run_tracker(const TrackInput& input, const TrackerConfig& config, const WarningSink& warnings) {
  const std::size_t n = input.frames();
  if (input.detections.size() != n || (input.has_poses() && input.T_world_lidar.size() != n)) {
    throw std::invalid_argument("run_tracker: " + input.name + ": detections, stamps and poses differ in length");
  }
  TrackRun run;
  run.tracks_lidar.resize(n);
  run.tracks_world.resize(n);
  run.detections_world.resize(n);
  Tracker tracker(config, warnings);
  for (std::size_t i = 0; i < n; ++i) {
    const std::optional<SE3> pose = input.has_poses() ? input.T_world_lidar[i] : std::nullopt;
    Stopwatch clock;
    TrackerStep step = tracker.update(input.stamps[i], input.detections[i], pose);
    run.frame_seconds.push_back(clock.elapsed());
    run.seconds += run.frame_seconds.back();
    run.world_frame = step.world_frame;
    run.skipped_detections += step.num_skipped_detections;
    for (Object3D& o : step.objects_lidar) {
      o.frame = static_cast<int>(i);
      if (input.camera) o.image_box = project_box(o.box, *input.camera);
    }
    for (Object3D& o : step.objects) o.frame = static_cast<int>(i);
    run.tracks_lidar[i] = std::move(step.objects_lidar);
    run.tracks_world[i] = std::move(step.objects);
    if (!step.world_frame) {
      run.detections_world[i] = input.detections[i];
    } else if (pose) {
      for (Object3D d : input.detections[i]) {
        d.box = d.box.transformed(*pose);
        run.detections_world[i].push_back(d);
      }
    }
  }
  return run;
}

std::size_t apply_score_filter(TrackRun& run, const ScoreFilterConfig& config) {
  struct Sum {
    double score = 0.0;
    int n = 0;
    ObjectClass cls = ObjectClass::Unknown;
  };
  std::map<int, Sum> sums;
  for (const auto& frame : run.tracks_world) {
    for (const Object3D& o : frame) {
      Sum& s = sums[o.id];
      s.score += o.score;
      ++s.n;
      s.cls = o.cls;
    }
  }
  const auto threshold = [&](ObjectClass c) {
    switch (c) {
      case ObjectClass::Car: case ObjectClass::Van: case ObjectClass::Truck: case ObjectClass::Tram: return config.car;
      case ObjectClass::Pedestrian: case ObjectClass::PersonSitting: case ObjectClass::Person: return config.pedestrian;
      case ObjectClass::Cyclist: return config.cyclist;
      default: return -std::numeric_limits<double>::infinity();
    }
  };
  std::set<int> removed;
  for (const auto& [id, s] : sums) {
    if (s.score / s.n < threshold(s.cls)) removed.insert(id);
  }
  const auto drop = [&](std::vector<std::vector<Object3D>>& frames) {
    for (auto& f : frames) std::erase_if(f, [&](const Object3D& o) { return removed.count(o.id) > 0; });
  };
  drop(run.tracks_world);
  drop(run.tracks_lidar);
  return removed.size();
}

MotSequence mot_sequence(const TrackInput& input, const TrackRun& run, const MotConfig& config,
                         int sim_max_occlusion) {
  const bool image = config.similarity == MotSimilarity::Iou2d || config.kitti.enabled;
  MotSequence seq(input.frames());
  for (std::size_t f = 0; f < seq.size(); ++f) {
    if (f < input.gt.size()) {
      for (const Object3D& g : input.gt[f]) {
        if (input.kind == InputKind::Simulator && g.occlusion > sim_max_occlusion) continue;
        seq[f].gt.push_back(g);
      }
    }
    for (const Object3D& o : run.tracks_lidar[f]) {
      if (image && !o.image_box) continue;
      seq[f].tracks.push_back(o);
    }
  }
  return seq;
}

SequenceMetrics evaluate_run(const TrackInput& input, const TrackRun& run, const TrackEvalConfig& config,
                             const WarningSink& warnings) {
  SequenceMetrics m;
  if (input.has_gt()) {
    const MotConfig mot = config.mot_for(input.kind);
    const MotSequence seq = mot_sequence(input, run, mot, config.sim_max_occlusion);
    m.mot = evaluate_mot(std::span<const MotSequence>(&seq, 1), mot, warnings);
  }
  m.reference_free = evaluate_reference_free(run.tracks_world, run.detections_world, config.reference_free);
  return m;
}

ReferenceFreeResult combine(std::span<const ReferenceFreeResult> parts) {
  ReferenceFreeResult r;
  double size_sum = 0.0;
  for (const ReferenceFreeResult& p : parts) {
    r.tracks += p.tracks;
    r.track_frames += p.track_frames;
    r.detections += p.detections;
    r.matched_detections += p.matched_detections;
    r.resumptions += p.resumptions;
    r.triplets += p.triplets;
    r.jumps += p.jumps;
    r.size_pairs += p.size_pairs;
    if (p.size_pairs > 0) size_sum += p.size_instability * static_cast<double>(p.size_pairs);
  }
  const auto ratio = [](std::size_t a, std::size_t b) {
    return b > 0 ? static_cast<double>(a) / static_cast<double>(b) : ReferenceFreeResult::kNaN;
  };
  r.average_track_length = ratio(r.track_frames, r.tracks);
  r.match_ratio = ratio(r.matched_detections, r.detections);
  r.fragmentation_rate = ratio(r.resumptions, r.tracks);
  r.jump_rate = ratio(r.jumps, r.triplets);
  r.size_instability = r.size_pairs > 0 ? size_sum / static_cast<double>(r.size_pairs) : ReferenceFreeResult::kNaN;
  return r;
}

std::vector<ClassSummary> summarize(const MotResult& r) {
  std::vector<ClassSummary> out;
  for (const ClassMotResult& c : r.classes) {
    ClassSummary s;
    s.cls = std::string(to_string(c.cls));
    s.hota = c.trackeval.hota.hota;
    s.mota = c.clear.mota;
    s.id_switches = c.clear.id_switches;
    s.fragmentations = c.clear.fragmentations;
    s.gt_objects = c.clear.gt_objects;
    s.idf1 = c.trackeval.identity.idf1;
    s.samota = c.amota ? c.amota->samota : std::nan("");
    out.push_back(s);
  }
  return out;
}

}  // namespace liotrack::cli
