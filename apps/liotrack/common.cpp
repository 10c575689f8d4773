#include "common.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <filesystem>
#include <map>
#include <mutex>

namespace liotrack::cli {

CLI::Validator output_folder() {
  return CLI::Validator(
      [](std::string& path) -> std::string {
        std::error_code ec;
        if (std::filesystem::exists(path, ec) && !std::filesystem::is_directory(path, ec)) {
          return "'" + path + "' is a file, not a folder";
        }
        return {};
      },
      "FOLDER");
}

CLI::Validator output_file() {
  return CLI::Validator(
      [](std::string& path) -> std::string {
        std::error_code ec;
        if (std::filesystem::is_directory(path, ec)) return "'" + path + "' is a folder, not a file";
        return {};
      },
      "FILE");
}

void add_common_options(CLI::App& cmd, CommonOptions& opts) {
  cmd.add_option("--config", opts.config_files, "YAML configuration file(s), applied in order")
      ->check(CLI::ExistingFile);
  cmd.add_option("--set", opts.sets, "override one key: --set section.key=value (repeatable)");
  cmd.add_flag("--verbose,-v", opts.verbose, "debug logging; progress lines even in pipes");
  cmd.add_flag("--quiet,-q", opts.quiet, "only errors");
  cmd.add_flag("--print-config", opts.print_config,
               "print the effective configuration (every key, its value and unit) and exit");
}

void setup_logging(const CommonOptions& opts) {
  auto logger = spdlog::stderr_color_mt("liotrack");
  logger->set_pattern("%^%l%$: %v");
  spdlog::set_default_logger(logger);
  spdlog::set_level(opts.quiet ? spdlog::level::err
                               : opts.verbose ? spdlog::level::debug : spdlog::level::info);
}

WarningSink log_warnings(const std::string& source) {
  struct Counter {
    std::mutex m;
    std::map<std::string, int> seen;
  };
  auto counter = std::make_shared<Counter>();
  return [source, counter](const std::string& msg) {
    constexpr int kMaxRepeats = 3;
    int n;
    {
      std::lock_guard lock(counter->m);
      n = ++counter->seen[msg];
    }
    if (n <= kMaxRepeats) {
      spdlog::warn("{}: {}", source, msg);
    } else if (n == kMaxRepeats + 1) {
      spdlog::warn("{}: {} (repeated; further repeats not shown)", source, msg);
    }
  };
}

namespace {
std::string g_command_line;
}

void set_command_line(int argc, char** argv) {
  g_command_line.clear();
  for (int i = 0; i < argc; ++i) {
    if (i) g_command_line += ' ';
    const std::string a = argv[i];
    const bool quote = a.find_first_of(" \t\"'") != std::string::npos || a.empty();
    g_command_line += quote ? "'" + a + "'" : a;
  }
}

std::string command_line() { return g_command_line; }

}  // namespace liotrack::cli
