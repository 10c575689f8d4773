#pragma once
// The default configuration of every subcommand, for `liotrack config <command>`: each
// subcommand that takes --config/--set registers its top-level config struct (through
// add_config_help in common.hpp) when the command line is built.

#include <functional>
#include <string>
#include <vector>

namespace liotrack::cli {

/// Registers `name` (e.g. "run", "eval traj") with a function printing its defaults as YAML.
void register_config_section(const std::string& name, std::function<std::string()> yaml);
/// Names accepted by `liotrack config <name>`, in registration order.
std::vector<std::string> config_sections();
/// The default configuration of a subcommand as commented YAML; throws std::invalid_argument
/// for an unknown name.
std::string default_config_yaml(const std::string& section);

}  // namespace liotrack::cli
