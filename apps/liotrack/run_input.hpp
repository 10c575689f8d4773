#pragma once
// The data sets `liotrack run` (and `demo`, `info`, `convert`) read: KITTI tracking, KITTI raw,
// the simulator's layout, a simulated scene in memory, or a ROS bag.

#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "liotrack/core/warnings.hpp"
#include "liotrack/io/dataset.hpp"
#include "liotrack/io/kitti_dataset.hpp"
#include "liotrack/sim/scenario_config.hpp"
#ifdef LIOTRACK_HAVE_ROSBAG
#include "liotrack/rosbag/rosbag_config.hpp"
#endif

namespace liotrack::cli {

/// The options that name the input (exactly one of them).
struct InputOptions {
  std::string kitti;         ///< --kitti DIR (tracking layout root)
  std::string sequence = "0000";
  std::string kitti_raw;     ///< --kitti-raw DRIVE_DIR
  std::string sim;           ///< --sim DIR (simulator output)
  std::string sim_scene;     ///< --sim-scene NAME (simulated in memory)
  std::size_t frames = 0;    ///< --frames N (0 = all)
  std::string bag;           ///< --bag FILE
};

/// Configuration of the inputs, reachable as kitti.*, kitti_raw.*, sim.*, bag.*.
struct InputConfig {
  KittiDatasetConfig kitti;
  KittiRawConfig kitti_raw;
  ScenarioConfig sim = scenario_preset(SceneKind::Urban);
#ifdef LIOTRACK_HAVE_ROSBAG
  RosbagConfig bag;
#endif
  template <class V>
  void fields(V& v) {
    v("kitti", kitti, "KITTI tracking input (--kitti)");
    v("kitti_raw", kitti_raw, "KITTI raw drive input (--kitti-raw)");
    v("sim", sim, "simulated scene (--sim-scene); starts from the scene's preset");
#ifdef LIOTRACK_HAVE_ROSBAG
    v("bag", bag, "ROS 1 bag input (--bag)");
#endif
  }
  /// The chosen input's config is validated again when it is opened (kitti_raw needs its
  /// calib_file only when used).
  void validate() const {
    kitti.validate();
    sim.validate();
#ifdef LIOTRACK_HAVE_ROSBAG
    bag.validate();
#endif
  }
};

/// Adds --kitti/--sequence/--kitti-raw/--sim/--sim-scene/--frames/--bag to a subcommand.
void add_input_options(CLI::App& cmd, InputOptions& opts);

/// Which input the options name; throws ConfigError unless exactly one is given.
enum class InputKind2 { Kitti, KittiRaw, SimLayout, SimScene, Bag };
InputKind2 input_kind(const InputOptions& opts);

/// The scene of a name (urban|highway|intersection|harbour); ConfigError naming `option` else.
SceneKind parse_scene(const std::string& name, const std::string& option = "--sim-scene");

/// The scene preset named by --sim-scene, for defaults that depend on it (call before the
/// --config/--set overrides are applied).
void apply_scene_preset(const InputOptions& opts, InputConfig& config);

/// Opens the input. Warnings go to the sink.
std::unique_ptr<Dataset> open_input(const InputOptions& opts, const InputConfig& config,
                                    const WarningSink& warnings);

/// A short name for outputs ("0000", "urban", the bag's stem).
std::string input_name(const InputOptions& opts);

}  // namespace liotrack::cli
