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
#ifdef LIOTRACK_HAVE_ROSBAG
#include "liotrack/rosbag/rosbag_dataset.hpp"
#endif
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
    std::string out_bag;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = app.add_subcommand("run", "LiDAR(-inertial) odometry and multi-object tracking on a data set");
  add_input_options(*cmd, o->input);
  cmd->add_option("--out", o->out, "output folder")->required()->check(output_folder());
  cmd->add_option("--detections", o->detections,
                  "objects to track: auto (the data set's 3D detections, else the classical detector), dataset, "
                  "classical (the model-free LiDAR detector), none")
      ->check(CLI::IsMember({"auto", "dataset", "classical", "none"}))
      ->capture_default_str();
  cmd->add_option("--odometry-preset", o->preset,
                  "odometry defaults before --config/--set: auto (kitti for KITTI inputs, else default), "
                  "default, kitti")
      ->check(CLI::IsMember({"auto", "default", "kitti"}))
      ->capture_default_str();
  cmd->add_flag("--no-report", o->no_report, "skip the HTML report");
  cmd->add_option("--out-bag", o->out_bag,
                  "also write the results as a ROS 1 bag: odometry, path, de-skewed sweeps, map, tracks, tf "
                  "(topics: out_bag.*)")
      ->check(output_file());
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
    // Boats on water: the harbour detector, and a tracker that reports only boats seen moving
    // (pier edges, quay walls and moored boats never become tracks; docs/detection.md).
    const bool harbour = o->input.sim_scene == "harbour";
    if (harbour) cfg.detector = classical_detector_preset("harbour");
    // The free-space check needs poses that agree over its time window; on water the odometry
    // does not follow the vessel (2-6 correspondences a sweep, docs/odometry.md: APE 4.65 m on
    // 300 sweeps), and the check then sees through the quays (offline PR 0.81 -> 0.63), so it
    // is off there (--set free_space.enabled=true turns it on).
    if (harbour) cfg.free_space.enabled = false;
    const auto classical_tracking = [harbour] {
      return harbour ? TrackerConfig::with_harbour_boats(classical_tracker_config()) : classical_tracker_config();
    };
    if (o->detections == "dataset" || o->detections == "auto") {
      cfg.input.kitti.detections = KittiDetectionSource::PointRcnn;
    }
    if (o->detections == "classical") cfg.tracking = classical_tracking();
    if (!resolve_config(cfg, o->common)) return;

    const auto warnings = log_warnings("run");
    const auto dataset = open_input(o->input, cfg.input, warnings);
    if (!dataset->info().has_lidar) {
      throw InputError(input_name(o->input), "the data set has no LiDAR sweeps: nothing to run the odometry on");
    }
    RunOptions ro;
    ro.name = input_name(o->input);
    ro.out = o->out;
    ro.detections = o->detections;
    if (o->detections == "auto" && !dataset->info().has_detections) {
      // No detections in the data (a user's bag, KITTI without PointRCNN files): the model-free
      // detector, with the tracker defaults for its scores (and the user's --config/--set again
      // on top of them).
      ro.detections = "classical";
      RunConfig with_classical = cfg;
      with_classical.tracking = classical_tracking();
      load_config(with_classical, o->common.config_files, o->common.sets);
      cfg.tracking = with_classical.tracking;
      spdlog::info("run: the data set has no 3D detections; tracking objects of the classical detector");
    }
    ro.report = !o->no_report;
    ro.verbose = o->common.verbose;
    ro.out_bag = o->out_bag;
#ifdef LIOTRACK_HAVE_ROSBAG
    // Results in the input bag's LiDAR frame, so that both bags display together.
    if (const auto* in_bag = dynamic_cast<const RosbagDataset*>(dataset.get());
        in_bag && cfg.out_bag.lidar_frame == RosbagOutputConfig{}.lidar_frame) {
      cfg.out_bag.lidar_frame = in_bag->lidar_frame_id();
    }
#endif
    const RunOutcome r = execute_run(*dataset, cfg, ro, warnings);
    std::fputs(r.summary.c_str(), stdout);
  });
}

}  // namespace liotrack::cli
