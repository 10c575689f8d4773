#pragma once
// Options and helpers shared by every subcommand.

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <string>
#include <vector>

#include "config_binding.hpp"
#include "configs.hpp"
#include "liotrack/core/warnings.hpp"

namespace liotrack::cli {

struct CommonOptions {
  std::vector<std::string> config_files;  ///< --config FILE (repeatable, applied in order)
  std::vector<std::string> sets;          ///< --set key=value (repeatable, after the files)
  bool verbose = false;
  bool quiet = false;
  bool print_config = false;              ///< --print-config: dump the effective config and exit
};

/// Adds --config, --set, --verbose, --quiet, --print-config to a subcommand.
void add_common_options(CLI::App& cmd, CommonOptions& opts);

/// Validator of an output folder: it may exist (as a folder) or not (it is created), but not as
/// a file; checked while parsing, before any input is read.
CLI::Validator output_folder();
/// Validator of an output file: not an existing folder (checked while parsing).
CLI::Validator output_file();

/// Configures spdlog from --verbose/--quiet (stderr, no timestamps).
void setup_logging(const CommonOptions& opts);

/// A WarningSink that logs through spdlog, printing each distinct message at most
/// `max_repeats` times and then a count at exit.
WarningSink log_warnings(const std::string& source);

/// The command line as typed, for reports.
std::string command_line();
void set_command_line(int argc, char** argv);

/// Appends the subcommand's configuration keys with their defaults and units to its --help and
/// registers them for `liotrack config <command>`.
template <class C>
void add_config_help(CLI::App& cmd) {
  std::string name = cmd.get_name();
  for (const CLI::App* p = cmd.get_parent(); p != nullptr && p->get_parent() != nullptr; p = p->get_parent()) {
    name = p->get_name() + " " + name;
  }
  register_config_section(name, [] { return dump_yaml(C{}); });
  cmd.footer([] {
    std::string yaml = dump_yaml(C{});
    std::string out =
        "\nConfiguration keys with their defaults (set them with --set key=value or in a --config file):\n";
    std::size_t start = 0;
    while (start < yaml.size()) {
      const auto end = yaml.find('\n', start);
      out += "  " + yaml.substr(start, end - start) + "\n";
      if (end == std::string::npos) break;
      start = end + 1;
    }
    return out;
  });
}

/// Loads the config of a subcommand: defaults, --config files, --set overrides, validate().
/// With --print-config, prints the effective YAML to stdout and returns false.
template <class C>
bool resolve_config(C& config, const CommonOptions& opts) {
  load_config(config, opts.config_files, opts.sets);
  if (opts.print_config) {
    std::fputs(dump_yaml(config).c_str(), stdout);
    return false;
  }
  return true;
}

}  // namespace liotrack::cli
