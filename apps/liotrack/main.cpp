// liotrack: LiDAR-inertial odometry with multi-object tracking, dynamic-point removal and
// camera-LiDAR obstacle tracking. The CLI is the only place that parses files and flags; every
// error ends as one line (`path:line: what is wrong`) and a non-zero exit code.

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "common.hpp"
#include "liotrack/core/errors.hpp"

int main(int argc, char** argv) {
  using namespace liotrack;
  cli::set_command_line(argc, argv);
  CLI::App app{"liotrack " LIOTRACK_VERSION
               ": LiDAR-inertial odometry with 3D multi-object tracking, dynamic-point removal "
               "and camera-LiDAR obstacle tracking"};
  app.set_version_flag("--version", "liotrack " LIOTRACK_VERSION " (" LIOTRACK_GIT_DESCRIBE ")");
  app.require_subcommand(1);
  app.fallthrough(false);
  cli::register_demo(app);
  cli::register_sim(app);
  cli::register_run(app);
  cli::register_bag(app);
  cli::register_eval(app);
  cli::register_track(app);
  cli::register_fuse(app);
  cli::register_calib(app);
  cli::register_config(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const InputError& e) {
    std::fprintf(stderr, "liotrack: %s\n", e.what());
    return 1;
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "liotrack: configuration: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "liotrack: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
