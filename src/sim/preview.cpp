#include "liotrack/sim/preview.hpp"

#include <cairo.h>

#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace liotrack {

namespace {

struct Rgb {
  double r, g, b;
};

Rgb semantic_colour(Semantic s) {
  switch (s) {
    case Semantic::Ground: return {0.35, 0.35, 0.35};
    case Semantic::Building: return {0.45, 0.55, 0.75};
    case Semantic::Vegetation: return {0.25, 0.6, 0.25};
    case Semantic::Pole: return {0.9, 0.85, 0.3};
    case Semantic::ParkedVehicle: return {0.55, 0.75, 0.9};
    case Semantic::Water: return {0.2, 0.4, 0.9};
    case Semantic::Structure: return {0.7, 0.55, 0.45};
    default: return {0.6, 0.6, 0.6};
  }
}

/// A bright colour per object id (golden-angle hue steps).
Rgb id_colour(int id) {
  const double h = std::fmod(0.61803398875 * id, 1.0) * 6.0;
  const double x = 1.0 - std::abs(std::fmod(h, 2.0) - 1.0);
  const std::array<Rgb, 6> table{{{1, x, 0}, {x, 1, 0}, {0, 1, x}, {0, x, 1}, {x, 0, 1}, {1, 0, x}}};
  const Rgb c = table[static_cast<std::size_t>(h) % 6];
  return {0.3 + 0.7 * c.r, 0.3 + 0.7 * c.g, 0.3 + 0.7 * c.b};
}

}  // namespace

void write_preview_png(const PointCloud& cloud, const std::vector<Object3D>& objects,
                       const std::filesystem::path& png, const PreviewConfig& config) {
  if (!(config.half_extent > 0.0) || config.pixels < 16 || config.pixels > 8192) {
    throw std::invalid_argument("write_preview_png: half_extent must be > 0 and pixels in [16, 8192]");
  }
  const int n = config.pixels;
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, n, n), &cairo_surface_destroy);
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr(cairo_create(surface.get()), &cairo_destroy);
  cairo_t* c = cr.get();
  cairo_set_source_rgb(c, 0.05, 0.05, 0.08);
  cairo_paint(c);
  const double scale = n / (2.0 * config.half_extent);
  // LiDAR x (forward) points up in the image, y (left) points left.
  auto px = [&](const Vec3& p) { return std::array<double, 2>{0.5 * n - p.y() * scale, 0.5 * n - p.x() * scale}; };
  // Range rings every 10 m.
  cairo_set_line_width(c, 1.0);
  cairo_set_source_rgb(c, 0.18, 0.18, 0.22);
  for (double r = 10.0; r <= config.half_extent * 1.42; r += 10.0) {
    cairo_arc(c, 0.5 * n, 0.5 * n, r * scale, 0.0, 2.0 * M_PI);
    cairo_stroke(c);
  }
  const double dot = std::max(1.0, 0.06 * scale);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const bool dynamic = cloud.has_label() && cloud.label[i] != kStaticLabel;
    const Rgb col = dynamic ? id_colour(cloud.label[i])
                            : semantic_colour(cloud.has_semantic() ? cloud.semantic[i] : Semantic::Unknown);
    const auto q = px(cloud.points[i]);
    if (q[0] < 0 || q[1] < 0 || q[0] >= n || q[1] >= n) continue;
    cairo_set_source_rgb(c, col.r, col.g, col.b);
    const double d = dynamic ? 1.6 * dot : dot;
    cairo_rectangle(c, q[0] - 0.5 * d, q[1] - 0.5 * d, d, d);
    cairo_fill(c);
  }
  cairo_set_line_width(c, 1.5);
  for (const auto& o : objects) {
    const auto corners = o.box.corners();
    const Rgb col = id_colour(o.id);
    cairo_set_source_rgb(c, col.r, col.g, col.b);
    for (int k = 0; k < 4; ++k) {
      const auto a = px(corners[static_cast<std::size_t>(k)]);
      if (k == 0) {
        cairo_move_to(c, a[0], a[1]);
      } else {
        cairo_line_to(c, a[0], a[1]);
      }
    }
    cairo_close_path(c);
    cairo_stroke(c);
  }
  // The sensor, pointing forward.
  cairo_set_source_rgb(c, 1.0, 1.0, 1.0);
  cairo_move_to(c, 0.5 * n, 0.5 * n - 8);
  cairo_line_to(c, 0.5 * n - 5, 0.5 * n + 5);
  cairo_line_to(c, 0.5 * n + 5, 0.5 * n + 5);
  cairo_close_path(c);
  cairo_fill(c);
  cairo_surface_flush(surface.get());
  if (cairo_surface_write_to_png(surface.get(), png.string().c_str()) != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(png.string() + ": cannot write the preview PNG");
  }
}

}  // namespace liotrack
