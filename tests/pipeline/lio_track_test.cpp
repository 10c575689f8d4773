// LIO-Track end to end on a short simulated intersection (the ego waiting in a queue of large
// vehicles that creep off around it, crossing traffic, stop-and-go objects): map-cleaning rates
// against the simulator's point labels and the ego APE of LIO-Track against plain LIO (no
// online filter, coupling none), plus the API's input checks.

#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <utility>

#include "liotrack/core/errors.hpp"
#include "liotrack/eval/trajectory_metrics.hpp"
#include "liotrack/pipeline/lio_track.hpp"
#include "liotrack/sim/scenario_config.hpp"
#include "liotrack/sim/sim_dataset.hpp"
#include "liotrack/sim/simulator.hpp"

namespace liotrack {
namespace {

// 60 frames (6 s) of the intersection preset, the ego waiting 4 s in its queue of large
// vehicles; the full HDL-64E (with a quarter of its columns the boxed-in sweeps have fewer
// than the 30 correspondences registration needs). Rendered once for every test of this file.
const SimDataset& intersection() {
  static const SimDataset data = [] {
    ScenarioConfig sc = scenario_preset(SceneKind::Intersection);
    sc.lidar = lidar_preset("hdl64");
    sc.duration = 6.0;
    sc.ego_stop_duration = 4.0;
    return SimDataset(simulate(sc));
  }();
  return data;
}

struct PipelineRun {
  LioTrackResult result;
  double ape = 0.0;  // m, translation RMSE, SE(3)-aligned
};

// The corridors' own figures: the map's free-space check off.
PipelineRun run_mode(CouplingMode mode, double map_latency = CorridorConfig{}.map_latency, bool online = true,
                     double stitch_gate = CorridorConfig{}.stitch_gate) {
  const SimDataset& data = intersection();
  LioTrackConfig cfg;
  cfg.odometry = odometry_preset("default");
  cfg.free_space.enabled = false;
  cfg.joint.coupling = mode;
  cfg.corridor.map_latency = map_latency;
  cfg.corridor.online = online;
  cfg.corridor.stitch_gate = stitch_gate;
  PipelineRun r;
  r.result = run_lio_track(data, cfg);
  Trajectory gt;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const Frame f = data.frame(i);
    if (f.T_world_lidar_gt) gt.push_back(f.stamp, *f.T_world_lidar_gt);
  }
  ApeConfig ac;
  ac.alignment = Alignment::SE3;
  r.ape = evaluate_ape(gt, r.result.trajectory, ac).translation.rmse;
  return r;
}

TEST(LioTrack, ShortIntersectionCleansTheMapAndTheFilterFreesTheEgo) {
  const PipelineRun plain = run_mode(CouplingMode::None, 0.0, false);  // plain LIO + tracker
  const PipelineRun none = run_mode(CouplingMode::None);
  const PipelineRun full = run_mode(CouplingMode::Full);
  const PipelineRun at_capture = run_mode(CouplingMode::Full, 0.0);
  const LioTrackResult& r = full.result;
  ASSERT_EQ(r.trajectory.size(), intersection().size());
  ASSERT_EQ(r.tracks_world.size(), intersection().size());
  ASSERT_TRUE(r.map.has_label());
  ASSERT_EQ(r.removed_online.size(), r.map.size());
  ASSERT_EQ(r.removed_offline.size(), r.map.size());
  ASSERT_EQ(r.static_map.size() + r.removed_points.size(), r.map.size());
  const MapCleaningResult on = map_cleaning(r, CleaningMode::Online);
  const MapCleaningResult off = map_cleaning(r, CleaningMode::Offline);
  const MapCleaningResult both = map_cleaning(r, CleaningMode::Both);
  const MapCleaningResult cap = map_cleaning(at_capture.result, CleaningMode::Online);
  std::printf("APE plain %.4f none %.4f full %.4f; online PR %.4f RR %.4f (at capture only: PR %.4f RR %.4f); offline PR %.4f "
              "RR %.4f; both PR %.4f RR %.4f\n",
              plain.ape, none.ape, full.ape, on.preservation_rate, on.rejection_rate, cap.preservation_rate, cap.rejection_rate,
              off.preservation_rate, off.rejection_rate, both.preservation_rate, both.rejection_rate);
  int coupled = 0;
  for (const int c : r.num_coupled) coupled += c;
  EXPECT_GT(coupled, 0);  // the rule admitted objects
  // Limits: the measured values (2026-12-15, the queue scene, with the ESKF prior on the oldest
  // object state, registration without any tracked box, tracklet stitching and the map's
  // ground margin 0; offline PR 0.9878, RR 0.9419; online with the 1 s map latency PR 0.9878,
  // RR 0.8768; online at capture only PR 0.9927, RR 0.5970; APE plain 0.0798 m, none 0.0378 m,
  // full 0.0253 m) less a margin of 0.005 on PR, 0.03 on RR. The corridors alone (free space
  // off: see the next test for it). RR is lower online on these 6 s: the two vehicles behind the ego
  // start at 5.5 and 7 s, so their points are dynamic by label but the pipeline sees them move
  // only at the end (the 300-sweep figures are in docs/benchmarks.md).
  EXPECT_GE(off.preservation_rate, 0.982);
  EXPECT_GE(off.rejection_rate, 0.911);
  EXPECT_GE(on.preservation_rate, 0.982);
  EXPECT_GE(on.rejection_rate, 0.846);
  EXPECT_GE(cap.preservation_rate, 0.987);
  EXPECT_GE(cap.rejection_rate, 0.567);
  // Tracklet stitching: the queue vehicles seen only now and then. Without it offline RR was
  // 0.8488 and online 0.8058 (measured, same run otherwise).
  const PipelineRun unstitched = run_mode(CouplingMode::Full, CorridorConfig{}.map_latency, true, 0.0);
  EXPECT_GT(off.rejection_rate, map_cleaning(unstitched.result, CleaningMode::Offline).rejection_rate + 0.05);
  EXPECT_GT(on.rejection_rate, map_cleaning(unstitched.result, CleaningMode::Online).rejection_rate + 0.03);
  // The latency check removes the first k updates of the tracks that turned dynamic; offline
  // also removes stops before a track was known to move and the track starts.
  EXPECT_GT(on.rejection_rate, cap.rejection_rate + 0.12);
  EXPECT_GE(off.rejection_rate, on.rejection_rate);
  // The map latency changes neither the ego nor the tracks.
  EXPECT_EQ(at_capture.ape, full.ape);
  // The vehicles creeping off around the waiting ego drag plain LIO; with their points removed
  // before registration (the online corridor filter) the ego error falls by more than half
  // (measured 53 %; 72 % while registration still used the standing tracked vehicles), and
  // full LIO-Track by 68 %. The tight coupling is not asserted against the filter alone: here
  // it is 12 mm better (0.0253 against 0.0378 m), on the 300-sweep scene its effect depends on
  // the seed (docs/lio_track.md).
  EXPECT_LT(none.ape, 0.5 * plain.ape);
  EXPECT_LT(full.ape, 0.5 * plain.ape);
}

// corridor.registration_all_tracks: registration also leaves out the points in the boxes of
// the standing tracks (the queue, waiting), the map does not. Over the first 10 sweeps
// (measured 2026-12-15): 716705 points left out of registration with the rule, 301392 without
// (crossing traffic, dynamic after k + 1 moving updates); the map, voxelised and flagged at
// capture only, lost 123 and 159 points (the ego poses differ a little between the two runs).
TEST(LioTrack, RegistrationLeavesOutTrackedBoxesTheMapKeepsThem) {
  const auto first_sweeps = [](bool all) {
    LioTrackConfig cfg;
    cfg.odometry = odometry_preset("default");
    cfg.corridor.map_latency = 0.0;  // the map's flags at capture only
    cfg.corridor.registration_all_tracks = all;
    LioTrack lt(cfg, intersection().calibration());
    std::size_t registration_removed = 0;
    for (std::size_t i = 0; i < 10; ++i) registration_removed += lt.process(intersection().frame(i)).num_removed_online;
    std::size_t map_removed = 0;
    for (const std::uint8_t r : lt.map().removed_online()) map_removed += r;
    return std::pair{registration_removed, map_removed};
  };
  const auto [on_reg, on_map] = first_sweeps(true);
  const auto [off_reg, off_map] = first_sweeps(false);
  std::printf("first 10 sweeps: left out of registration %zu (rule on) / %zu (off); removed from the map %zu / %zu\n",
              on_reg, off_reg, on_map, off_map);
  EXPECT_GT(on_reg, 2 * off_reg);
  EXPECT_LE(on_map, off_map + 50);
}

// The free-space check on top of the corridors (the defaults), on 10 s of the intersection
// (the ego waiting; crossing traffic, pedestrians, far objects): what the corridors miss (the
// objects never detected or too rarely to be tracked) goes; the ego is untouched (the check
// works on the map only). The offline corridors' own flags come from the same run
// (CleaningMode::OfflineCorridors).
// 10 s of the intersection preset (the ego's wait shortened to fit, as `liotrack run
// --frames 100` does), HDL-64E. Rendered once.
const SimDataset& intersection_10s() {
  static const SimDataset data = [] {
    ScenarioConfig sc = scenario_preset(SceneKind::Intersection);
    sc.lidar = lidar_preset("hdl64");
    set_duration(sc, 10.0);
    return SimDataset(simulate(sc));
  }();
  return data;
}

TEST(LioTrack, FreeSpaceRemovesWhatTheCorridorsMiss) {
  const SimDataset& data = intersection_10s();
  LioTrackConfig cfg;
  cfg.odometry = odometry_preset("default");
  const LioTrackResult r = run_lio_track(data, cfg);
  ASSERT_EQ(r.removed_free_space.size(), r.map.size());
  std::size_t by_free_space = 0;
  for (std::size_t i = 0; i < r.map.size(); ++i) {
    by_free_space += r.removed_free_space[i];
    if (r.removed_free_space[i]) {
      ASSERT_TRUE(r.removed_offline[i]);  // part of the offline flags
    }
  }
  const MapCleaningResult corridors = map_cleaning(r, CleaningMode::OfflineCorridors);
  const MapCleaningResult off = map_cleaning(r, CleaningMode::Offline);
  const MapCleaningResult on = map_cleaning(r, CleaningMode::Online);
  std::printf("offline corridors only: PR %.4f RR %.4f; with free space: PR %.4f RR %.4f (%zu points); online PR %.4f "
              "RR %.4f\n",
              corridors.preservation_rate, corridors.rejection_rate, off.preservation_rate, off.rejection_rate,
              by_free_space, on.preservation_rate, on.rejection_rate);
  // Limits: the measured values (2026-12-15: offline corridors PR 0.9813 RR 0.9289, with free
  // space PR 0.9799 RR 0.9383; online PR 0.9746 RR 0.9198) less 0.005 on PR, 0.02 on RR; the
  // gain half the measured 0.0094, the PR cost twice the measured 0.0014.
  EXPECT_GT(off.rejection_rate, corridors.rejection_rate + 0.005);
  EXPECT_GT(off.preservation_rate, corridors.preservation_rate - 0.003);
  EXPECT_GE(off.rejection_rate, 0.918);
  EXPECT_GE(off.preservation_rate, 0.975);
  EXPECT_GE(on.rejection_rate, 0.900);
  EXPECT_GE(on.preservation_rate, 0.970);
  // Without the check: the same ego trajectory, no free-space flags.
  LioTrackConfig no_fs = cfg;
  no_fs.free_space.enabled = false;
  const LioTrackResult r0 = run_lio_track(data, no_fs);
  EXPECT_TRUE(r0.removed_free_space.empty());
  ASSERT_EQ(r0.trajectory.size(), r.trajectory.size());
  for (std::size_t i = 0; i < r.trajectory.size(); ++i) {
    EXPECT_TRUE(r0.trajectory[i].T_world_body.translation() == r.trajectory[i].T_world_body.translation()) << i;
  }
  const MapCleaningResult off0 = map_cleaning(r0, CleaningMode::Offline);
  EXPECT_EQ(off0.rejection_rate, corridors.rejection_rate);
}

// Pedestrians are reported with the ESKF's pose (joint.report_optimized_pedestrians off), the
// other classes with the window's optimised pose: against a run that reports every track with
// the ESKF's pose (the rest of the run is the same), the pedestrians agree exactly and the
// vehicles do not. On 6 s of the urban preset (pedestrians on the pavements, cars).
TEST(LioTrack, PedestriansAreReportedWithTheEskfPose) {
  ScenarioConfig sc = scenario_preset(SceneKind::Urban);
  sc.lidar = lidar_preset("hdl64");
  set_duration(sc, 6.0);
  const SimDataset data(simulate(sc));
  LioTrackConfig cfg;
  cfg.odometry = odometry_preset("default");
  cfg.free_space.enabled = false;  // the map does not matter here
  LioTrackConfig eskf = cfg;
  eskf.joint.report_optimized = false;
  const LioTrackResult r = run_lio_track(data, cfg);
  const LioTrackResult e = run_lio_track(data, eskf);
  ASSERT_EQ(r.tracks_world.size(), e.tracks_world.size());
  int pedestrians = 0;
  int vehicles_moved = 0;
  for (std::size_t i = 0; i < r.tracks_world.size(); ++i) {
    ASSERT_EQ(r.tracks_world[i].size(), e.tracks_world[i].size()) << i;
    for (std::size_t j = 0; j < r.tracks_world[i].size(); ++j) {
      const Object3D& a = r.tracks_world[i][j];
      const Object3D& b = e.tracks_world[i][j];
      ASSERT_EQ(a.id, b.id);
      if (a.cls == ObjectClass::Pedestrian) {
        ++pedestrians;
        EXPECT_TRUE(a.box.center == b.box.center) << "frame " << i << " track " << a.id;
      } else if ((a.box.center - b.box.center).norm() > 1e-6) {
        ++vehicles_moved;
      }
    }
  }
  std::printf("%d pedestrian reports, %d vehicle reports with an optimised pose\n", pedestrians, vehicles_moved);
  EXPECT_GT(pedestrians, 0);
  EXPECT_GT(vehicles_moved, 0);
}

TEST(LioTrack, WhichFiltersFlagTheMap) {
  LioTrackConfig c;
  EXPECT_TRUE(c.corridors_online() && c.corridors_offline() && c.free_space_online() && c.free_space_offline());
  c.detections = DetectionSource::None;  // no tracks: no corridors, the free-space check still runs
  EXPECT_FALSE(c.corridors_online() || c.corridors_offline());
  EXPECT_TRUE(c.free_space_online() && c.free_space_offline());
  c = {};
  c.corridor.map_latency = 0.0;  // the free-space check runs online only in the latency check
  EXPECT_TRUE(c.corridors_online());
  EXPECT_FALSE(c.free_space_online());
  c = {};
  c.map.enabled = false;  // no map, nothing to flag
  EXPECT_FALSE(c.corridors_online() || c.corridors_offline() || c.free_space_online() || c.free_space_offline());
}

TEST(LioTrack, RejectsBadConfigAndRunsWithoutDetections) {
  LioTrackConfig cfg;
  cfg.joint.sigma_fast[0] = -1.0;
  EXPECT_THROW(LioTrack(cfg, Calibration{}), ConfigError);
  // Detections none: plain LIO, no tracks, nothing removed before registration; the map loses
  // only what the free-space check removes (nothing with it off).
  for (const bool free_space : {false, true}) {
    LioTrackConfig none;
    none.odometry = odometry_preset("default");
    none.detections = DetectionSource::None;
    none.free_space.enabled = free_space;
    LioTrack lt(none, intersection().calibration());
    for (std::size_t i = 0; i < 12; ++i) {
      const LioTrackStep s = lt.process(intersection().frame(i));
      EXPECT_TRUE(s.tracks_world.empty());
      EXPECT_EQ(s.num_removed_online, 0u);
    }
    LioTrackResult r;
    const std::size_t map_size = lt.map().size();
    ASSERT_GT(map_size, 0u);
    lt.finish(r);
    // The labelled map moved into the result.
    EXPECT_EQ(r.map.size(), map_size);
    EXPECT_EQ(r.map_times.size(), map_size);
    EXPECT_EQ(lt.map().size(), 0u);
    if (!free_space) {
      EXPECT_TRUE(r.removed_points.empty());
      EXPECT_EQ(r.static_map.size(), r.map.size());
      EXPECT_TRUE(r.removed_free_space.empty());
      continue;
    }
    ASSERT_EQ(r.removed_free_space.size(), r.map.size());
    for (std::size_t i = 0; i < r.map.size(); ++i) ASSERT_EQ(r.removed_offline[i], r.removed_free_space[i]);
    std::size_t gone = 0;
    for (std::size_t i = 0; i < r.map.size(); ++i) gone += r.removed_offline[i] || r.removed_online[i];
    EXPECT_EQ(r.removed_points.size(), gone);
  }
}

}  // namespace
}  // namespace liotrack
