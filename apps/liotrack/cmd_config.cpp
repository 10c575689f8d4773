// `liotrack config`: print the default configuration of a subcommand (every key, default, unit).
#include <algorithm>
#include <cstdio>

#include "commands.hpp"
#include "common.hpp"
#include "configs.hpp"

namespace liotrack::cli {

void register_config(CLI::App& app) {
  auto* cmd = app.add_subcommand("config", "print the default configuration of a subcommand as YAML");
  auto words = std::make_shared<std::vector<std::string>>();
  std::string names;
  for (const auto& n : config_sections()) names += (names.empty() ? "" : ", ") + n;
  cmd->add_option("command", *words, "subcommand whose configuration to print: " + names)->required();
  cmd->callback([words] {
    std::string section;
    for (const auto& w : *words) section += (section.empty() ? "" : " ") + w;
    const auto known = config_sections();
    if (std::find(known.begin(), known.end(), section) == known.end()) {
      throw CLI::ValidationError("command", "'" + section + "' has no configuration; one of: " + [&] {
        std::string s;
        for (const auto& n : known) s += (s.empty() ? "" : ", ") + n;
        return s;
      }());
    }
    std::fputs(default_config_yaml(section).c_str(), stdout);
  });
}

}  // namespace liotrack::cli
