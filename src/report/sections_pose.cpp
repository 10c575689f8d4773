// Sections of the ego side of a run: trajectory (seed 000, Sec. IV-A, APE/RPE), the static map
// before/after map cleaning (Sec. III-C, Fig. 4), timing, memory, free tables, provenance.
#include <algorithm>
#include <cmath>
#include <limits>

#include "html.hpp"
#include "sections.hpp"
#include "viewer_data.hpp"

namespace liotrack::report::detail {
namespace {

using nlohmann::json;

std::vector<Vec2> xy_of(const Trajectory& t) {
  std::vector<Vec2> xy;
  xy.reserve(t.size());
  for (const auto& p : t) xy.push_back(p.T_world_body.translation().head<2>());
  return xy;
}

json trajectory_json(const Trajectory& t) {
  return {{"poses", t.size()},
          {"duration_s", t.empty() ? kNaN : t.poses().back().t - t.poses().front().t},
          {"path_length_m", t.path_length()}};
}

std::vector<std::string> stats_row(const std::string& name, const ErrorStats& s) {
  return {name, format_number(s.rmse), format_number(s.mean), format_number(s.median), format_number(s.std),
          format_number(s.min), format_number(s.max), format_number(static_cast<double>(s.count))};
}

/// Series of (t - t0, error) for the error-over-time plots.
std::vector<Vec2> over_time(const std::vector<double>& stamps, const std::vector<double>& errors) {
  std::vector<Vec2> xy;
  const std::size_t n = std::min(stamps.size(), errors.size());
  for (std::size_t i = 0; i < n; ++i) xy.emplace_back(stamps[i] - stamps[0], errors[i]);
  return xy;
}

}  // namespace

std::string SectionContext::figure(const Figure& fig, const std::string& name, const std::string& caption,
                                  double height_scale) {
  const int height = std::max(150, static_cast<int>(std::lround(height_scale * config.figure_height)));
  const std::string png = "img/" + name + ".png";
  fig.save(dir / png, config.figure_width, height);
  images.push_back(png);
  std::string svg;
  if (config.svg) {
    svg = "img/" + name + ".svg";
    fig.save(dir / svg, config.figure_width, height);
    images.push_back(svg);
  }
  return html_figure(png, svg, caption);
}

void SectionContext::add_note(const std::string& note) {
  notes.push_back(note);
  warn(warnings, "report: " + note);
}

json flat_json(const FlatMetrics& m) {
  json j = json::object();
  for (const auto& nv : m) j[nv.name] = nv.value;
  return j;
}

std::string flat_table(const std::string& caption, const FlatMetrics& m) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& nv : m) rows.push_back({nv.name, format_number(nv.value)});
  return html_table(caption, {"metric", "value"}, rows);
}

std::string trajectory_section(SectionContext& ctx) {
  const TrajectoryData& d = ctx.report.trajectory;
  json& j = ctx.summary["trajectory"];
  j = json::object();
  std::string h = "<div class=\"figs\">\n";
  if ((d.estimate && !d.estimate->empty()) || (d.ground_truth && !d.ground_truth->empty())) {
    Figure f("Trajectory, top view", "x [m]", "y [m]");
    f.set_equal_aspect(true);
    std::optional<Vec2> start;
    if (d.ground_truth && !d.ground_truth->empty()) {
      f.add(LineSeries{.xy = xy_of(*d.ground_truth), .color = Color::gray(0.1), .width = 2.0, .dashed = true,
                       .label = "ground truth"});
      start = xy_of(*d.ground_truth).front();
    }
    if (d.estimate && !d.estimate->empty()) {
      f.add(LineSeries{.xy = xy_of(*d.estimate), .color = Color::categorical(0), .width = 2.0, .label = "estimate"});
      start = xy_of(*d.estimate).front();
    }
    f.add(ScatterSeries{.xy = {*start}, .color = Color::categorical(2), .size = 9.0, .circles = true, .label = "start"});
    h += ctx.figure(f, "trajectory_top", "Ego trajectory against ground truth (top view, world frame)");
  }
  if (d.ape && !d.ape->stamps.empty()) {
    Figure ft("APE translation over time", "t - t0 [s]", "translation error [m]");
    ft.set_legend(false);
    ft.add(LineSeries{.xy = over_time(d.ape->stamps, d.ape->translation_errors), .color = Color::categorical(3)});
    h += ctx.figure(ft, "ape_translation", "Absolute translation error per pose over time", 0.6);
    Figure fr("APE rotation over time", "t - t0 [s]", "rotation error [deg]");
    fr.set_legend(false);
    fr.add(LineSeries{.xy = over_time(d.ape->stamps, d.ape->rotation_errors), .color = Color::categorical(4)});
    std::string rot_caption = "Absolute rotation error per pose over time";
    if (!d.ape->alignment.rotation_determined) {
      const Vec3& e = d.ape->alignment.reference_extent;
      rot_caption += ". The reference is nearly straight (extents " + format_number(e[0]) + " / " + format_number(e[1]) +
                     " m): the alignment's roll about it is fitted to noise and dominates these errors; metrics.json's "
                     "ape_origin.rotation_deg (anchored at the first pose) is the estimate's own";
    }
    h += ctx.figure(fr, "ape_rotation", rot_caption, 0.6);
  }
  h += "</div>\n";

  std::vector<std::vector<std::string>> trows;
  for (const auto& [name, key, traj] : {std::tuple{"estimate", "estimate", &d.estimate},
                                        std::tuple{"ground truth", "ground_truth", &d.ground_truth}}) {
    if (!*traj) continue;
    const json tj = trajectory_json(**traj);
    j[key] = tj;
    trows.push_back({name, format_number(tj["poses"].get<double>()),
                     format_number(tj["duration_s"].is_number() ? tj["duration_s"].get<double>() : kNaN),
                     format_number(tj["path_length_m"].get<double>())});
  }
  if (!trows.empty()) h += html_table("Trajectories", {"", "poses", "duration [s]", "path length [m]"}, trows);

  std::vector<std::vector<std::string>> erows;
  const auto pairs_line = [](const char* what, std::size_t pairs, std::size_t ur, std::size_t ue) {
    return std::string(what) + ": " + format_number(double(pairs)) + " pairs, " + format_number(double(ur)) +
           " reference and " + format_number(double(ue)) + " estimated poses unmatched. ";
  };
  std::string pairs_text;
  if (d.ape) {
    FlatMetrics m;
    flatten(*d.ape, "", m);
    j["ape"] = flat_json(m);
    erows.push_back(stats_row("APE translation [m]", d.ape->translation));
    erows.push_back(stats_row("APE rotation [deg]", d.ape->rotation));
    pairs_text += pairs_line("APE", d.ape->translation.count, d.ape->unmatched_ref, d.ape->unmatched_est);
  }
  if (d.rpe) {
    FlatMetrics m;
    flatten(*d.rpe, "", m);
    j["rpe"] = flat_json(m);
    erows.push_back(stats_row("RPE translation [m]", d.rpe->translation));
    erows.push_back(stats_row("RPE rotation [deg]", d.rpe->rotation));
    pairs_text += pairs_line("RPE", d.rpe->pairs.size(), d.rpe->unmatched_ref, d.rpe->unmatched_est);
  }
  if (!erows.empty()) {
    h += html_table("Absolute and relative pose errors (evo's definitions, docs/metrics.md)",
                    {"", "RMSE", "mean", "median", "std", "min", "max", "count"}, erows);
    h += "<p class=\"muted\">" + escape(pairs_text) + "</p>\n";
  }
  if (d.kitti) {
    FlatMetrics m;
    flatten(*d.kitti, "", m);
    j["kitti"] = flat_json(m);
    std::vector<std::vector<std::string>> krows;
    for (const auto& l : d.kitti->per_length) {
      krows.push_back({format_number(l.length), format_number(double(l.count)), format_number(l.translation_percent),
                       format_number(l.rotation_deg_per_m)});
    }
    krows.push_back({"all", format_number(double(d.kitti->segments.size())),
                     format_number(d.kitti->translation_percent), format_number(d.kitti->rotation_deg_per_m)});
    h += html_table("KITTI odometry metric (path length " + format_number(d.kitti->path_length) + " m)",
                    {"length [m]", "segments", "translation [%]", "rotation [deg/m]"}, krows, 0);
  }
  if (!d.metrics.empty()) {
    j["metrics"] = flat_json(d.metrics);
    h += flat_table("Further trajectory metrics", d.metrics);
  }
  return h;
}

std::string map_section(SectionContext& ctx) {
  const MapData& d = ctx.report.map;
  json& j = ctx.summary["map"];
  j = json::object();
  std::string h;
  // Shared axes (like the paper's side-by-side Fig. 4) and a shared height scale.
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const PointCloud* c : {d.before ? &*d.before : nullptr, d.after ? &*d.after : nullptr}) {
    if (c == nullptr) continue;
    for (const Vec3& p : c->points) {
      if (!p.allFinite()) continue;
      x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x()), y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
    }
  }
  const bool any = x1 >= x0;
  const double extent = any ? std::max({x1 - x0, y1 - y0, 1e-3}) : 1.0;
  const double cell = std::max(extent / std::max(1, ctx.config.figure_width - 90), 1e-3);  // m, ~1 px
  std::vector<double> heights;
  std::vector<std::pair<const char*, std::vector<std::size_t>>> picked;
  for (const auto& [key, c] : {std::pair{"before", &d.before}, std::pair{"after", &d.after}}) {
    if (!*c) continue;
    picked.emplace_back(key, decimate(**c, cell, ctx.config.figure_max_points, true));
    for (const std::size_t i : picked.back().second) heights.push_back((**c).points[i].z());
  }
  const double z_lo = heights.empty() ? 0.0 : quantile(heights, 0.02);
  const double z_hi = heights.empty() ? 1.0 : std::max(quantile(heights, 0.98), z_lo + 1e-6);

  std::vector<std::vector<std::string>> rows;
  h += "<div class=\"figs\">\n";
  for (const auto& [key, idx] : picked) {
    const bool before = std::string(key) == "before";
    const PointCloud& c = before ? *d.before : *d.after;
    Figure f(before ? "Map before cleaning" : "Map after cleaning (corridors, free space)", "x [m]", "y [m]");
    f.set_equal_aspect(true);
    if (any) {
      const double m = 0.03 * extent;
      f.set_x_range(x0 - m, x1 + m);
      f.set_y_range(y0 - m, y1 + m);
    }
    std::size_t dynamic = 0;
    if (c.has_label()) {
      ScatterSeries stat{.color = Color::gray(0.6), .size = 1.5, .label = "static points"};
      ScatterSeries dyn{.color = Color{0.84, 0.15, 0.16}, .size = 2.5, .label = "dynamic points (label > 0)"};
      for (const std::size_t i : idx) (c.label[i] > kStaticLabel ? dyn : stat).xy.push_back(c.points[i].head<2>());
      for (const std::int32_t l : c.label) dynamic += l > kStaticLabel ? 1 : 0;
      f.add(std::move(stat));
      f.add(std::move(dyn));
    } else {
      ScatterSeries s{.color = Color::viridis(0.5), .size = 1.5, .label = "coloured by height"};
      for (const std::size_t i : idx) {
        s.xy.push_back(c.points[i].head<2>());
        s.colors.push_back(Color::viridis((c.points[i].z() - z_lo) / (z_hi - z_lo)));
      }
      f.add(std::move(s));
    }
    h += ctx.figure(f, std::string("map_") + key,
                    std::string(before ? "Before" : "After") + " cleaning: " + format_number(double(c.size())) +
                        " points (" + format_number(double(idx.size())) + " drawn, one per " + format_number(cell) +
                        " m cell)" + (c.has_label() ? "" : "; colour: height " + format_number(z_lo) + " .. " +
                                                           format_number(z_hi) + " m"));
    json mj = {{"points", c.size()}, {"drawn_points", idx.size()}};
    std::vector<std::string> row{before ? "before filtering" : "after filtering", format_number(double(c.size()))};
    if (c.has_label()) {
      mj["dynamic_points"] = dynamic;
      row.push_back(format_number(double(dynamic)));
    } else {
      row.push_back("n/a");
    }
    j[key] = mj;
    rows.push_back(row);
  }
  h += "</div>\n";
  if (d.before && d.after) {
    const double removed = double(d.before->size()) - double(d.after->size());
    j["removed_points"] = removed;
    rows.push_back({"removed", format_number(removed), ""});
  }
  if (!rows.empty()) h += html_table("Map points", {"", "points", "dynamic-labelled points"}, rows);
  if (!d.metrics.empty()) {
    j["metrics"] = flat_json(d.metrics);
    h += flat_table("Map cleaning metrics", d.metrics);
  }
  return h;
}

std::string timing_section(SectionContext& ctx) {
  const TimingLog& log = ctx.report.timing;
  const TimingSummary s = summarize(log);
  Figure f("Time per stage per sweep", "frame", "time [ms]");
  for (std::size_t k = 0; k < log.stages().size(); ++k) {
    LineSeries l{.color = Color::categorical(static_cast<std::int64_t>(k)), .width = 1.2, .label = log.stages()[k]};
    for (std::size_t fr = 0; fr < log.frames(); ++fr) {
      if (!std::isnan(log.seconds(fr, k))) l.xy.emplace_back(double(fr), 1e3 * log.seconds(fr, k));
    }
    f.add(std::move(l));
  }
  LineSeries total{.color = Color::gray(0.1), .width = 2.0, .label = "total"};
  for (std::size_t fr = 0; fr < log.frames(); ++fr) total.xy.emplace_back(double(fr), 1e3 * log.frame_total(fr));
  f.add(std::move(total));
  std::string h = ctx.figure(f, "timing", "Wall-clock time of each stage in each sweep (a stage's line skips the frames where it did not run)", 0.7);

  json stages = json::array();
  std::vector<std::vector<std::string>> rows;
  const auto add = [&](const StageStats& st) {
    rows.push_back({st.name, format_number(double(st.count)), format_number(1e3 * st.median),
                    format_number(1e3 * st.p95), format_number(1e3 * st.mean), format_number(1e3 * st.max),
                    format_number(st.total)});
    return json{{"name", st.name}, {"count", st.count},  {"median_s", st.median}, {"p95_s", st.p95},
                {"mean_s", st.mean},  {"max_s", st.max}, {"total_s", st.total}};
  };
  for (const auto& st : s.stages) stages.push_back(add(st));
  const json total_j = add(s.per_frame);
  ctx.summary["timing"] = {{"frames", log.frames()}, {"stages", stages}, {"total", total_j}};
  h += html_table("Time per stage (p95: 95th percentile, linear interpolation)",
                  {"stage", "frames", "median [ms]", "p95 [ms]", "mean [ms]", "max [ms]", "total [s]"}, rows);
  return h;
}

std::string memory_section(SectionContext& ctx) {
  const auto bytes = static_cast<double>(*ctx.report.peak_memory_bytes);
  const double mib = bytes / (1024.0 * 1024.0);
  ctx.summary["memory"] = {{"peak_bytes", *ctx.report.peak_memory_bytes}, {"peak_mib", mib}};
  return "<p>Peak resident memory: <b>" + format_number(mib) + " MiB</b> (" + format_number(bytes) +
         " bytes).</p>\n";
}

std::string tables_section(SectionContext& ctx) {
  json tables = json::array();
  std::string h;
  for (const Table& t : ctx.report.tables) {
    h += html_table(t.caption, t.header, t.rows);
    tables.push_back({{"caption", t.caption}, {"header", t.header}, {"rows", t.rows}});
  }
  ctx.summary["tables"] = tables;
  return h;
}

std::string provenance_section(SectionContext& ctx) {
  const RunReport& r = ctx.report;
  std::string h = "<p>Version: <code>" + escape(r.version.empty() ? "unknown" : r.version) + "</code></p>\n";
  h += "<h3>Command line</h3>\n<pre>" + escape(r.command_line.empty() ? "(not given)" : r.command_line) + "</pre>\n";
  h += "<h3>Configuration</h3>\n<pre>" + escape(r.config_yaml.empty() ? "(not given)" : r.config_yaml) + "</pre>\n";
  return h;
}

}  // namespace liotrack::report::detail
