#pragma once
// A small 2D plotting layer on cairo: line plots, scatter plots and top views with axes, ticks,
// grid, legend and labels, saved as PNG or SVG. Used for every picture of the run report.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "liotrack/geometry/types.hpp"

namespace liotrack::report {

struct Color {
  double r = 0.0;
  double g = 0.0;
  double b = 0.0;
  double a = 1.0;
  /// A qualitative palette of 20 distinguishable colours, cycled (track ids, series).
  static Color categorical(std::int64_t i);
  /// Viridis colour map for t in [0, 1] (clamped): heights, errors, time.
  static Color viridis(double t);
  static Color gray(double v, double a = 1.0) { return {v, v, v, a}; }
  [[nodiscard]] Color with_alpha(double alpha) const { return {r, g, b, alpha}; }
};

struct LineSeries {
  std::vector<Vec2> xy{};
  Color color{};
  double width = 1.5;  ///< px
  bool dashed = false;
  std::string label{};   ///< legend entry ("" = none)
};

/// Points drawn as filled squares (fast for large clouds) or circles.
struct ScatterSeries {
  std::vector<Vec2> xy{};
  std::vector<Color> colors{};  ///< one per point, or empty to use `color`
  Color color{};
  double size = 2.0;          ///< px, edge of the square / diameter of the circle
  bool circles = false;
  std::string label{};
};

/// Closed polygons (boxes in a top view, frustums), stroked and optionally filled.
struct PolygonSeries {
  std::vector<std::vector<Vec2>> polygons{};
  Color stroke{};
  std::optional<Color> fill{};
  double width = 1.0;  ///< px
  std::string label{};
};

struct TextLabel {
  Vec2 at = Vec2::Zero();  ///< data coordinates
  std::string text{};
  Color color{};
  double size = 10.0;      ///< pt
};

class Figure {
 public:
  Figure(std::string title, std::string x_label, std::string y_label);

  void add(LineSeries s) { lines_.push_back(std::move(s)); }
  void add(ScatterSeries s) { scatters_.push_back(std::move(s)); }
  void add(PolygonSeries s) { polygons_.push_back(std::move(s)); }
  void add(TextLabel t) { labels_.push_back(std::move(t)); }

  /// Same scale on both axes (top views).
  void set_equal_aspect(bool on) { equal_aspect_ = on; }
  /// Fixed axis ranges; otherwise the data bounds with a 3 % margin.
  void set_x_range(double lo, double hi) { x_range_ = Vec2(lo, hi); }
  void set_y_range(double lo, double hi) { y_range_ = Vec2(lo, hi); }
  void set_legend(bool on) { legend_ = on; }

  /// Writes the figure; the format follows the extension (.png or .svg). Throws
  /// std::runtime_error when the file cannot be written, std::invalid_argument for another
  /// extension.
  void save(const std::filesystem::path& path, int width_px = 900, int height_px = 600) const;

  /// The data bounds (x_min, x_max, y_min, y_max) the axes will show.
  [[nodiscard]] Eigen::Vector4d view_bounds(int width_px, int height_px) const;

 private:
  std::string title_;
  std::string x_label_;
  std::string y_label_;
  std::vector<LineSeries> lines_;
  std::vector<ScatterSeries> scatters_;
  std::vector<PolygonSeries> polygons_;
  std::vector<TextLabel> labels_;
  bool equal_aspect_ = false;
  bool legend_ = true;
  std::optional<Vec2> x_range_;
  std::optional<Vec2> y_range_;
};

/// "Nice" tick positions (1-2-5 steps) covering [lo, hi] with about `target` ticks.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

}  // namespace liotrack::report
