// `liotrack config <command>`: every subcommand with a configuration prints its defaults, and
// what it prints loads back through --config unchanged.
#include <gtest/gtest.h>

#include "cli_testing.hpp"
#include "testing/testing.hpp"

namespace liotrack::cli {
namespace {

namespace fs = std::filesystem;

TEST(ConfigCommand, PrintsTheDefaultsOfEverySubcommand) {
  const fs::path dir = liotrack::testing::temp_dir();
  // Each with a key that only its configuration has.
  const std::vector<std::pair<std::string, std::string>> cases{
      {"run", "odometry:"},          {"sim", "wave_roll_amplitude:"}, {"track", "tracker:"},
      {"demo", "harbour:"},          {"fuse", "fusion:"},             {"eval traj", "ape:"},
      {"eval mot", "classes"},       {"calib lidar-camera", ":"}};
  for (const auto& [command, key] : cases) {
    const ExeResult r = run_exe("config " + command, dir);
    EXPECT_EQ(r.code, 0) << command << ": " << r.err;
    EXPECT_NE(r.out.find(key), std::string::npos) << command << "\n" << r.out.substr(0, 400);
  }
}

TEST(ConfigCommand, OutputLoadsBackUnchanged) {
  const fs::path dir = liotrack::testing::temp_dir();
  const ExeResult printed = run_exe("config sim", dir);
  ASSERT_EQ(printed.code, 0) << printed.err;
  const fs::path file = liotrack::testing::write_file(dir / "sim.yaml", printed.out);
  const ExeResult loaded = run_exe("sim --config " + file.string() + " --out " + (dir / "x").string() + " --print-config", dir);
  ASSERT_EQ(loaded.code, 0) << loaded.err;
  EXPECT_EQ(loaded.out, printed.out);
}

TEST(ConfigCommand, SensorPresetFilesLoadIntoTheirCommands) {
  const fs::path dir = liotrack::testing::temp_dir();
  const fs::path config = fs::path(LIOTRACK_SOURCE_DIR) / "config";
  ExeResult r = run_exe("run --sim-scene urban --config " + (config / "kitti_hdl64.yaml").string() +
                            " --out " + (dir / "x").string() + " --print-config",
                        dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("    enabled: false  # motion-compensate the sweeps"), std::string::npos);
  EXPECT_NE(r.out.find("    accel_noise: 1  #"), std::string::npos);
  EXPECT_NE(r.out.find("    timestamps: raw  #"), std::string::npos);
  r = run_exe("fuse --sim " + dir.string() + " --config " + (config / "vlp16_usv.yaml").string() + " --out " +
                  (dir / "y").string() + " --print-config",
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("      sensor_height: 2  #"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("      vertical_resolution: 2  #"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("      tau: 2  #"), std::string::npos) << r.out;  // FusionRunConfig::harbour()'s
}

TEST(ConfigCommand, UnknownCommandListsTheKnownOnes) {
  const fs::path dir = liotrack::testing::temp_dir();
  const ExeResult r = run_exe("config nope", dir);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("nope"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("eval traj"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace liotrack::cli
