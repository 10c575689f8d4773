#pragma once
// Every subcommand registers itself on the top-level app.

#include <CLI/CLI.hpp>

namespace liotrack::cli {

void register_config(CLI::App& app);
void register_eval(CLI::App& app);
void register_eval_kitti(CLI::App& eval);  ///< `eval kitti`, under `eval`
void register_track(CLI::App& app);
void register_sim(CLI::App& app);
void register_run(CLI::App& app);
void register_demo(CLI::App& app);
void register_bag(CLI::App& app);  ///< `info` and `convert` (ROS 1 bags)
void register_fuse(CLI::App& app);
void register_calib(CLI::App& app);

}  // namespace liotrack::cli
