#include "configs.hpp"

#include <stdexcept>

#include "config_binding.hpp"

namespace liotrack::cli {

std::vector<std::string> config_sections() { return {}; }

std::string default_config_yaml(const std::string& section) {
  throw std::invalid_argument("no configuration named '" + section + "'");
}

}  // namespace liotrack::cli
