#pragma once
// Warnings without printing: a component that skips bad input (a documented skip) reports it
// through a WarningSink the caller supplies; the CLI routes it to its log. A null sink drops
// the warning.

#include <functional>
#include <string>

namespace liotrack {

using WarningSink = std::function<void(const std::string&)>;

inline void warn(const WarningSink& sink, const std::string& message) {
  if (sink) sink(message);
}

}  // namespace liotrack
