#pragma once
// Writes a simulated sequence in the on-disk layout of io/sim_layout.hpp (read back by
// SimLayoutDataset, documented in docs/simulator.md), with the io module's writers for PCD,
// TUM, KITTI calib / label_02 / detections and COCO JSON, plus a preview.png of one sweep.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "liotrack/core/progress.hpp"
#include "liotrack/core/warnings.hpp"
#include "liotrack/sim/simulator.hpp"

namespace liotrack {

struct WriteSummary {
  std::size_t frames = 0;
  std::size_t points = 0;      ///< total over all sweeps
  double seconds = 0.0;        ///< wall time of rendering and writing
};

/// Renders every frame of the simulator (in parallel with config.threads threads) and writes
/// it as soon as it is rendered (memory stays small). `dir` is created; existing files in it
/// are overwritten. Throws std::runtime_error naming a file that cannot be written. `progress`
/// is told of every finished frame (from the rendering threads).
WriteSummary write_sequence(const Simulator& simulator, const std::filesystem::path& dir,
                            const WarningSink& warnings = {}, const ProgressSink& progress = {});

/// Writes an already rendered sequence.
WriteSummary write_sequence(const SimulatedSequence& sequence, const std::filesystem::path& dir,
                            const WarningSink& warnings = {});

/// Every field of a scenario as (dotted key, text), e.g. ("lidar.beams", "64"): the config
/// echo of meta.json.
[[nodiscard]] std::vector<std::pair<std::string, std::string>> config_echo(const ScenarioConfig& config);

}  // namespace liotrack
