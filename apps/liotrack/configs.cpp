#include "configs.hpp"

#include <stdexcept>
#include <utility>

namespace liotrack::cli {

namespace {

std::vector<std::pair<std::string, std::function<std::string()>>>& sections() {
  static std::vector<std::pair<std::string, std::function<std::string()>>> s;
  return s;
}

}  // namespace

void register_config_section(const std::string& name, std::function<std::string()> yaml) {
  for (auto& [n, f] : sections()) {
    if (n == name) {
      f = std::move(yaml);
      return;
    }
  }
  sections().emplace_back(name, std::move(yaml));
}

std::vector<std::string> config_sections() {
  std::vector<std::string> names;
  for (const auto& [n, f] : sections()) names.push_back(n);
  return names;
}

std::string default_config_yaml(const std::string& section) {
  for (const auto& [n, f] : sections()) {
    if (n == section) return f();
  }
  throw std::invalid_argument("no configuration named '" + section + "'");
}

}  // namespace liotrack::cli
