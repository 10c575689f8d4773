#pragma once
// The top-level configuration of each subcommand: one struct that nests the library's
// XxxConfig structs, so that every parameter is reachable from YAML as section.key.

#include <string>
#include <vector>

namespace liotrack::cli {

/// Names accepted by `liotrack config <name>`.
std::vector<std::string> config_sections();
/// The default configuration of a subcommand as commented YAML.
std::string default_config_yaml(const std::string& section);

}  // namespace liotrack::cli
