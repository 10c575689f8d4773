#include "table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace liotrack::cli {

namespace {
bool looks_numeric(const std::string& s) {
  return !s.empty() && (std::isdigit(static_cast<unsigned char>(s[0])) || s[0] == '-' || s[0] == '+');
}
}  // namespace

std::string TextTable::render() const {
  std::vector<std::size_t> width(header.size(), 0);
  for (std::size_t c = 0; c < header.size(); ++c) width[c] = header[c].size();
  for (const auto& r : rows)
    for (std::size_t c = 0; c < r.size() && c < width.size(); ++c) width[c] = std::max(width[c], r[c].size());
  std::string out;
  const auto cell = [&](const std::string& s, std::size_t c, bool right) {
    const std::string pad(width[c] - std::min(width[c], s.size()), ' ');
    out += right ? pad + s : s + pad;
    out += c + 1 < width.size() ? "  " : "";
  };
  for (std::size_t c = 0; c < header.size(); ++c) cell(header[c], c, c > 0);
  out += '\n';
  for (std::size_t c = 0; c < header.size(); ++c) {
    out += std::string(width[c], '-');
    out += c + 1 < width.size() ? "  " : "";
  }
  out += '\n';
  for (const auto& r : rows) {
    for (std::size_t c = 0; c < header.size(); ++c) {
      const std::string s = c < r.size() ? r[c] : "";
      cell(s, c, c > 0 && looks_numeric(s));
    }
    out += '\n';
  }
  return out;
}

std::string fmt_num(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

std::string fmt_pct(double v, int digits) { return std::isfinite(v) ? fmt_num(100.0 * v, digits) : "-"; }

}  // namespace liotrack::cli
