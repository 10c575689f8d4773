#include "liotrack/core/errors.hpp"

#include <utility>

namespace liotrack {

namespace {
std::string prefix(const std::string& path, std::size_t line) {
  if (path.empty()) return {};
  return line > 0 ? path + ":" + std::to_string(line) + ": " : path + ": ";
}
}  // namespace

InputError::InputError(std::string path, std::size_t line, const std::string& message)
    : std::runtime_error(prefix(path, line) + message),
      path_(std::move(path)),
      line_(line),
      reason_(message) {}

ConfigError::ConfigError(std::string field, const std::string& message)
    : std::invalid_argument(field + ": " + message), field_(std::move(field)), reason_(message) {}

}  // namespace liotrack
