#pragma once
// Plain-text tables for the terminal.

#include <string>
#include <vector>

namespace liotrack::cli {

struct TextTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  /// Columns aligned, numbers right-aligned, a rule under the header.
  [[nodiscard]] std::string render() const;
};

/// A number with `digits` decimals, "-" for NaN.
std::string fmt_num(double v, int digits = 3);
/// A percentage (value in [0, 1] shown as 0..100) with `digits` decimals, "-" for NaN.
std::string fmt_pct(double v, int digits = 2);

}  // namespace liotrack::cli
