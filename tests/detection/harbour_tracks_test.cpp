// Issue 12: on the simulated harbour, the classical detector ("harbour" preset) feeding the
// tracker (LIO-Track preset; tracks start from every boat detection) must not turn pier edges
// and quay walls into tracks. A false track is a reported track whose box, in
// no frame of its life, overlaps (BEV IoU > 0) a labelled boat of frame.objects_gt. Numbers in
// docs/detection.md, "Tracks in the harbour".
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>

#include "liotrack/detection/classical_detector.hpp"
#include "liotrack/detection/detection_eval.hpp"
#include "liotrack/geometry/overlap.hpp"
#include "liotrack/sim/simulator.hpp"
#include "liotrack/tracking/tracker.hpp"

namespace liotrack {
namespace {

void deskew(const Simulator& sim, Frame& frame) {
  const SE3 T_stamp_world = sim.T_world_lidar(frame.stamp).inverse();
  for (std::size_t i = 0; i < frame.cloud.size(); ++i) {
    frame.cloud.points[i] = T_stamp_world * sim.T_world_lidar(frame.stamp + frame.cloud.time[i]) * frame.cloud.points[i];
  }
}

struct TrackRun {
  std::size_t frames = 0;
  std::size_t tracks = 0;         ///< reported track ids
  std::size_t false_tracks = 0;   ///< ... that never overlap a labelled boat
  std::size_t false_track_frames = 0;  ///< reported boxes of false tracks
  std::size_t moving = 0;         ///< moving boat labels within 60 m with points, after the first 2 s ...
  std::size_t moving_tracked = 0; ///< ... overlapped by a reported track
  std::size_t moored = 0;         ///< the same for moored boats (at most 0.3 m/s) ...
  std::size_t moored_tracked = 0; ///< ... overlapped by a reported track
  std::size_t moving_ids = 0;     ///< moving boats (label ids) seen in range ...
  std::size_t moving_ids_tracked = 0;  ///< ... overlapped by a reported track at least once
};

TrackRun run_harbour(double duration, const ClassicalDetectorConfig& dc, double high_score) {
  ScenarioConfig sc = scenario_preset(SceneKind::Harbour);
  sc.duration = duration;
  sc.threads = 2;
  const Simulator sim(sc);
  ClassicalDetector detector(dc);
  TrackerConfig tc = TrackerConfig::preset(TrackerMethod::LioTrack);
  tc.high_score = high_score;
  Tracker tracker(tc);
  std::map<int, bool> overlaps;  // track id -> overlapped a boat label once
  std::map<int, std::size_t> reports;
  std::set<int> moving_seen, moving_hit;
  TrackRun out;
  for (std::size_t f = 0; f < sim.num_frames(); ++f) {
    Frame frame = sim.frame(f);
    deskew(sim, frame);
    const SE3 T_world_lidar = sim.T_world_lidar(frame.stamp);
    const DetectionResult r = detector.detect(frame.cloud, T_world_lidar);
    const TrackerStep step = tracker.update(frame.stamp, r.objects, T_world_lidar);
    const std::vector<std::size_t> inside = points_in_boxes(frame.cloud.points, frame.objects_gt);
    std::vector<bool> label_hit(frame.objects_gt.size(), false);
    for (const Object3D& t : step.objects_lidar) {
      bool hit = false;
      for (std::size_t k = 0; k < frame.objects_gt.size(); ++k) {
        if (frame.objects_gt[k].cls == ObjectClass::Boat && iou_bev(t.box, frame.objects_gt[k].box) > 0.0) {
          hit = true;
          label_hit[k] = true;
        }
      }
      overlaps[t.id] = overlaps[t.id] || hit;
      ++reports[t.id];
    }
    for (std::size_t k = 0; k < frame.objects_gt.size(); ++k) {
      const Object3D& o = frame.objects_gt[k];
      if (o.cls != ObjectClass::Boat || inside[k] < 1 || o.box.center.head<2>().norm() > 60.0 ||
          frame.stamp - sim.stamp(0) < 2.0) {
        continue;
      }
      if (o.velocity.norm() <= 0.3) {
        ++out.moored;
        out.moored_tracked += label_hit[k];
        continue;
      }
      ++out.moving;
      out.moving_tracked += label_hit[k];
      moving_seen.insert(o.id);
      if (label_hit[k]) moving_hit.insert(o.id);
    }
    ++out.frames;
  }
  out.tracks = overlaps.size();
  for (const auto& [id, hit] : overlaps) {
    if (!hit) {
      ++out.false_tracks;
      out.false_track_frames += reports[id];
    }
  }
  out.moving_ids = moving_seen.size();
  out.moving_ids_tracked = moving_hit.size();
  return out;
}

double seconds(double fallback) {
  const char* s = std::getenv("LIOTRACK_DETECTION_SIM_SECONDS");
  return s && std::atof(s) > 0.0 ? std::atof(s) : fallback;
}

void print(const char* name, const TrackRun& r) {
  std::printf("[ harbour tracks, %s ] %zu frames, %zu tracks, %zu false (%zu reports); moving boats: %zu / %zu "
              "label-frames tracked, %zu / %zu boats; moored: %zu / %zu label-frames\n",
              name, r.frames, r.tracks, r.false_tracks, r.false_track_frames, r.moving_tracked, r.moving,
              r.moving_ids_tracked, r.moving_ids, r.moored_tracked, r.moored);
}

// Tracks start from every boat detection (high_score 0: the worst case for false tracks; the
// CLI's 0.3 starts almost no boat track, docs/detection.md). The harbour preset's wall-piece
// test takes clusters up to 2 m wide (continuation_max_width); with the former 1 m the same
// run gives 12 false tracks, 321 / 588 moving and 600 / 1182 moored label-frames tracked.
TEST(DetectionHarbourTracks, PierEdgesBecomeFewerTracks) {
  const double duration = seconds(30.0);
  const TrackRun r = run_harbour(duration, classical_detector_preset("harbour"), 0.0);
  print("preset", r);
  ClassicalDetectorConfig narrow = classical_detector_preset("harbour");
  narrow.continuation_max_width = 1.0;
  const TrackRun before = run_harbour(duration, narrow, 0.0);
  print("continuation_max_width 1 m", before);
  EXPECT_GT(r.moving, 500u);
  EXPECT_EQ(r.moving_ids, 5u);
  // Measured at 30 s: 7 false tracks (31 reports) against 12 (42) with 1 m.
  EXPECT_LE(r.false_tracks, 7u);
  EXPECT_LT(r.false_tracks, before.false_tracks);
  // Every moving boat is still tracked; measured 316 / 588 label-frames against 321 / 588.
  EXPECT_EQ(r.moving_ids_tracked, r.moving_ids);
  EXPECT_GE(static_cast<double>(r.moving_tracked), 0.97 * static_cast<double>(before.moving_tracked));
  RecordProperty("false_tracks", std::to_string(r.false_tracks));
  RecordProperty("moving_tracked", std::to_string(r.moving_tracked));
}

}  // namespace
}  // namespace liotrack
