#include "html.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>

namespace liotrack::report::detail {

std::string escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string html_table(std::string_view caption, const std::vector<std::string>& header,
                       const std::vector<std::vector<std::string>>& rows, std::size_t numeric_from) {
  std::string s = "<table>";
  if (!caption.empty()) s += "<caption>" + escape(caption) + "</caption>";
  s += "<thead><tr>";
  for (const auto& h : header) s += "<th>" + escape(h) + "</th>";
  s += "</tr></thead><tbody>\n";
  for (const auto& row : rows) {
    s += "<tr>";
    for (std::size_t i = 0; i < row.size(); ++i) {
      s += i >= numeric_from ? "<td class=\"num\">" : "<td>";
      s += escape(row[i]) + "</td>";
    }
    s += "</tr>\n";
  }
  s += "</tbody></table>\n";
  return s;
}

std::string html_figure(std::string_view png, std::string_view svg, std::string_view caption) {
  std::string s = "<figure>";
  const std::string img = "<img src=\"" + escape(png) + "\" alt=\"" + escape(caption) + "\">";
  s += svg.empty() ? img : "<a href=\"" + escape(svg) + "\">" + img + "</a>";
  s += "<figcaption>" + escape(caption) + "</figcaption></figure>\n";
  return s;
}

void write_file(const std::filesystem::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (out) out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (out) out.close();
  if (!out) throw std::runtime_error(path.string() + ": cannot write the file");
}

std::vector<std::string> metric_names(const std::vector<FlatMetrics>& rows,
                                      const std::vector<std::string>& only) {
  if (!only.empty()) return only;
  std::vector<std::string> names;
  for (const auto& row : rows) {
    for (const auto& nv : row) {
      bool seen = false;
      for (const auto& n : names) seen = seen || n == nv.name;
      if (!seen) names.push_back(nv.name);
    }
  }
  return names;
}

double find_metric(const FlatMetrics& m, std::string_view name) {
  for (const auto& nv : m) {
    if (nv.name == name) return nv.value;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace liotrack::report::detail
