// The fusion on the simulator's harbour preset (config/sim/harbour.yaml: VLP-16 at 2 m, the
// Basler 1032 x 778 camera with a 2.8 mm lens, boats crossing 15-50 m ahead) through the
// Dataset interface, scored by evaluate_obstacles against the simulator's boxes: the floors of
// the harbour issue with ground-truth poses (docs/fusion.md gives the telemetry numbers).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "liotrack/eval/error_stats.hpp"
#include "liotrack/fusion/fusion_evaluation.hpp"
#include "liotrack/sim/sim_dataset.hpp"
#include "liotrack/sim/simulator.hpp"

namespace liotrack {
namespace {

// The 60 s harbour of seed 1 (the preset's), simulated once for the tests of this file.
const SimDataset& harbour_seed1() {
  static const SimDataset data = [] {
    ScenarioConfig sc = scenario_preset(SceneKind::Harbour);
    sc.duration = 60.0;
    sc.threads = 2;
    return SimDataset(simulate(sc));
  }();
  return data;
}

TEST(SimHarbour, GroundTruthPosesMeetTheHarbourFloors) {
  const SimDataset& data = harbour_seed1();
  FusionRunConfig cfg = FusionRunConfig::harbour();
  cfg.poses = PoseSource::GroundTruth;
  std::size_t observed = 0;
  const EvaluatedFusion run = track_and_evaluate(data, cfg, harbour_evaluation(), {}, nullptr,
                                                 [&](const Frame&, const ObstacleFrame&, const ObstacleTracker*) {
                                                   ++observed;
                                                 });
  const FusionResult& r = run.result;
  ASSERT_EQ(r.frames.size(), data.size());
  EXPECT_EQ(observed, data.size());
  EXPECT_EQ(run.labels.size(), data.size());
  EXPECT_EQ(r.skipped_frames, 0u);
  const ObstacleEvaluation& e = run.evaluation;
  // The moving row is the moving samples of the matches.
  std::size_t moving_matches = 0;
  for (const ObstacleMatch& m : e.matches) moving_matches += m.moving ? 1 : 0;
  EXPECT_EQ(e.moving.matched, moving_matches);

  // No static structure (quay, piers, moored boats, buoys) reported as a moving obstacle.
  EXPECT_EQ(e.false_moving_reports, 0u);  // measured 0

  // Moving boats within 50 m: enough samples, centre and heading within the floors.
  std::vector<double> centre, heading;
  for (const ObstacleMatch& m : e.matches) {
    if (!m.moving) continue;
    centre.push_back(m.centre_error);
    heading.push_back(m.heading_error * 180.0 / std::numbers::pi);
  }
  EXPECT_GE(centre.size(), 400u);                 // measured 532
  EXPECT_LE(compute_error_stats(centre).median, 0.5);                 // measured 0.285 m
  EXPECT_LE(compute_error_stats(heading).median, 10.0);               // measured 0.21 deg
  EXPECT_LE(e.all.centre_median, 0.5);            // all boats: measured 0.315 m over 689 samples
  EXPECT_LE(e.all.heading_median * 180.0 / std::numbers::pi, 10.0);

  // Every moving boat that comes within 35 m is tracked over most of its scored life with one
  // id (the seed's 0 id switches); the one moving boat never nearer than 38 m is seen too
  // little by the camera's detector to be scored here.
  std::size_t near_movers = 0;
  for (const LabelledObjectSummary& o : e.objects) {
    if (!o.moving || o.min_range > 35.0) continue;
    ++near_movers;
    EXPECT_EQ(o.obstacle_ids.size(), 1u) << "boat " << o.id;
    EXPECT_EQ(o.id_switches, 0u) << "boat " << o.id;
    EXPECT_GE(static_cast<double>(o.matched), 0.6 * static_cast<double>(o.frames)) << "boat " << o.id;
  }
  EXPECT_GE(near_movers, 5u);  // measured 5 (ids 39, 40, 42, 43, 44)
}

// What a user gets: the default configuration (telemetry poses: GNSS -> UTM -> NED with the
// position filter fusing the fix velocities and the complementary attitude filter). Seed 1
// meets every floor; seeds 2 and 3 are in docs/benchmarks.md (bench/harbour_fusion.sh).
TEST(SimHarbour, TelemetryPosesMeetTheHarbourFloorsOnSeed1) {
  const SimDataset& data = harbour_seed1();
  const FusionRunConfig cfg = FusionRunConfig::harbour();
  ASSERT_EQ(cfg.poses, PoseSource::Telemetry);
  const EvaluatedFusion run = track_and_evaluate(data, cfg, harbour_evaluation());
  EXPECT_EQ(run.result.skipped_frames, 0u);
  const ObstacleEvaluation& e = run.evaluation;
  EXPECT_GE(e.all.matched, 600u);                                       // measured 697 of 1044
  EXPECT_LE(e.all.centre_median, 0.5);                                  // measured 0.345 m (0.819 before)
  EXPECT_LE(e.moving.centre_median, 0.5);                               // measured 0.315 m
  EXPECT_LE(e.all.heading_median * 180.0 / std::numbers::pi, 10.0);     // measured 0.33 deg
  EXPECT_EQ(e.moving.id_switches, 0u);                                  // measured 0 (3 before)
  EXPECT_EQ(e.false_moving_reports, 0u);                                // measured 0
  for (const LabelledObjectSummary& o : e.objects) {
    if (o.moving && o.matched > 0) {
      EXPECT_EQ(o.obstacle_ids.size(), 1u) << "boat " << o.id;
    }
  }
}

}  // namespace
}  // namespace liotrack
