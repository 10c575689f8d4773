// `liotrack run` end to end: the files it writes and the numbers in metrics.json against the
// ground truth of a simulated scene and of KITTI 0000.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_testing.hpp"
#include "liotrack/io/pcd.hpp"
#include "liotrack/io/trajectory_io.hpp"
#include "testing/testing.hpp"

namespace liotrack::cli {
namespace {

namespace fs = std::filesystem;

nlohmann::json read_json(const fs::path& p) { return nlohmann::json::parse(slurp(p)); }

TEST(RunCommand, SimulatedUrbanWritesEveryOutputAndTracksTheGroundTruth) {
  const fs::path dir = liotrack::testing::temp_dir();
  const fs::path out = dir / "run";
  const ExeResult r = run_exe("run --sim-scene urban --frames 40 --out " + out.string() + " -q", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"trajectory.tum", "trajectory_kitti.txt", "times.txt", "timing.csv", "map.pcd", "metrics.json",
                        "tracks/urban.csv", "tracks/index_map.png", "report/index.html", "report/summary.json"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  const Trajectory est = read_tum(out / "trajectory.tum");
  EXPECT_EQ(est.size(), 40u);
  const auto m = read_json(out / "metrics.json");
  // The reference it was scored against, in the estimate's frame: `eval traj` on the two files
  // gives metrics.json's APE (the TUM files round-trip doubles exactly).
  ASSERT_TRUE(fs::exists(out / "ground_truth.tum"));
  EXPECT_EQ(read_tum(out / "ground_truth.tum").size(), 40u);
  const fs::path json = dir / "eval.json";
  const ExeResult e = run_exe("eval traj --gt " + (out / "ground_truth.tum").string() + " --est " +
                                  (out / "trajectory.tum").string() + " --set ape.alignment=se3 --json " +
                                  json.string() + " -q",
                              dir);
  ASSERT_EQ(e.code, 0) << e.err;
  EXPECT_NEAR(read_json(json)["ape.translation_m.rmse"].get<double>(), m["ape.translation_m.rmse"].get<double>(), 1e-9);
  EXPECT_NEAR(read_json(json)["rpe.translation_m.rmse"].get<double>(), m["rpe.translation_m.rmse"].get<double>(), 1e-9);
  EXPECT_EQ(m["frames"].get<double>(), 40.0);
  // 4 s of simulated urban driving: measured APE 0.009 m, RPE 0.009 m/frame; the bounds are
  // ~5x that, so that the test catches a broken pipeline, not noise.
  EXPECT_LT(m["ape.translation_m.rmse"].get<double>(), 0.05);
  EXPECT_LT(m["rpe.translation_m.rmse"].get<double>(), 0.04);
  EXPECT_GT(m["path_length_m"].get<double>(), 20.0);
  EXPECT_GT(read_pcd(out / "map.pcd").size(), 1000u);
  // A summary line per class with labelled objects in these frames (pedestrians here).
  EXPECT_NE(r.out.find("  tracking "), std::string::npos) << r.out;
}

// The queue of the intersection is mostly trucks, vans and buses, which the simulated detector
// reports as cars. `run` must score them as cars (as `track` does): before that fix they were
// 961 false positives and Car MOTA -0.22 on 300 sweeps. Measured on 40 sweeps: 298 ground-truth
// Car objects, 215 TP, 0 FP, MOTA 0.72.
TEST(RunCommand, SimulatedTrucksAndVansAreScoredAsTheDetectorsCars) {
  const fs::path dir = liotrack::testing::temp_dir();
  const fs::path out = dir / "run";
  const ExeResult r = run_exe("run --sim-scene intersection --frames 40 --no-report --out " + out.string() + " -q", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto m = read_json(out / "metrics.json");
  const double tp = m["mot.car.clear.tp"].get<double>();
  EXPECT_GT(m["mot.car.clear.gt_objects"].get<double>(), 250.0);  // 7-8 vehicles of the queue in view
  EXPECT_GT(tp, 150.0);
  EXPECT_LE(m["mot.car.clear.fp"].get<double>(), 0.02 * tp);
  EXPECT_GT(m["mot.car.clear.mota"].get<double>(), 0.6);
}

// The harbour (odometry on water drifts by metres): the free-space check is off there, so the
// metrics have no corridors-only offline figures; on urban it is on.
TEST(RunCommand, HarbourRunsWithoutTheFreeSpaceCheck) {
  const fs::path dir = liotrack::testing::temp_dir();
  for (const std::string scene : {"harbour", "urban"}) {
    const fs::path out = dir / scene;
    const ExeResult r = run_exe("run --sim-scene " + scene + " --frames 20 --no-report --out " + out.string() + " -q", dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto m = read_json(out / "metrics.json");
    EXPECT_EQ(m.contains("map_cleaning.offline_corridors.rejection_rate"), scene == "urban") << scene;
    EXPECT_TRUE(m.contains("map_cleaning.offline.rejection_rate")) << scene;
  }
}

TEST(RunCommand, KittiLidarOnlyOn30Sweeps) {
  LIOTRACK_REQUIRE_KITTI(kitti);
  const fs::path dir = liotrack::testing::temp_dir();
  const fs::path out = dir / "run";
  const ExeResult r = run_exe("run --kitti " + kitti.string() + " --sequence 0000 --frames 30 --detections none "
                              "--set odometry.mode=lidar_only --no-report --out " + out.string() + " -q", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto m = read_json(out / "metrics.json");
  EXPECT_DOUBLE_EQ(m["lio_fraction"].get<double>(), 0.0);
  // Against the OXTS poses (their own frame-to-frame error is ~0.03 m, docs/odometry.md):
  // measured 0.036 m / 0.09 deg over these sweeps.
  EXPECT_LT(m["rpe.translation_m.rmse"].get<double>(), 0.045);
  EXPECT_LT(m["rpe.rotation_deg.rmse"].get<double>(), 0.12);
  EXPECT_FALSE(fs::exists(out / "tracks"));
  EXPECT_FALSE(fs::exists(out / "report"));
}

TEST(RunCommand, DegenerateTrajectoryFallsBackToTheFirstPoseAnchor) {
  // The harbour's VLP-16 sees too little for the registration (docs/odometry.md): the estimate
  // does not move, its positions are coincident and the SE(3) fit of the APE is undetermined.
  // The run must still finish, with the APE anchored at the first pose and a warning.
  const fs::path dir = liotrack::testing::temp_dir();
  const fs::path out = dir / "run";
  const ExeResult r = run_exe("run --sim-scene harbour --frames 30 --detections none --no-report --out " + out.string(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("anchored at the first pose"), std::string::npos) << r.err;
  const auto m = read_json(out / "metrics.json");
  EXPECT_EQ(m["ape.se3_aligned"].get<double>(), 0.0);
  EXPECT_GT(m["ape.translation_m.rmse"].get<double>(), 0.0);
}

TEST(RunCommand, BadInputsAreOneLineErrors) {
  const fs::path dir = liotrack::testing::temp_dir();
  ExeResult r = run_exe("run --out " + (dir / "x").string(), dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("give exactly one input"), std::string::npos) << r.err;
  r = run_exe("run --sim-scene urban --frames 2 --set odometry.bogus=1 --out " + (dir / "x").string(), dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("odometry.bogus"), std::string::npos) << r.err;
  // A value out of range names its full key, also deep in the tree.
  r = run_exe("run --sim-scene urban --frames 2 --set odometry.imu.gyro_noise_scale=[1,0,1] --out " + (dir / "x").string(),
              dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("odometry.imu.gyro_noise_scale: must be > 0"), std::string::npos) << r.err;
  r = run_exe("run --sim-scene urban --frames 2 --set input.sim.imu.rate=0 --out " + (dir / "x").string(), dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("input.sim.imu.rate: must be in"), std::string::npos) << r.err;
  const fs::path empty = dir / "empty_sim";
  fs::create_directories(empty);
  r = run_exe("run --sim " + empty.string() + " --out " + (dir / "x").string(), dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("meta.json"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

}  // namespace
}  // namespace liotrack::cli
