#pragma once
// Errors the library throws. The library never prints and never exits: it returns results or
// throws one of these; the CLI turns them into one line (`path:line: what is wrong`).

#include <cstddef>
#include <stdexcept>
#include <string>

namespace liotrack {

/// An input file (or part of one) that cannot be used as documented. Names the file, the
/// 1-based line (0 when the format has no lines, e.g. a binary file) and what is wrong,
/// including the field where there is one.
class InputError : public std::runtime_error {
 public:
  InputError(std::string path, std::size_t line, const std::string& message);
  InputError(std::string path, const std::string& message) : InputError(std::move(path), 0, message) {}

  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  [[nodiscard]] std::size_t line() const noexcept { return line_; }
  /// The message without the `path:line: ` prefix.
  [[nodiscard]] const std::string& reason() const noexcept { return reason_; }

 private:
  std::string path_;
  std::size_t line_ = 0;
  std::string reason_;
};

/// A configuration value outside its valid range; `field` names the key (e.g. "voxel_size").
class ConfigError : public std::invalid_argument {
 public:
  ConfigError(std::string field, const std::string& message);
  [[nodiscard]] const std::string& field() const noexcept { return field_; }
  /// The message without the `field: ` prefix.
  [[nodiscard]] const std::string& reason() const noexcept { return reason_; }

 private:
  std::string field_;
  std::string reason_;
};

}  // namespace liotrack
