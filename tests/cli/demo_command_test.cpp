// `liotrack demo` end to end on a short run: the summary table, summary.json against the
// simulator's ground truth, and one report with every section the demo fills.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_testing.hpp"
#include "testing/testing.hpp"

namespace liotrack::cli {
namespace {

namespace fs = std::filesystem;

TEST(DemoCommand, ShortDemoEvaluatesDriveAndHarbourAndWritesOneReport) {
  const fs::path dir = liotrack::testing::temp_dir();
  const fs::path out = dir / "demo";
  const ExeResult r = run_exe("demo --frames 60 --harbour-frames 80 --out " + out.string() + " -q", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"summary.json", "report/index.html", "urban/trajectory.tum", "urban/metrics.json",
                        "urban/map.pcd", "urban/removed_points.pcd"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  EXPECT_NE(r.out.find("odometry"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("obstacles"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find((out / "report" / "index.html").string()), std::string::npos) << r.out;

  const auto m = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(m["drive.frames"].get<double>(), 60.0);
  // 6 s of urban driving: measured APE 0.006 m and RPE 0.006 m/sweep (200 sweeps: 0.009 and
  // 0.004); the bounds are ~5x, so that the test catches a broken pipeline, not noise.
  EXPECT_LT(m["drive.ape.translation_m.rmse"].get<double>(), 0.05);
  EXPECT_LT(m["drive.rpe.translation_m.rmse"].get<double>(), 0.03);
  EXPECT_GT(m["drive.path_length_m"].get<double>(), 30.0);
  // Tracking against the simulator's labels (measured car MOTA 0.595, the same as the tracker
  // outside the joint graph).
  EXPECT_GT(m["drive.mot.car.clear.mota"].get<double>(), 0.4);
  // Corridor map cleaning against the simulator's point labels (measured: offline rejection
  // 0.942 and preservation 1.000 over these 60 sweeps; 200 sweeps in docs/benchmarks.md).
  EXPECT_GT(m["drive.map_cleaning.offline.rejection_rate"].get<double>(), 0.9);
  EXPECT_GT(m["drive.map_cleaning.offline.preservation_rate"].get<double>(), 0.98);
  EXPECT_GT(m["drive.objects_per_sweep.mean"].get<double>(), 0.5);  // measured 1.0
  // The harbour (measured: 67 % of the labelled boat samples found, centre error median
  // 0.78 m): boats found and their centres within a boat's width.
  EXPECT_EQ(m["harbour.frames"].get<double>(), 80.0);
  EXPECT_GT(m["harbour.recall"].get<double>(), 0.3);
  EXPECT_LT(m["harbour.centre_error_m.median"].get<double>(), 1.5);
  EXPECT_GT(m["harbour.tracked_objects"].get<double>(), 0.0);

  // One report: trajectory, tracks and the harbour's obstacle section.
  const std::string html = slurp(out / "report" / "index.html");
  EXPECT_NE(html.find("Harbour obstacles"), std::string::npos);
}

TEST(DemoCommand, BadOptionsAreOneLineErrors) {
  const fs::path dir = liotrack::testing::temp_dir();
  ExeResult r = run_exe("demo --scene moon --out " + (dir / "x").string(), dir);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("moon"), std::string::npos) << r.err;
  r = run_exe("demo --set drive.odometry.bogus=1 --out " + (dir / "x").string(), dir);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("bogus"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace liotrack::cli
