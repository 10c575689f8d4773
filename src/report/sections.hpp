#pragma once
// Private: the sections of index.html. Each writes its figures into img/, fills its part of
// summary.json and returns its HTML body. Not installed; only src/report/*.cpp use it.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "liotrack/report/figure.hpp"
#include "liotrack/report/index_map.hpp"
#include "liotrack/report/report_writer.hpp"

namespace liotrack::report::detail {

struct SectionContext {
  const RunReport& report;
  const ReportConfig& config;
  const WarningSink& warnings;
  std::filesystem::path dir;
  nlohmann::json summary = nlohmann::json::object();
  std::vector<std::string> images{};  ///< relative paths, PNG and SVG
  std::vector<std::string> notes{};   ///< documented skips, shown at the top

  /// Saves img/<name>.png (and .svg) and returns the HTML <figure>; `height_scale` shortens
  /// time series (0.6) against top views (1).
  std::string figure(const Figure& fig, const std::string& name, const std::string& caption,
                     double height_scale = 1.0);
  void add_note(const std::string& note);
};

/// {"name": value, ...} of flat metrics (NaN written as null).
nlohmann::json flat_json(const FlatMetrics& m);
/// A two-column table of flat metrics.
std::string flat_table(const std::string& caption, const FlatMetrics& m);

std::string trajectory_section(SectionContext& ctx);
std::string tracking_section(SectionContext& ctx, const IndexMap& index_map);
std::string map_section(SectionContext& ctx);
std::string obstacle_section(SectionContext& ctx);
std::string timing_section(SectionContext& ctx);
std::string memory_section(SectionContext& ctx);
std::string tables_section(SectionContext& ctx);
std::string provenance_section(SectionContext& ctx);

}  // namespace liotrack::report::detail
