// `liotrack demo`: the whole mission on simulated data, with nothing downloaded. Simulates an
// urban drive and runs LIO-Track on it (odometry, tracking), simulates a harbour and runs the
// camera-LiDAR obstacle tracker, evaluates everything against the simulator's ground truth,
// prints a summary table and writes one report.
#include <fstream>

#include "commands.hpp"
#include "common.hpp"
#include "demo.hpp"
#include "liotrack/report/report_writer.hpp"
#include "table.hpp"

namespace liotrack::cli {

void register_demo(CLI::App& app) {
  struct Opts {
    CommonOptions common;
    DemoOptions demo;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = app.add_subcommand("demo", "simulate, run the whole pipeline, evaluate against ground truth, write a report");
  cmd->add_option("--scene", o->demo.scene, "driving scene: urban|highway|intersection")
      ->check(CLI::IsMember({"urban", "highway", "intersection"}))
      ->capture_default_str();
  cmd->add_option("--frames", o->demo.frames, "LiDAR sweeps of the driving scene")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--harbour-frames", o->demo.harbour_frames, "sweeps of the harbour scene (0 = skip it)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000));
  cmd->add_option("--seed", o->demo.seed, "simulator seed")->capture_default_str();
  cmd->add_option("--out", o->demo.out, "output folder")->capture_default_str()->check(output_folder());
  add_common_options(*cmd, o->common);
  add_config_help<DemoConfig>(*cmd);
  cmd->callback([o] {
    setup_logging(o->common);
    DemoConfig cfg = demo_config(o->demo);
    if (!resolve_config(cfg, o->common)) return;
    o->demo.verbose = o->common.verbose;
    const DemoOutcome r = run_demo(cfg, o->demo, log_warnings("demo"));
    std::fputs(r.summary.c_str(), stdout);
  });
}

}  // namespace liotrack::cli
