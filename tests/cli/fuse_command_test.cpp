// `liotrack fuse` end to end on a short simulated harbour written with sim::write_sequence:
// the files it writes, the evaluation in summary.json against the simulator's boxes, and bad
// input (a detections file without a field, telemetry with a NaN latitude) as one error line
// with exit code 1.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_testing.hpp"
#include "liotrack/sim/sequence_writer.hpp"
#include "liotrack/sim/simulator.hpp"
#include "testing/testing.hpp"

namespace liotrack::cli {
namespace {

namespace fs = std::filesystem;

// 20 s of the harbour preset (seed 1): the first crossing boat passes ahead of the camera.
const fs::path& harbour_sequence() {
  // Not under testing::temp_dir(): that is the calling test's folder, which temp_dir() empties
  // when the test asks for it (after this may have run). One per process (ctest runs tests in
  // parallel processes).
  // Removed when the process ends.
  struct Cleanup {
    fs::path path;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  };
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / "liotrack_tests" / ("FuseCommand.harbour." + std::to_string(::getpid()));
    fs::remove_all(d);
    ScenarioConfig c = scenario_preset(SceneKind::Harbour);
    c.duration = 20.0;
    c.threads = 2;
    write_sequence(Simulator(c), d);
    return d;
  }();
  static const Cleanup cleanup{dir};
  return dir;
}

std::size_t count_lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

TEST(FuseCommand, SimulatedHarbourWritesObstaclesAndEvaluation) {
  const fs::path dir = testing::temp_dir();
  const fs::path out = dir / "out";
  const ExeResult r = run_exe("fuse --sim " + harbour_sequence().string() + " --poses oxts --out " + out.string() + " -q", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("centre median m"), std::string::npos) << r.out;
  for (const char* f : {"obstacles.csv", "obstacles.json", "platform.tum", "summary.json", "overlay.png",
                        "report/index.html"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(summary["frames"].get<std::size_t>(), 200u);
  EXPECT_EQ(summary["skipped_frames"].get<std::size_t>(), 0u);
  // Boats within 50 m against the simulator's boxes, ground-truth poses.
  const auto& all = summary["evaluation"]["all"];
  const auto& moving = summary["evaluation"]["moving"];
  EXPECT_GE(all["matched"].get<std::size_t>(), 180u);                   // measured 206 of 255
  EXPECT_LE(all["centre_error_m"]["median"].get<double>(), 0.7);        // measured 0.611 m
  EXPECT_LE(moving["centre_error_m"]["median"].get<double>(), 0.6);     // measured 0.498 m
  EXPECT_LE(all["heading_error_deg_median"].get<double>(), 10.0);       // measured 0.29 deg
  EXPECT_EQ(moving["id_switches"].get<std::size_t>(), 0u);              // measured 0
  EXPECT_EQ(summary["evaluation"]["false_moving_reports"].get<std::size_t>(), 0u);
  // One platform pose a frame (after the TUM header) and a CSV row per reported obstacle per frame.
  EXPECT_EQ(count_lines(slurp(out / "platform.tum")), 201u);
  const auto json = nlohmann::json::parse(slurp(out / "obstacles.json"));
  std::size_t reported = 0;
  for (const auto& f : json["frames"]) reported += f["obstacles"].size();
  EXPECT_EQ(count_lines(slurp(out / "obstacles.csv")), reported + 1);  // with the header

  // The platform trajectory read back as --poses FILE (TUM, matched by stamp) gives the same
  // obstacles as the ground truth it was written from.
  const fs::path again = dir / "again";
  const ExeResult a = run_exe("fuse --sim " + harbour_sequence().string() + " --poses " + (out / "platform.tum").string() +
                                  " --out " + again.string() + " -q --no-report",
                              dir);
  ASSERT_EQ(a.code, 0) << a.err;
  const auto as = nlohmann::json::parse(slurp(again / "summary.json"));
  EXPECT_EQ(as["skipped_frames"].get<std::size_t>(), 0u);
  EXPECT_EQ(as["evaluation"]["all"]["matched"], all["matched"]);
  EXPECT_NEAR(as["evaluation"]["all"]["centre_error_m"]["median"].get<double>(),
              all["centre_error_m"]["median"].get<double>(), 1e-6);

  // The telemetry route (gnss.csv -> UTM -> NED, the attitude filter of the preset and the
  // position filter set by key; without the latter: 0.738 m).
  const fs::path tel = dir / "tel";
  const ExeResult t = run_exe("fuse --sim " + harbour_sequence().string() +
                                  " --set fusion.telemetry.position_sigma_acc=1.0 --out " + tel.string() + " -q --no-report",
                              dir);
  ASSERT_EQ(t.code, 0) << t.err;
  const auto ts = nlohmann::json::parse(slurp(tel / "summary.json"));
  EXPECT_EQ(ts["skipped_frames"].get<std::size_t>(), 0u);
  EXPECT_LE(ts["evaluation"]["moving"]["centre_error_m"]["median"].get<double>(), 0.7);  // measured 0.562 m
  EXPECT_FALSE(fs::exists(tel / "report"));
}

TEST(FuseCommand, DetectionsWithoutABoxAreOneErrorLine) {
  const fs::path dir = testing::temp_dir();
  const fs::path bad = dir / "bad.json";
  testing::write_file(bad, R"([{"image_id": 0, "score": 0.9, "category": "boat"}])");
  const ExeResult r =
      run_exe("fuse --sim " + harbour_sequence().string() + " --boxes " + bad.string() + " --out " + (dir / "o").string(), dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(count_lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("bad.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bbox"), std::string::npos) << r.err;
}

TEST(FuseCommand, TelemetryWithNanLatitudeIsOneErrorLine) {
  const fs::path dir = testing::temp_dir();
  const fs::path seq = dir / "seq";
  fs::copy(harbour_sequence(), seq, fs::copy_options::recursive);
  // Line 3 of gnss.csv (the second fix) gets a NaN latitude.
  std::ifstream in(seq / "gnss.csv");
  std::stringstream text;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (n == 3) line = line.substr(0, line.find(',')) + ",nan" + line.substr(line.find(',', line.find(',') + 1));
    text << line << "\n";
  }
  in.close();
  testing::write_file(seq / "gnss.csv", text.str());
  const ExeResult r = run_exe("fuse --sim " + seq.string() + " --out " + (dir / "o").string(), dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(count_lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("gnss.csv:3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("lat"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace liotrack::cli
