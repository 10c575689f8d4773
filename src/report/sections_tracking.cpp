// Sections of the object side: the index map and MOT tables (seed 000, Sec. IV-B, Table III) and
// the camera-LiDAR obstacle tracker's trajectories and width/length series (seed 001, Figs. 8-12).
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "html.hpp"
#include "sections.hpp"
#include "viewer_data.hpp"

namespace liotrack::report::detail {
namespace {

using nlohmann::json;

struct MinMeanMax {
  double min = kNaN, mean = kNaN, max = kNaN;
};

/// Of the finite values; NaN when there is none.
MinMeanMax min_mean_max(const std::vector<double>& v) {
  MinMeanMax s;
  double sum = 0.0;
  std::size_t n = 0;
  for (const double x : v) {
    if (!std::isfinite(x)) continue;
    s.min = n == 0 ? x : std::min(s.min, x);
    s.max = n == 0 ? x : std::max(s.max, x);
    sum += x;
    ++n;
  }
  if (n > 0) s.mean = sum / static_cast<double>(n);
  return s;
}

json mmm_json(const MinMeanMax& s) { return {{"min", s.min}, {"mean", s.mean}, {"max", s.max}}; }

std::string metrics_table(const MetricsTable& t, json& out) {
  std::vector<FlatMetrics> flat;
  std::vector<std::string> header{"metric"};
  json rows = json::array();
  for (const auto& r : t.rows) {
    flat.push_back(r.metrics);
    header.push_back(r.name);
    rows.push_back({{"name", r.name}, {"metrics", flat_json(r.metrics)}});
  }
  std::vector<std::vector<std::string>> cells;
  for (const auto& name : metric_names(flat, t.only)) {
    std::vector<std::string> row{name};
    for (const auto& m : flat) row.push_back(format_number(find_metric(m, name)));
    cells.push_back(std::move(row));
  }
  out = {{"caption", t.caption}, {"rows", rows}};
  return html_table(t.caption, header, cells);
}

}  // namespace

std::string tracking_section(SectionContext& ctx, const IndexMap& im) {
  const TrackingData& d = ctx.report.tracking;
  json& j = ctx.summary["tracking"];
  j = json::object();
  std::string h;
  if (!d.tracks.empty()) {
    std::vector<Vec2> ego;
    if (const auto& est = ctx.report.trajectory.estimate) {
      for (const auto& p : *est) ego.push_back(p.T_world_body.translation().head<2>());
    }
    std::size_t boxes = 0;
    std::map<int, std::map<ObjectClass, std::size_t>> classes;
    for (const auto& frame : d.tracks) {
      boxes += frame.size();
      for (const auto& o : frame) ++classes[o.id][o.cls];
    }
    h += "<div class=\"figs\">\n" +
         ctx.figure(index_map_figure(im, ego), "index_map",
                    "Index map: the centre of every tracked box over the sequence in its id's colour, the id "
                    "written where each run of consecutive frames starts (a repeated id = a fragmented track, "
                    "two colours on one path = an id switch)") +
         "</div>\n";
    h += "<p>" + format_number(double(d.tracks.size())) + " frames, " + format_number(double(im.tracks.size())) +
         " track ids, " + format_number(double(boxes)) + " track boxes.</p>\n";
    if (im.skipped > 0) {
      ctx.add_note(std::to_string(im.skipped) +
                   " track boxes without id or with a non-finite centre were left out of the index map.");
    }
    json ids = json::array(), entries = json::array();
    std::string table = "<details><summary>Track ids (" + std::to_string(im.tracks.size()) +
                        ")</summary>\n<table><thead><tr><th>id</th><th>class</th><th>first frame</th><th>last "
                        "frame</th><th>frames</th><th>runs</th></tr></thead><tbody>\n";
    for (const IndexMapTrack& t : im.tracks) {
      const auto& counts = classes[t.id];
      const auto best = std::max_element(counts.begin(), counts.end(),
                                         [](const auto& a, const auto& b) { return a.second < b.second; });
      const std::string cls(best == counts.end() ? "Unknown" : to_string(best->first));
      ids.push_back(t.id);
      entries.push_back({{"id", t.id}, {"color", hex(t.color)}, {"class", cls}, {"points", t.points.size()},
                         {"runs", t.run_starts.size()}, {"first_frame", t.frames.front()},
                         {"last_frame", t.frames.back()}});
      table += "<tr><td><span class=\"swatch\" style=\"background:" + hex(t.color) + "\"></span>" +
               std::to_string(t.id) + "</td><td>" + escape(cls) + "</td><td class=\"num\">" +
               std::to_string(t.frames.front()) + "</td><td class=\"num\">" + std::to_string(t.frames.back()) +
               "</td><td class=\"num\">" + std::to_string(t.points.size()) + "</td><td class=\"num\">" +
               std::to_string(t.run_starts.size()) + "</td></tr>\n";
    }
    h += table + "</tbody></table></details>\n";
    j["frames"] = d.tracks.size();
    j["track_boxes"] = boxes;
    j["ids"] = ids;
    j["index_map"] = entries;
    j["skipped_boxes"] = im.skipped;
  }
  json tables = json::array();
  for (const MetricsTable& t : d.tables) {
    json tj;
    h += metrics_table(t, tj);
    tables.push_back(tj);
  }
  j["tables"] = tables;
  return h;
}

std::string obstacle_section(SectionContext& ctx) {
  const ObstacleData& d = ctx.report.obstacles;
  json& j = ctx.summary["obstacles"];
  j = {{"frame", d.frame}, {"platform_poses", d.platform.size()}};
  double t0 = std::numeric_limits<double>::infinity();
  for (const auto& p : d.platform) t0 = std::isfinite(p.t) ? std::min(t0, p.t) : t0;
  for (const auto& o : d.obstacles) {
    for (const auto& s : o.samples) t0 = std::isfinite(s.t) ? std::min(t0, s.t) : t0;
  }
  if (!std::isfinite(t0)) t0 = 0.0;
  std::vector<int> ids;
  for (const auto& o : d.obstacles) ids.push_back(o.id);
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  const auto colors = id_colors(ids);
  const bool legend = d.obstacles.size() <= 12;

  Figure top("Obstacle and platform trajectories", "x [m] (" + d.frame + ")", "y [m] (" + d.frame + ")");
  top.set_equal_aspect(true);
  Figure width("Obstacle width over time", "t - t0 [s]", "width [m]");
  Figure length("Obstacle length over time", "t - t0 [s]", "length [m]");
  width.set_legend(legend);
  length.set_legend(legend);
  if (!d.platform.empty()) {
    LineSeries p{.color = Color::gray(0.1), .width = 2.0, .label = "platform"};
    for (const auto& s : d.platform) p.xy.emplace_back(s.x, s.y);
    top.add(std::move(p));
  }
  json obstacles = json::array();
  std::vector<std::vector<std::string>> rows;
  for (const auto& o : d.obstacles) {
    const Color c = colors.at(o.id);
    const std::string name = "obstacle " + std::to_string(o.id);
    LineSeries path{.color = c, .width = 1.5, .label = legend ? name : ""};
    ScatterSeries dots{.color = c, .size = 3.5, .circles = true};
    LineSeries w{.color = c, .width = 1.5, .label = legend ? name : ""};
    LineSeries l{.color = c, .width = 1.5, .label = legend ? name : ""};
    std::vector<double> ws, ls;
    for (const auto& s : o.samples) {
      path.xy.emplace_back(s.x, s.y);
      dots.xy.emplace_back(s.x, s.y);
      w.xy.emplace_back(s.t - t0, s.width);
      l.xy.emplace_back(s.t - t0, s.length);
      ws.push_back(s.width);
      ls.push_back(s.length);
    }
    for (const auto& p : path.xy) {
      if (p.allFinite()) {
        top.add(TextLabel{.at = p, .text = std::to_string(o.id), .color = c});
        break;
      }
    }
    top.add(std::move(path));
    top.add(std::move(dots));
    width.add(std::move(w));
    length.add(std::move(l));
    const MinMeanMax wm = min_mean_max(ws), lm = min_mean_max(ls);
    const double tf = o.samples.empty() ? kNaN : o.samples.front().t;
    const double tl = o.samples.empty() ? kNaN : o.samples.back().t;
    obstacles.push_back({{"id", o.id}, {"color", hex(c)}, {"samples", o.samples.size()}, {"t_first", tf},
                         {"t_last", tl}, {"width", mmm_json(wm)}, {"length", mmm_json(lm)}});
    rows.push_back({std::to_string(o.id), format_number(double(o.samples.size())), format_number(tf - t0),
                    format_number(tl - t0), format_number(wm.min), format_number(wm.mean), format_number(wm.max),
                    format_number(lm.min), format_number(lm.mean), format_number(lm.max)});
  }
  j["t0"] = t0;
  j["obstacles"] = obstacles;
  std::string h = "<div class=\"figs\">\n";
  h += ctx.figure(top, "obstacle_trajectories",
                  "Obstacle and platform trajectories in the " + d.frame + " frame (seed 001, Figs. 8-9)");
  if (!d.obstacles.empty()) {
    h += ctx.figure(width, "obstacle_width", "Width of each obstacle over time (seed 001, Fig. 11)", 0.6);
    h += ctx.figure(length, "obstacle_length", "Length of each obstacle over time (seed 001, Fig. 12)", 0.6);
  }
  h += "</div>\n";
  h += "<p class=\"muted\">t0 = " + format_number(t0) + " s; " + format_number(double(d.platform.size())) +
       " platform poses.</p>\n";
  if (!rows.empty()) {
    h += html_table("Obstacles (t relative to t0)",
                    {"id", "samples", "first t [s]", "last t [s]", "width min [m]", "width mean [m]", "width max [m]",
                     "length min [m]", "length mean [m]", "length max [m]"},
                    rows);
  }
  return h;
}

}  // namespace liotrack::report::detail
