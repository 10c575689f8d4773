#pragma once
// Private: the data file of the 3D viewer (viewer/src/main.js reads it). A script that assigns
// one global, `window.LIOTRACK_VIEWER_DATA = {...};`, because pages opened from file:// may
// not fetch() files. Layout (docs/report.md, "Viewer data"):
//   origin [x, y, z]        subtracted from every position (float32 keeps mm near the origin)
//   maps[]                  {key, name, count, positions: base64 float32 xyz, dynamic: base64
//                            uint8 (1 = label > 0) or null}
//   z_range [lo, hi]        2nd and 98th percentile of the map heights (colour by height)
//   trajectories[]          {key, name, color, t[], positions: base64 float32 xyz}
//   frames                  {t[], ego[] (index into the estimate, -1 none), boxes[][]:
//                            [id, class, x, y, z, l, w, h, yaw]}
//   classes[], ids {id: "#rrggbb"}

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "liotrack/report/figure.hpp"
#include "liotrack/report/report_writer.hpp"

namespace liotrack::report::detail {

struct ViewerDataStats {
  std::size_t map_points = 0;      ///< points written, all maps
  std::size_t frames = 0;
  std::size_t boxes = 0;           ///< boxes written, all frames
  std::size_t skipped_boxes = 0;   ///< without id or with a non-finite value
  std::size_t skipped_points = 0;  ///< trajectory poses with a non-finite position
  [[nodiscard]] bool has_content() const { return map_points > 0 || boxes > 0 || frames > 0; }
};

/// Indices of the points kept by a voxel grid of edge `voxel` (a 2D grid of cells when
/// `top_view`), then by an even stride down to `max_points`. With labels, static and dynamic
/// points are decimated apart, so that moving objects stay visible in a dense map. Points with
/// a non-finite position are dropped.
std::vector<std::size_t> decimate(const PointCloud& cloud, double voxel, std::size_t max_points,
                                  bool top_view);

/// Whether the report has anything for the viewer to show.
bool has_viewer_content(const RunReport& report);

std::string viewer_data_js(const RunReport& report, const std::map<int, Color>& id_colors,
                           const ReportConfig& config, ViewerDataStats& stats);

/// The viewer page that loads viewer_data.js and liotrack_viewer.js.
std::string viewer_html(const std::string& title);

/// "#rrggbb" of a colour.
std::string hex(const Color& c);

}  // namespace liotrack::report::detail
