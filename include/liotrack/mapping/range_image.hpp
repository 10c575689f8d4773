#pragma once
// A spherical range image of one sweep, in its sensor frame: rows of elevation, columns of
// azimuth, each pixel holding the smallest range of the returns that fall into it. The
// free-space check of the map (free_space_filter.hpp) asks it whether a sweep saw through a
// point: a return in the point's direction, farther than the point.
//
// Directions: azimuth atan2(y, x) in [-180, 180) deg, column floor((azimuth + 180) / azimuth_step)
// (wrapping); elevation atan2(z, sqrt(x^2 + y^2)), row floor((elevation - min_elevation) /
// elevation_step), directions outside [min_elevation, max_elevation) have no pixel.
// Memory: 4 bytes a pixel (0.5 x 0.5 deg over 50 deg: 72000 pixels, 288 kB).

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/geometry/types.hpp"

namespace liotrack {

struct RangeImageConfig {
  double azimuth_step = 0.5;     ///< deg, column width
  double elevation_step = 0.5;   ///< deg, row height
  double min_elevation = -30.0;  ///< deg, lower edge of the first row
  double max_elevation = 20.0;   ///< deg, upper edge of the last row
  double min_range = 1.0;        ///< m, closer returns (the platform itself) are left out

  template <class V>
  void fields(V& v) {
    v("azimuth_step", azimuth_step, "deg, column width of the range image");
    v("elevation_step", elevation_step, "deg, row height of the range image");
    v("min_elevation", min_elevation, "deg, lowest elevation of the range image");
    v("max_elevation", max_elevation, "deg, highest elevation of the range image");
    v("min_range", min_range, "m, closer returns are left out");
  }
  /// Throws ConfigError naming the field.
  void validate() const;
};

/// Row and column of a pixel.
struct Pixel {
  int row = 0;
  int col = 0;
};

class RangeImage {
 public:
  /// Throws ConfigError for an invalid config. Non-finite points and points closer than
  /// min_range are left out.
  RangeImage(const RangeImageConfig& config, std::span<const Vec3> points_sensor);

  /// The pixel of a direction; nullopt at the origin, for a non-finite point, or outside the
  /// elevation span.
  [[nodiscard]] std::optional<Pixel> pixel(const Vec3& p_sensor) const;
  /// Smallest range (m) of the returns in the pixel of p's direction and the pixels within
  /// `radius` of it (a square window; columns wrap); +infinity when none of them holds a return
  /// or the direction has no pixel.
  [[nodiscard]] float min_range(const Vec3& p_sensor, int radius = 0) const;
  /// The stored value of a pixel (+infinity when empty). Pixel must be inside the image.
  [[nodiscard]] float at(Pixel px) const { return range_[static_cast<std::size_t>(px.row) * cols_ + px.col]; }

  /// Largest range of a stored return (0 for an empty image): no return lies farther.
  [[nodiscard]] float max_range() const { return max_range_; }
  [[nodiscard]] int rows() const { return rows_; }
  [[nodiscard]] int cols() const { return cols_; }
  [[nodiscard]] const RangeImageConfig& config() const { return config_; }

 private:
  RangeImageConfig config_;
  int rows_ = 0;
  int cols_ = 0;
  std::vector<float> range_;
  float max_range_ = 0.0F;
};

}  // namespace liotrack
