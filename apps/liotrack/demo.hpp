#pragma once
// The demo: a driving scene through LIO-Track and a harbour through the obstacle tracker, on the
// simulator, evaluated against its ground truth.

#include <filesystem>
#include <string>

#include "liotrack/eval/flat_metrics.hpp"
#include "liotrack/fusion/fusion_run.hpp"
#include "liotrack/fusion/fusion_evaluation.hpp"
#include "liotrack/fusion/obstacle_evaluation.hpp"
#include "run_output.hpp"

namespace liotrack::cli {

struct DemoOptions {
  std::string scene = "urban";
  std::size_t frames = 200;          ///< sweeps of the driving scene (20 s at 10 Hz)
  std::size_t harbour_frames = 600;  ///< sweeps of the harbour scene (60 s, as docs/fusion.md)
  std::size_t seed = 1;
  std::string out = "out/demo";
  bool verbose = false;
};

/// Everything configurable (`liotrack demo --print-config`): the driving run as `liotrack run`
/// takes it, and the harbour scenario.
struct DemoConfig {
  RunConfig drive;
  ScenarioConfig harbour = scenario_preset(SceneKind::Harbour);
  FusionRunConfig fusion = FusionRunConfig::harbour();
  ObstacleEvalConfig obstacle_eval = harbour_evaluation();  ///< boats within 50 m

  template <class V>
  void fields(V& v) {
    v("drive", drive, "the driving scene and LIO-Track (keys as in `liotrack run`)");
    v("harbour", harbour, "the harbour scene of the obstacle tracker");
    v("fusion", fusion, "the camera-LiDAR obstacle tracker on the harbour (keys as in `liotrack fuse`)");
    v("obstacle_eval", obstacle_eval, "scoring of the obstacles against the harbour's ground truth");
  }
  void validate() const {
    drive.validate();
    harbour.validate();
    fusion.validate();
    obstacle_eval.validate();
  }
};

/// The defaults for these options (scene presets, lengths, seeds), before --config/--set.
DemoConfig demo_config(const DemoOptions& opts);

struct DemoOutcome {
  FlatMetrics metrics;   ///< every number of the summary (also in <out>/summary.json)
  std::string summary;   ///< the table printed at the end
};

DemoOutcome run_demo(const DemoConfig& config, const DemoOptions& opts, const WarningSink& warnings);

}  // namespace liotrack::cli
