#include "liotrack/report/figure.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>

namespace liotrack::report {

Color Color::categorical(std::int64_t i) {
  // Tableau-20 order: strong colours first, then their light variants.
  static constexpr std::array<std::array<int, 3>, 20> kPalette{{
      {31, 119, 180}, {255, 127, 14}, {44, 160, 44},   {214, 39, 40},   {148, 103, 189},
      {140, 86, 75},  {227, 119, 194}, {127, 127, 127}, {188, 189, 34},  {23, 190, 207},
      {174, 199, 232}, {255, 187, 120}, {152, 223, 138}, {255, 152, 150}, {197, 176, 213},
      {196, 156, 148}, {247, 182, 210}, {199, 199, 199}, {219, 219, 141}, {158, 218, 229},
  }};
  const auto& c = kPalette[static_cast<std::size_t>(((i % 20) + 20) % 20)];
  return {c[0] / 255.0, c[1] / 255.0, c[2] / 255.0, 1.0};
}

Color Color::viridis(double t) {
  // Piecewise-linear through 9 samples of matplotlib's viridis.
  static constexpr std::array<std::array<double, 3>, 9> kMap{{
      {0.267, 0.005, 0.329}, {0.283, 0.141, 0.458}, {0.254, 0.265, 0.530},
      {0.207, 0.372, 0.553}, {0.164, 0.471, 0.558}, {0.128, 0.567, 0.551},
      {0.135, 0.659, 0.518}, {0.478, 0.821, 0.318}, {0.993, 0.906, 0.144},
  }};
  if (!std::isfinite(t)) t = 0.0;
  t = std::clamp(t, 0.0, 1.0) * (kMap.size() - 1);
  const auto i = std::min<std::size_t>(static_cast<std::size_t>(t), kMap.size() - 2);
  const double f = t - static_cast<double>(i);
  return {kMap[i][0] + f * (kMap[i + 1][0] - kMap[i][0]), kMap[i][1] + f * (kMap[i + 1][1] - kMap[i][1]),
          kMap[i][2] + f * (kMap[i + 1][2] - kMap[i][2]), 1.0};
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi) || target < 1) return ticks;
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  const double step = (norm < 1.5 ? 1.0 : norm < 3.5 ? 2.0 : norm < 7.5 ? 5.0 : 10.0) * mag;
  const auto i0 = static_cast<long long>(std::ceil(lo / step - 1e-9));
  const auto i1 = static_cast<long long>(std::floor(hi / step + 1e-9));
  for (long long i = i0; i <= i1; ++i) ticks.push_back(static_cast<double>(i) * step);
  return ticks;
}

Figure::Figure(std::string title, std::string x_label, std::string y_label)
    : title_(std::move(title)), x_label_(std::move(x_label)), y_label_(std::move(y_label)) {}

namespace {

constexpr double kLeft = 70.0;    // px margins around the plot area
constexpr double kRight = 20.0;
constexpr double kTop = 36.0;
constexpr double kBottom = 50.0;

struct Bounds {
  double x0 = std::numeric_limits<double>::infinity();
  double x1 = -std::numeric_limits<double>::infinity();
  double y0 = std::numeric_limits<double>::infinity();
  double y1 = -std::numeric_limits<double>::infinity();
  void add(const Vec2& p) {
    if (!p.allFinite()) return;
    x0 = std::min(x0, p.x());
    x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y());
    y1 = std::max(y1, p.y());
  }
  [[nodiscard]] bool valid() const { return x1 >= x0 && y1 >= y0; }
};

void set_color(cairo_t* cr, const Color& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

std::string format_tick(double v, double step) {
  char buf[32];
  const int decimals = step >= 1.0 ? 0 : std::min(6, static_cast<int>(std::ceil(-std::log10(step))));
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

}  // namespace

Eigen::Vector4d Figure::view_bounds(int width_px, int height_px) const {
  Bounds b;
  for (const auto& s : lines_)
    for (const auto& p : s.xy) b.add(p);
  for (const auto& s : scatters_)
    for (const auto& p : s.xy) b.add(p);
  for (const auto& s : polygons_)
    for (const auto& poly : s.polygons)
      for (const auto& p : poly) b.add(p);
  for (const auto& t : labels_) b.add(t.at);
  if (!b.valid()) b = Bounds{0.0, 1.0, 0.0, 1.0};
  if (b.x1 - b.x0 < 1e-9) {
    b.x0 -= 0.5;
    b.x1 += 0.5;
  }
  if (b.y1 - b.y0 < 1e-9) {
    b.y0 -= 0.5;
    b.y1 += 0.5;
  }
  const double mx = 0.03 * (b.x1 - b.x0);
  const double my = 0.03 * (b.y1 - b.y0);
  double x0 = x_range_ ? x_range_->x() : b.x0 - mx;
  double x1 = x_range_ ? x_range_->y() : b.x1 + mx;
  double y0 = y_range_ ? y_range_->x() : b.y0 - my;
  double y1 = y_range_ ? y_range_->y() : b.y1 + my;
  if (equal_aspect_) {
    const double pw = width_px - kLeft - kRight;
    const double ph = height_px - kTop - kBottom;
    const double sx = (x1 - x0) / pw;
    const double sy = (y1 - y0) / ph;
    const double s = std::max(sx, sy);
    const double cx = 0.5 * (x0 + x1);
    const double cy = 0.5 * (y0 + y1);
    x0 = cx - 0.5 * s * pw;
    x1 = cx + 0.5 * s * pw;
    y0 = cy - 0.5 * s * ph;
    y1 = cy + 0.5 * s * ph;
  }
  return {x0, x1, y0, y1};
}

void Figure::save(const std::filesystem::path& path, int width_px, int height_px) const {
  if (width_px < 200 || height_px < 150) throw std::invalid_argument("Figure::save: figure smaller than 200x150 px");
  const std::string ext = path.extension().string();
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(nullptr, cairo_surface_destroy);
  if (ext == ".png") {
    surface.reset(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_px, height_px));
  } else if (ext == ".svg") {
    surface.reset(cairo_svg_surface_create(path.c_str(), width_px, height_px));
  } else {
    throw std::invalid_argument("Figure::save: " + path.string() + ": extension must be .png or .svg");
  }
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(path.string() + ": cannot create the drawing surface");
  }
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> ctx(cairo_create(surface.get()), cairo_destroy);
  cairo_t* cr = ctx.get();

  const Eigen::Vector4d v = view_bounds(width_px, height_px);
  const double pw = width_px - kLeft - kRight;
  const double ph = height_px - kTop - kBottom;
  const auto X = [&](double x) { return kLeft + (x - v[0]) / (v[1] - v[0]) * pw; };
  const auto Y = [&](double y) { return kTop + (v[3] - y) / (v[3] - v[2]) * ph; };

  // Background and frame.
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);

  // Grid and ticks.
  const auto xt = nice_ticks(v[0], v[1], std::max(3, static_cast<int>(pw / 110)));
  const auto yt = nice_ticks(v[2], v[3], std::max(3, static_cast<int>(ph / 70)));
  cairo_set_line_width(cr, 1.0);
  cairo_set_font_size(cr, 11.0);
  cairo_text_extents_t ext_t;
  for (double x : xt) {
    set_color(cr, Color::gray(0.9));
    cairo_move_to(cr, X(x), kTop);
    cairo_line_to(cr, X(x), kTop + ph);
    cairo_stroke(cr);
    const std::string s = format_tick(x, xt.size() > 1 ? xt[1] - xt[0] : 1.0);
    cairo_text_extents(cr, s.c_str(), &ext_t);
    set_color(cr, Color::gray(0.25));
    cairo_move_to(cr, X(x) - ext_t.width / 2, kTop + ph + 16);
    cairo_show_text(cr, s.c_str());
  }
  for (double y : yt) {
    set_color(cr, Color::gray(0.9));
    cairo_move_to(cr, kLeft, Y(y));
    cairo_line_to(cr, kLeft + pw, Y(y));
    cairo_stroke(cr);
    const std::string s = format_tick(y, yt.size() > 1 ? yt[1] - yt[0] : 1.0);
    cairo_text_extents(cr, s.c_str(), &ext_t);
    set_color(cr, Color::gray(0.25));
    cairo_move_to(cr, kLeft - 6 - ext_t.width, Y(y) + ext_t.height / 2);
    cairo_show_text(cr, s.c_str());
  }

  // Data, clipped to the plot area.
  cairo_save(cr);
  cairo_rectangle(cr, kLeft, kTop, pw, ph);
  cairo_clip(cr);
  for (const auto& s : polygons_) {
    cairo_set_line_width(cr, s.width);
    for (const auto& poly : s.polygons) {
      if (poly.size() < 2) continue;
      cairo_move_to(cr, X(poly[0].x()), Y(poly[0].y()));
      for (std::size_t i = 1; i < poly.size(); ++i) cairo_line_to(cr, X(poly[i].x()), Y(poly[i].y()));
      cairo_close_path(cr);
      if (s.fill) {
        set_color(cr, *s.fill);
        cairo_fill_preserve(cr);
      }
      set_color(cr, s.stroke);
      cairo_stroke(cr);
    }
  }
  for (const auto& s : scatters_) {
    const double h = 0.5 * s.size;
    const bool per_point = s.colors.size() == s.xy.size();
    if (!per_point) set_color(cr, s.color);
    for (std::size_t i = 0; i < s.xy.size(); ++i) {
      const Vec2& p = s.xy[i];
      if (!p.allFinite()) continue;
      if (per_point) set_color(cr, s.colors[i]);
      if (s.circles) {
        cairo_new_sub_path(cr);
        cairo_arc(cr, X(p.x()), Y(p.y()), h, 0, 2 * M_PI);
      } else {
        cairo_rectangle(cr, X(p.x()) - h, Y(p.y()) - h, s.size, s.size);
      }
      if (per_point) cairo_fill(cr);
    }
    if (!per_point) cairo_fill(cr);
  }
  for (const auto& s : lines_) {
    if (s.xy.size() < 2) continue;
    set_color(cr, s.color);
    cairo_set_line_width(cr, s.width);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    if (s.dashed) {
      const double dash[] = {6.0, 4.0};
      cairo_set_dash(cr, dash, 2, 0);
    }
    bool pen_down = false;
    for (const auto& p : s.xy) {
      if (!p.allFinite()) {  // NaN breaks the line (gaps)
        pen_down = false;
        continue;
      }
      if (pen_down) {
        cairo_line_to(cr, X(p.x()), Y(p.y()));
      } else {
        cairo_move_to(cr, X(p.x()), Y(p.y()));
        pen_down = true;
      }
    }
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
  }
  for (const auto& t : labels_) {
    set_color(cr, t.color);
    cairo_set_font_size(cr, t.size);
    cairo_move_to(cr, X(t.at.x()) + 3, Y(t.at.y()) - 3);
    cairo_show_text(cr, t.text.c_str());
  }
  cairo_restore(cr);

  // Frame, title, axis labels.
  set_color(cr, Color::gray(0.3));
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, kLeft, kTop, pw, ph);
  cairo_stroke(cr);
  cairo_set_font_size(cr, 14.0);
  cairo_text_extents(cr, title_.c_str(), &ext_t);
  set_color(cr, Color::gray(0.1));
  cairo_move_to(cr, kLeft + (pw - ext_t.width) / 2, 22);
  cairo_show_text(cr, title_.c_str());
  cairo_set_font_size(cr, 12.0);
  cairo_text_extents(cr, x_label_.c_str(), &ext_t);
  cairo_move_to(cr, kLeft + (pw - ext_t.width) / 2, height_px - 12);
  cairo_show_text(cr, x_label_.c_str());
  cairo_text_extents(cr, y_label_.c_str(), &ext_t);
  cairo_save(cr);
  cairo_move_to(cr, 16, kTop + (ph + ext_t.width) / 2);
  cairo_rotate(cr, -M_PI / 2);
  cairo_show_text(cr, y_label_.c_str());
  cairo_restore(cr);

  // Legend (top right inside the plot).
  if (legend_) {
    struct Entry {
      std::string label;
      Color color;
    };
    std::vector<Entry> entries;
    for (const auto& s : lines_)
      if (!s.label.empty()) entries.push_back({s.label, s.color});
    for (const auto& s : scatters_)
      if (!s.label.empty()) entries.push_back({s.label, s.color});
    for (const auto& s : polygons_)
      if (!s.label.empty()) entries.push_back({s.label, s.stroke});
    if (!entries.empty()) {
      cairo_set_font_size(cr, 11.0);
      double w = 0;
      for (const auto& e : entries) {
        cairo_text_extents(cr, e.label.c_str(), &ext_t);
        w = std::max(w, ext_t.x_advance);
      }
      const double bw = w + 34;
      const double bh = 16.0 * entries.size() + 8;
      const double bx = kLeft + pw - bw - 8;
      const double by = kTop + 8;
      cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
      cairo_rectangle(cr, bx, by, bw, bh);
      cairo_fill_preserve(cr);
      set_color(cr, Color::gray(0.6));
      cairo_stroke(cr);
      for (std::size_t i = 0; i < entries.size(); ++i) {
        const double y = by + 12 + 16.0 * i;
        set_color(cr, entries[i].color);
        cairo_set_line_width(cr, 3.0);
        cairo_move_to(cr, bx + 6, y - 4);
        cairo_line_to(cr, bx + 24, y - 4);
        cairo_stroke(cr);
        set_color(cr, Color::gray(0.1));
        cairo_move_to(cr, bx + 28, y);
        cairo_show_text(cr, entries[i].label.c_str());
      }
    }
  }

  if (ext == ".png") {
    if (cairo_surface_write_to_png(surface.get(), path.c_str()) != CAIRO_STATUS_SUCCESS) {
      throw std::runtime_error(path.string() + ": cannot write the PNG file");
    }
  } else {
    cairo_surface_finish(surface.get());
    if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
      throw std::runtime_error(path.string() + ": cannot write the SVG file");
    }
  }
}

}  // namespace liotrack::report
