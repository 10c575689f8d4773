#pragma once
// Private helpers of the report module: HTML escaping, the number format of every table, and
// writing files with errors that name the path. Not installed; only src/report/*.cpp use it.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "liotrack/eval/flat_metrics.hpp"

namespace liotrack::report::detail {

/// Text with &, <, >, " and ' replaced by entities.
std::string escape(std::string_view text);

/// An HTML table: <table> with an optional caption, a header row and body rows. Cells are
/// escaped; `numeric_from` = index of the first right-aligned column (numbers).
std::string html_table(std::string_view caption, const std::vector<std::string>& header,
                       const std::vector<std::vector<std::string>>& rows, std::size_t numeric_from = 1);

/// <figure> with the PNG (linking to the SVG when there is one) and its caption.
std::string html_figure(std::string_view png, std::string_view svg, std::string_view caption);

/// Writes `bytes` to `path`; std::runtime_error "<path>: cannot write the file" on failure.
void write_file(const std::filesystem::path& path, std::string_view bytes);

/// Metric names of `rows` in first-seen order, restricted to `only` (in its order) if given.
std::vector<std::string> metric_names(const std::vector<FlatMetrics>& rows,
                                      const std::vector<std::string>& only);

/// The value of `name` in `m`, NaN when absent.
double find_metric(const FlatMetrics& m, std::string_view name);

}  // namespace liotrack::report::detail
