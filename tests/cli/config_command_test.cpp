// `liotrack config <command>`: every subcommand with a configuration prints its defaults, and
// what it prints loads back through --config unchanged.
#include <gtest/gtest.h>

#include <sstream>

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
  // The file holds the whole odometry preset `kitti` (what --kitti picks): the odometry
  // sections of the two printed configurations are the same, line by line.
  const ExeResult preset = run_exe("run --sim-scene urban --odometry-preset kitti --out " + (dir / "p").string() +
                                       " --print-config",
                                   dir);
  ASSERT_EQ(preset.code, 0) << preset.err;
  const auto odometry_block = [](const std::string& text) {
    std::istringstream in(text);
    std::string line;
    std::string block;
    bool inside = false;
    while (std::getline(in, line)) {
      if (!line.empty() && line[0] != ' ') inside = line.rfind("odometry:", 0) == 0;
      if (inside) block += line + '\n';
    }
    return block;
  };
  const std::string from_file = odometry_block(r.out);
  EXPECT_NE(from_file.find("fine_registration_voxel: 0.75"), std::string::npos) << from_file;
  EXPECT_EQ(from_file, odometry_block(preset.out));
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
