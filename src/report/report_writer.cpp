#include "liotrack/report/report_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "html.hpp"
#include "liotrack/report/index_map.hpp"
#include "sections.hpp"
#include "viewer_data.hpp"

#ifndef LIOTRACK_VIEWER_BUNDLE
#define LIOTRACK_VIEWER_BUNDLE ""
#endif

namespace liotrack::report {

std::string default_viewer_script() { return LIOTRACK_VIEWER_BUNDLE; }

void ReportConfig::validate() const {
  require(std::isfinite(viewer_voxel) && viewer_voxel > 0.0, "viewer_voxel", "must be > 0");
  require(viewer_max_points >= 1, "viewer_max_points", "must be >= 1");
  require(figure_max_points >= 1, "figure_max_points", "must be >= 1");
  require(figure_width >= 200 && figure_width <= 8000, "figure_width", "must be in [200, 8000] px");
  require(figure_height >= 150 && figure_height <= 8000, "figure_height", "must be in [150, 8000] px");
}

std::string format_number(double v) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  const double a = std::fabs(v);
  if (v == std::round(v) && a < 1e15) {
    std::snprintf(buf, sizeof(buf), "%.0f", v == 0.0 ? 0.0 : v);
  } else if (a >= 1e4) {
    std::snprintf(buf, sizeof(buf), "%.1f", v);
  } else if (a >= 1e-4) {
    std::snprintf(buf, sizeof(buf), "%.4g", v);
  } else {
    std::snprintf(buf, sizeof(buf), "%.3e", v);
  }
  return buf;
}

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace detail;

constexpr const char* kStyle = R"css(
body{font:14px/1.45 system-ui,-apple-system,"Segoe UI",sans-serif;color:#1d1f23;margin:0;background:#f6f7f9}
header{background:#1d2530;color:#fff;padding:18px 28px}
header h1{margin:0 0 4px;font-size:22px}
header .meta{color:#b9c3cf;font-size:13px}
header a{color:#9fd0ff}
nav{background:#fff;border-bottom:1px solid #dde1e6;padding:8px 28px;position:sticky;top:0;z-index:1}
nav a{margin-right:16px;color:#1f5fa8;text-decoration:none}
main{padding:8px 28px 40px;max-width:1900px}
section{background:#fff;border:1px solid #dde1e6;border-radius:6px;padding:10px 20px 16px;margin:18px 0}
h2{font-size:18px;margin:8px 0 10px}
h3{font-size:15px;margin:14px 0 6px}
.figs{display:grid;grid-template-columns:repeat(auto-fill,minmax(560px,1fr));gap:14px;align-items:start}
figure{margin:0;max-width:900px}
figure img{width:100%;height:auto;border:1px solid #e3e6ea}
figcaption{font-size:12px;color:#555;margin-top:2px}
table{border-collapse:collapse;margin:8px 0 14px;font-size:13px}
caption{text-align:left;font-weight:600;padding:4px 0}
th,td{border:1px solid #dde1e6;padding:3px 8px}
th{background:#f0f2f5;text-align:left}
td.num{text-align:right;font-variant-numeric:tabular-nums}
pre{background:#f3f4f6;border:1px solid #e1e4e8;padding:10px;overflow:auto;max-height:480px;font-size:12px}
.swatch{display:inline-block;width:11px;height:11px;border-radius:2px;margin-right:6px;vertical-align:-1px}
.note{background:#fff8e1;border-left:4px solid #f0b400;padding:6px 10px;margin:6px 0}
.muted{color:#666}
)css";

void validate_report(const RunReport& r) {
  const auto& tr = r.tracking;
  if (!tr.frame_times.empty() && tr.frame_times.size() != tr.tracks.size()) {
    throw std::invalid_argument("tracking.frame_times: " + std::to_string(tr.frame_times.size()) +
                                " times for " + std::to_string(tr.tracks.size()) + " frames");
  }
  for (std::size_t i = 0; i < tr.frame_times.size(); ++i) {
    if (!std::isfinite(tr.frame_times[i]) || (i > 0 && !(tr.frame_times[i] >= tr.frame_times[i - 1]))) {
      throw std::invalid_argument("tracking.frame_times[" + std::to_string(i) +
                                  "]: times must be finite and non-decreasing");
    }
  }
  for (std::size_t t = 0; t < r.tables.size(); ++t) {
    for (std::size_t i = 0; i < r.tables[t].rows.size(); ++i) {
      if (r.tables[t].rows[i].size() != r.tables[t].header.size()) {
        throw std::invalid_argument("tables[" + std::to_string(t) + "].rows[" + std::to_string(i) + "]: " +
                                    std::to_string(r.tables[t].rows[i].size()) + " cells, the header has " +
                                    std::to_string(r.tables[t].header.size()));
      }
    }
  }
  for (std::size_t t = 0; t < tr.tables.size(); ++t) {
    std::set<std::string> names;
    for (const auto& row : tr.tables[t].rows) {
      if (!names.insert(row.name).second) {
        throw std::invalid_argument("tracking.tables[" + std::to_string(t) + "]: row name '" + row.name +
                                    "' appears twice");
      }
    }
  }
}

void create_folder(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw std::runtime_error(dir.string() + ": cannot create the folder" + (ec ? ": " + ec.message() : ""));
  }
}

std::string section_html(const char* id, const char* heading, const std::string& body) {
  return std::string("<section id=\"") + id + "\">\n<h2>" + heading + "</h2>\n" + body + "</section>\n";
}

/// The viewer files; returns the HTML of the viewer section.
std::string write_viewer(SectionContext& ctx, const std::map<int, Color>& track_colors) {
  const RunReport& r = ctx.report;
  json& j = ctx.summary["viewer"];
  const fs::path script(ctx.config.viewer_script);
  std::string reason;
  if (ctx.config.viewer_script.empty()) {
    reason = "this build has no bundled viewer script (npm was not available when liotrack was built; "
             "install Node.js and npm and run scripts/setup_viewer.sh)";
  } else if (!fs::is_regular_file(script)) {
    reason = "the viewer script " + script.string() + " does not exist (run scripts/setup_viewer.sh)";
  }
  if (!reason.empty()) {
    for (const char* f : {"viewer.html", "viewer_data.js", "liotrack_viewer.js"}) {
      std::error_code ec;
      fs::remove(ctx.dir / f, ec);  // a stale viewer of an earlier report would mislead
    }
    warn(ctx.warnings, "report: no 3D viewer: " + reason);
    j = {{"included", false}, {"reason", reason}};
    return "<p class=\"note\">The 3D viewer is not included: " + escape(reason) + ".</p>\n";
  }
  ViewerDataStats stats;
  write_file(ctx.dir / "viewer_data.js", viewer_data_js(r, track_colors, ctx.config, stats));
  write_file(ctx.dir / "viewer.html", viewer_html(r.title));
  std::error_code ec;
  fs::copy_file(script, ctx.dir / "liotrack_viewer.js", fs::copy_options::overwrite_existing, ec);
  if (ec) {
    throw std::runtime_error((ctx.dir / "liotrack_viewer.js").string() + ": cannot copy the viewer script from " +
                             script.string() + ": " + ec.message());
  }
  if (stats.skipped_boxes > 0) {
    ctx.add_note(std::to_string(stats.skipped_boxes) +
                 " track boxes without id or with non-finite values were left out of the 3D viewer.");
  }
  if (stats.skipped_points > 0) {
    ctx.add_note(std::to_string(stats.skipped_points) +
                 " trajectory poses with a non-finite position were left out of the 3D viewer.");
  }
  j = {{"included", true}, {"map_points", stats.map_points}, {"frames", stats.frames}, {"boxes", stats.boxes},
       {"skipped_boxes", stats.skipped_boxes}, {"skipped_poses", stats.skipped_points}};
  return "<p><a href=\"viewer.html\"><b>Open the 3D viewer</b></a>: the map (" + format_number(double(stats.map_points)) +
         " points after voxel decimation), the ego trajectory and the tracked boxes with their ids over " +
         format_number(double(stats.frames)) +
         " frames, with a time slider. Drag to orbit, right-drag to pan, scroll to zoom.</p>\n";
}

}  // namespace

void write_report(const RunReport& r, const std::filesystem::path& dir, const ReportConfig& config,
                  const WarningSink& warnings) {
  config.validate();
  validate_report(r);
  create_folder(dir);
  create_folder(dir / "img");

  SectionContext ctx{r, config, warnings, dir};
  ctx.summary["title"] = r.title;
  ctx.summary["version"] = r.version;
  ctx.summary["command_line"] = r.command_line;
  ctx.summary["config_yaml"] = r.config_yaml;

  const IndexMap index_map = build_index_map(r.tracking.tracks);
  std::map<int, Color> track_colors;
  for (const auto& t : index_map.tracks) track_colors.emplace(t.id, t.color);

  struct Part {
    const char* id;
    const char* heading;
    std::string body;
  };
  std::vector<Part> parts;
  if (!r.trajectory.empty()) parts.push_back({"trajectory", "Trajectory", trajectory_section(ctx)});
  if (!r.tracking.empty()) parts.push_back({"tracking", "Tracking", tracking_section(ctx, index_map)});
  if (!r.map.empty()) parts.push_back({"map", "Static map and map cleaning", map_section(ctx)});
  if (!r.obstacles.empty()) parts.push_back({"obstacles", "Obstacles (camera-LiDAR)", obstacle_section(ctx)});
  if (!r.timing.empty()) parts.push_back({"timing", "Timing per stage", timing_section(ctx)});
  if (r.peak_memory_bytes) parts.push_back({"memory", "Memory", memory_section(ctx)});
  if (!r.tables.empty()) parts.push_back({"tables", "Tables", tables_section(ctx)});
  if (has_viewer_content(r)) parts.push_back({"viewer", "3D viewer", write_viewer(ctx, track_colors)});
  parts.push_back({"provenance", "How this report was made", provenance_section(ctx)});

  json sections = json::array();
  for (const auto& p : parts) sections.push_back(p.id);
  ctx.summary["sections"] = sections;
  std::vector<std::string> notes = r.notes;
  notes.insert(notes.end(), ctx.notes.begin(), ctx.notes.end());
  ctx.summary["notes"] = notes;
  ctx.summary["images"] = ctx.images;
  write_file(dir / "summary.json", ctx.summary.dump(2, ' ', false, json::error_handler_t::replace) + "\n");

  std::string html = "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
                     "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>" +
                     escape(r.title) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n<header><h1>" +
                     escape(r.title) + "</h1><div class=\"meta\">liotrack " +
                     escape(r.version.empty() ? "(version unknown)" : r.version);
  if (std::find_if(parts.begin(), parts.end(), [](const Part& p) { return std::string(p.id) == "viewer"; }) !=
          parts.end() &&
      ctx.summary["viewer"].value("included", false)) {
    html += " &middot; <a href=\"viewer.html\">3D viewer</a>";
  }
  html += " &middot; <a href=\"summary.json\">summary.json</a></div></header>\n<nav>";
  for (const auto& p : parts) html += std::string("<a href=\"#") + p.id + "\">" + p.heading + "</a>";
  html += "</nav>\n<main>\n";
  if (!notes.empty()) {
    html += "<section id=\"notes\">\n<h2>Notes</h2>\n";
    for (const auto& n : notes) html += "<p class=\"note\">" + escape(n) + "</p>\n";
    html += "</section>\n";
  }
  for (const auto& p : parts) html += section_html(p.id, p.heading, p.body);
  html += "</main>\n</body>\n</html>\n";
  write_file(dir / "index.html", html);
}

}  // namespace liotrack::report
