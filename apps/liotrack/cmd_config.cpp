// `liotrack config`: print the default configuration of a subcommand (every key, default, unit).
#include <cstdio>

#include "commands.hpp"
#include "common.hpp"
#include "configs.hpp"

namespace liotrack::cli {

void register_config(CLI::App& app) {
  auto* cmd = app.add_subcommand("config", "print the default configuration of a subcommand as YAML");
  auto section = std::make_shared<std::string>();
  cmd->add_option("command", *section, "subcommand whose configuration to print")
      ->required()
      ->check(CLI::IsMember(config_sections()));
  cmd->callback([section] { std::fputs(default_config_yaml(*section).c_str(), stdout); });
}

}  // namespace liotrack::cli
