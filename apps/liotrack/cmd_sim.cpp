// `liotrack sim <scene> --out DIR`: render a scenario with complete ground truth to disk.
#include "commands.hpp"
#include "common.hpp"
#include "liotrack/sim/scenario_config.hpp"
#include "liotrack/sim/sequence_writer.hpp"
#include "liotrack/sim/simulator.hpp"
#include "progress.hpp"
#include "run_input.hpp"

namespace liotrack::cli {

void register_sim(CLI::App& app) {
  struct Opts {
    CommonOptions common;
    std::string scene = "urban";
    std::string out;
    std::string lidar;
    std::size_t frames = 0;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = app.add_subcommand("sim", "simulate a scenario (LiDAR, IMU, GNSS, camera, detections, ground truth)");
  cmd->add_option("scene", o->scene, "urban|highway|intersection|harbour (the preset the config starts from)")
      ->check(CLI::IsMember({"urban", "highway", "intersection", "harbour"}))
      ->capture_default_str();
  cmd->add_option("--out", o->out, "output folder (created; see docs/simulator.md for its layout)")->required()->check(output_folder());
  cmd->add_option("--frames", o->frames, "number of LiDAR sweeps (sets duration = frames / rate)")->check(CLI::Range(0, 1000000));
  cmd->add_option("--lidar", o->lidar, "LiDAR preset: hdl64|vlp16|helios32 (before --config/--set)")
      ->check(CLI::IsMember({"hdl64", "vlp16", "helios32"}));
  add_common_options(*cmd, o->common);
  add_config_help<ScenarioConfig>(*cmd);
  cmd->callback([o] {
    setup_logging(o->common);
    ScenarioConfig cfg = scenario_preset(parse_scene(o->scene, "scene"));
    if (!o->lidar.empty()) cfg.lidar = lidar_preset(o->lidar);
    if (o->frames > 0) {
      // Applied before the overrides so that --set rate=... keeps the frame count meaningful.
      cfg.duration = static_cast<double>(o->frames) / cfg.rate;
    }
    if (!resolve_config(cfg, o->common)) return;
    if (o->frames > 0) cfg.duration = static_cast<double>(o->frames) / cfg.rate;
    const Simulator sim(cfg);
    spdlog::info("simulating {} ({} frames, {} s at {} Hz, seed {})", o->scene, sim.num_frames(), cfg.duration,
                 cfg.rate, cfg.seed);
    Progress progress("sim", sim.num_frames(), o->common.verbose);
    const WriteSummary s = write_sequence(sim, o->out, log_warnings("sim"),
                                          [&](std::size_t done, std::size_t) { progress.update(done); });
    progress.finish();
    std::printf("wrote %zu frames (%zu points) to %s in %.1f s; top view of one sweep: %s\n", s.frames, s.points,
                o->out.c_str(), s.seconds, (std::filesystem::path(o->out) / "preview.png").c_str());
  });
}

}  // namespace liotrack::cli
