// `liotrack run`: odometry (LIO or LiDAR-only) and, with detections, multi-object tracking on a
// data set; trajectory, map, tracks, timing and a report.
#include <fstream>

#include "commands.hpp"
#include "common.hpp"
#include "liotrack/detection/classical_detector.hpp"
#include "liotrack/io/pcd.hpp"
#include "liotrack/io/trajectory_io.hpp"
#include "liotrack/odometry/lio_odometry.hpp"
#include "liotrack/report/process_stats.hpp"
#include "liotrack/report/report_writer.hpp"
#include "liotrack/tracking/tracker.hpp"
#include "progress.hpp"
#include "run_input.hpp"
#include "run_output.hpp"

namespace liotrack::cli {

void register_run(CLI::App& app) {
  struct Opts {
    CommonOptions common;
    InputOptions input;
    std::string out;
    std::string detections = "auto";
    std::string preset = "auto";
    bool no_report = false;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = app.add_subcommand("run", "LiDAR(-inertial) odometry and multi-object tracking on a data set");
  add_input_options(*cmd, o->input);
  cmd->add_option("--out", o->out, "output folder")->required();
  cmd->add_option("--detections", o->detections,
                  "objects to track: auto (the data set's 3D detections, else none), dataset, classical "
                  "(the model-free LiDAR detector), none")
      ->check(CLI::IsMember({"auto", "dataset", "classical", "none"}))
      ->capture_default_str();
  cmd->add_option("--odometry-preset", o->preset,
                  "odometry defaults before --config/--set: auto (kitti for KITTI inputs, else default), "
                  "default, kitti")
      ->check(CLI::IsMember({"auto", "default", "kitti"}))
      ->capture_default_str();
  cmd->add_flag("--no-report", o->no_report, "skip the HTML report");
  add_common_options(*cmd, o->common);
  add_config_help<RunConfig>(*cmd);
  cmd->callback([o] {
    setup_logging(o->common);
    RunConfig cfg;
    const InputKind2 kind = input_kind(o->input);
    std::string preset = o->preset;
    if (preset == "auto") preset = (kind == InputKind2::Kitti || kind == InputKind2::KittiRaw) ? "kitti" : "default";
    cfg.odometry = odometry_preset(preset);
    apply_scene_preset(o->input, cfg.input);
    if (o->detections == "dataset" || o->detections == "auto") {
      cfg.input.kitti.detections = KittiDetectionSource::PointRcnn;
    }
    if (o->detections == "classical") cfg.tracking = classical_tracker_config();
    if (!resolve_config(cfg, o->common)) return;

    const auto warnings = log_warnings("run");
    const auto dataset = open_input(o->input, cfg.input, warnings);
    RunOptions ro;
    ro.name = input_name(o->input);
    ro.out = o->out;
    ro.detections = o->detections;
    ro.report = !o->no_report;
    ro.verbose = o->common.verbose;
    const RunOutcome r = execute_run(*dataset, cfg, ro, warnings);
    std::fputs(r.summary.c_str(), stdout);
  });
}

}  // namespace liotrack::cli
