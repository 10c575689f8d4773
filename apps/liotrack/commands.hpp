#pragma once
// Every subcommand registers itself on the top-level app.

#include <CLI/CLI.hpp>

namespace liotrack::cli {

void register_config(CLI::App& app);
void register_eval(CLI::App& app);
void register_track(CLI::App& app);
void register_sim(CLI::App& app);
void register_run(CLI::App& app);

}  // namespace liotrack::cli
