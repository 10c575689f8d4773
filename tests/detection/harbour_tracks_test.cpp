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
#include <string>
#include <tuple>
#include <vector>

#include "liotrack/detection/classical_detector.hpp"
#include "liotrack/detection/detection_eval.hpp"
#include "liotrack/geometry/overlap.hpp"
#include "liotrack/sim/simulator.hpp"
#include "liotrack/tracking/tracker.hpp"

namespace liotrack {
namespace {

void harbour_deskew(const Simulator& sim, Frame& frame) {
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
  std::size_t moving_id_switches = 0;  ///< changes of the track id that overlaps a moving boat best
};

bool dump_false_tracks() {
  const char* s = std::getenv("LIOTRACK_HARBOUR_DUMP");
  return s && s[0] == '1';
}

// What a reported box sits on: the semantic classes of the sweep points inside it (grown by
// 0.3 m), as "Structure:40 ParkedVehicle:3".
std::string semantics_in(const Frame& frame, const Box3& box) {
  Box3 grown = box;
  grown.size += Vec3::Constant(0.6);
  std::map<int, int> count;
  for (std::size_t i = 0; i < frame.cloud.size(); ++i) {
    if (frame.cloud.has_semantic() && grown.contains(frame.cloud.points[i])) ++count[static_cast<int>(frame.cloud.semantic[i])];
  }
  static const char* names[] = {"Unknown", "Ground", "Building", "Vegetation", "Pole", "Parked", "Vehicle",
                                "Pedestrian", "Cyclist", "Water", "Boat", "Structure"};
  std::string out;
  for (const auto& [k, n] : count) out += std::string(k < 12 ? names[k] : "?") + ":" + std::to_string(n) + " ";
  return out;
}

// The LIO-Track preset with tracks started from every boat detection (high_score 0): the
// tracker the detector rules below were measured with.
TrackerConfig plain_tracker() {
  TrackerConfig tc = TrackerConfig::preset(TrackerMethod::LioTrack);
  tc.high_score = 0.0;
  return tc;
}

TrackRun run_harbour(double duration, const ClassicalDetectorConfig& dc, const TrackerConfig& tc, std::size_t seed = 1) {
  ScenarioConfig sc = scenario_preset(SceneKind::Harbour);
  sc.duration = duration;
  sc.seed = seed;
  sc.threads = 2;
  const Simulator sim(sc);
  ClassicalDetector detector(dc);
  Tracker tracker(tc);
  std::map<int, bool> overlaps;  // track id -> overlapped a boat label once
  std::map<int, std::size_t> reports;
  std::set<int> moving_seen, moving_hit;
  std::map<int, int> moving_last_track;  // boat label id -> track id overlapping it best last time
  std::map<int, std::vector<std::string>> lines;  // track id -> one line per report (dump)
  std::map<int, std::tuple<std::size_t, std::size_t, std::size_t, double>> per_boat;  // dump: frames, tracked, first, range
  const bool dump = dump_false_tracks();
  TrackRun out;
  for (std::size_t f = 0; f < sim.num_frames(); ++f) {
    Frame frame = sim.frame(f);
    harbour_deskew(sim, frame);
    const SE3 T_world_lidar = sim.T_world_lidar(frame.stamp);
    const DetectionResult r = detector.detect(frame.cloud, T_world_lidar);
    const TrackerStep step = tracker.update(frame.stamp, r.objects, T_world_lidar);
    if (dump) {
      // Every update of every track, reported or not (the motion test's input).
      for (const Track& tr : tracker.tracks()) {
        if (tr.t_update != frame.stamp) continue;
        const Vec3 p = tr.pose().translation();
        const Vec3 v = tr.velocity(tc.frame_period);
        char buf[200];
        std::snprintf(buf, sizeof(buf), "  f%zu update: filtered (%.2f, %.2f) from birth %.2f m, speed %.2f m/s, streak %d%s",
                      f, p.x(), p.y(), (p - tr.p_birth).head<2>().norm(), v.head<2>().norm(), tr.motion_streak,
                      tr.motion_confirmed ? " confirmed" : "");
        lines[tr.id].push_back(buf);
      }
    }
    const std::vector<std::size_t> inside = points_in_boxes(frame.cloud.points, frame.objects_gt);
    std::vector<bool> label_hit(frame.objects_gt.size(), false);
    std::vector<int> best_track(frame.objects_gt.size(), -1);
    std::vector<double> best_iou(frame.objects_gt.size(), 0.0);
    for (const Object3D& t : step.objects_lidar) {
      bool hit = false;
      for (std::size_t k = 0; k < frame.objects_gt.size(); ++k) {
        const double iou = frame.objects_gt[k].cls == ObjectClass::Boat ? iou_bev(t.box, frame.objects_gt[k].box) : 0.0;
        if (iou > 0.0) {
          hit = true;
          label_hit[k] = true;
          if (iou > best_iou[k]) {
            best_iou[k] = iou;
            best_track[k] = t.id;
          }
        }
      }
      overlaps[t.id] = overlaps[t.id] || hit;
      ++reports[t.id];
      if (dump) {
        double det_score = -1.0;
        for (std::size_t d = 0; d < step.detection_track_ids.size(); ++d) {
          if (step.detection_track_ids[d] == t.id) det_score = r.objects[d].score;
        }
        const Vec3 c_world = T_world_lidar * t.box.center;
        char buf[256];
        std::snprintf(buf, sizeof(buf), "  f%zu world (%.1f, %.1f, %.1f) lxwxh %.1fx%.1fx%.1f yaw %.2f track_score %.2f det_score %.2f on ",
                      f, c_world.x(), c_world.y(), c_world.z(), t.box.size.x(), t.box.size.y(), t.box.size.z(), t.box.yaw,
                      t.score, det_score);
        lines[t.id].push_back(buf + semantics_in(frame, t.box));
      }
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
      if (dump) {
        auto& [seen, hit, first, dist] = per_boat[o.id];
        if (seen++ == 0) first = f;
        hit += label_hit[k];
        dist = o.box.center.head<2>().norm();
      }
      if (label_hit[k]) moving_hit.insert(o.id);
      if (best_track[k] >= 0) {
        const auto last = moving_last_track.find(o.id);
        if (last != moving_last_track.end() && last->second != best_track[k]) ++out.moving_id_switches;
        moving_last_track[o.id] = best_track[k];
      }
    }
    ++out.frames;
  }
  out.tracks = overlaps.size();
  for (const auto& [id, hit] : overlaps) {
    if (!hit) {
      ++out.false_tracks;
      out.false_track_frames += reports[id];
      if (dump) {
        std::printf("false track %d (seed %zu, %zu reports):\n", id, seed, reports[id]);
        for (const std::string& l : lines[id]) std::printf("%s\n", l.c_str());
      }
    }
  }
  for (const auto& [id, b] : per_boat) {
    std::printf("moving boat %d (seed %zu): %zu / %zu label-frames tracked, first f%zu, last range %.1f m\n", id, seed,
                std::get<1>(b), std::get<0>(b), std::get<2>(b), std::get<3>(b));
  }
  out.moving_ids = moving_seen.size();
  out.moving_ids_tracked = moving_hit.size();
  return out;
}

double harbour_seconds(double fallback) {
  const char* s = std::getenv("LIOTRACK_DETECTION_SIM_SECONDS");
  return s && std::atof(s) > 0.0 ? std::atof(s) : fallback;
}

void print(const char* name, const TrackRun& r) {
  std::printf("[ harbour tracks, %s ] %zu frames, %zu tracks, %zu false (%zu reports); moving boats: %zu / %zu "
              "label-frames tracked, %zu / %zu boats, %zu id switches; moored: %zu / %zu label-frames\n",
              name, r.frames, r.tracks, r.false_tracks, r.false_track_frames, r.moving_tracked, r.moving,
              r.moving_ids_tracked, r.moving_ids, r.moving_id_switches, r.moored_tracked, r.moored);
}

// Tracks start from every boat detection (high_score 0: the worst case for false tracks; the
// CLI's 0.3 starts almost no boat track, docs/detection.md). The harbour preset's wall-piece
// test takes clusters up to 2 m wide (continuation_max_width); with the former 1 m the same
// run gives 12 false tracks, 321 / 588 moving and 600 / 1182 moored label-frames tracked.
TEST(DetectionHarbourTracks, PierEdgesBecomeFewerTracks) {
  const double duration = harbour_seconds(30.0);
  const TrackRun r = run_harbour(duration, classical_detector_preset("harbour"), plain_tracker());
  print("preset", r);
  ClassicalDetectorConfig narrow = classical_detector_preset("harbour");
  narrow.continuation_max_width = 1.0;
  const TrackRun before = run_harbour(duration, narrow, plain_tracker());
  print("continuation_max_width 1 m", before);
  EXPECT_GT(r.moving, 500u);
  EXPECT_EQ(r.moving_ids, 5u);
  // Measured at 30 s: 7 false tracks (31 reports) against 12 (42) with 1 m. With
  // max_static_fraction 0.8 (off in the preset): 6 (17) against 8 (19).
  EXPECT_LE(r.false_tracks, 7u);
  EXPECT_LT(r.false_tracks, before.false_tracks);
  // Every moving boat is still tracked; measured 316 / 588 label-frames against 321 / 588.
  EXPECT_EQ(r.moving_ids_tracked, r.moving_ids);
  EXPECT_GE(static_cast<double>(r.moving_tracked), 0.97 * static_cast<double>(before.moving_tracked));
  RecordProperty("false_tracks", std::to_string(r.false_tracks));
  RecordProperty("moving_tracked", std::to_string(r.moving_tracked));
}

// The harbour tracker (TrackerConfig::harbour: Boat tracks reported only once seen moving) on
// the same 300 frames: no pier edge, quay wall or moored boat becomes a track.
TEST(DetectionHarbourTracks, HarbourTrackerReportsNoStructure) {
  const TrackRun r = run_harbour(harbour_seconds(30.0), classical_detector_preset("harbour"),
                                 TrackerConfig::harbour(TrackerMethod::LioTrack));
  print("harbour tracker", r);
  EXPECT_GT(r.moving, 500u);
  EXPECT_EQ(r.moving_ids, 5u);
  EXPECT_EQ(r.false_tracks, 0u);
  EXPECT_EQ(r.moving_ids_tracked, r.moving_ids);
  // Measured 215 / 588 moving boat-frames (316 with plain_tracker(): the confirmation delay).
  EXPECT_GE(r.moving_tracked, 215u);
  RecordProperty("false_tracks", std::to_string(r.false_tracks));
  RecordProperty("moving_tracked", std::to_string(r.moving_tracked));
}

// Seeds 1-3 (LIOTRACK_HARBOUR_SEEDS=1 to run; LIOTRACK_DETECTION_SIM_SECONDS sets the length,
// LIOTRACK_HARBOUR_HIGH_SCORE the tracker's birth threshold, default 0; LIOTRACK_HARBOUR_STATIC
// the detector's max_static_fraction, default the preset's 1 = off; LIOTRACK_HARBOUR_MOTION
// "updates,displacement,speed[,window,consistency]" the Boat motion confirmation, default 0 = off, "harbour" for
// TrackerConfig::harbour): prints the numbers of docs/detection.md's seed tables;
// LIOTRACK_HARBOUR_DUMP=1 also prints every false track.
TEST(DetectionHarbourTracks, SeedsTable) {
  const char* on = std::getenv("LIOTRACK_HARBOUR_SEEDS");
  if (!on || on[0] != '1') GTEST_SKIP() << "set LIOTRACK_HARBOUR_SEEDS=1";
  TrackerConfig tc = plain_tracker();
  if (const char* m = std::getenv("LIOTRACK_HARBOUR_MOTION")) {
    if (std::string(m) == "harbour") {
      tc = TrackerConfig::harbour(TrackerMethod::LioTrack);
    } else {
      ASSERT_GE(std::sscanf(m, "%d,%lf,%lf,%d,%lf", &tc.other.motion_updates, &tc.other.motion_displacement,
                            &tc.other.motion_speed, &tc.other.motion_window, &tc.other.motion_consistency),
                3)
          << "LIOTRACK_HARBOUR_MOTION=updates,displacement,speed[,window,consistency]";
    }
  }
  if (const char* hs = std::getenv("LIOTRACK_HARBOUR_HIGH_SCORE")) tc.high_score = std::atof(hs);
  for (const std::size_t seed : {1u, 2u, 3u}) {
    ClassicalDetectorConfig dc = classical_detector_preset("harbour");
    if (const char* e = std::getenv("LIOTRACK_HARBOUR_STATIC")) dc.max_static_fraction = std::atof(e);  // e.g. 0.8
    const TrackRun r = run_harbour(harbour_seconds(60.0), dc, tc, seed);
    const std::string name = "seed " + std::to_string(seed);
    print(name.c_str(), r);
  }
}

}  // namespace
}  // namespace liotrack
