#pragma once
// Writes a run report: one folder that opens from disk without a network.
//
//   dir/index.html        every section whose data is present (run_data.hpp)
//   dir/img/*.png, *.svg  the figures, drawn with cairo (figure.hpp)
//   dir/viewer.html       the three.js 3D viewer: map, ego trajectory, tracked boxes with ids,
//   dir/liotrack_viewer.js  a time slider; its script bundled at set-up time (viewer/)
//   dir/viewer_data.js    the viewer's data, assigned to a global (file:// forbids fetch())
//   dir/summary.json      every number shown, machine-readable (docs/report.md lists the keys)
//
// Without the bundled viewer script (npm was missing at set-up time) the report has no viewer
// page and says so. Non-finite values are drawn as gaps, written as null in JSON and skipped
// in the viewer (with a warning and a note in the report).

#include <cstddef>
#include <filesystem>
#include <string>

#include "liotrack/core/config.hpp"
#include "liotrack/core/warnings.hpp"
#include "liotrack/report/run_data.hpp"

namespace liotrack::report {

/// The bundled viewer script of this build ("" when the build had no npm).
[[nodiscard]] std::string default_viewer_script();

struct ReportConfig {
  std::string viewer_script = default_viewer_script();  ///< bundled three.js viewer; "" = none
  double viewer_voxel = 0.2;                ///< m, voxel edge that decimates the viewer's maps
  std::size_t viewer_max_points = 200000;   ///< points per map in the viewer (after the voxels)
  std::size_t figure_max_points = 80000;    ///< points per map figure (top views)
  int figure_width = 900;                   ///< px
  int figure_height = 600;                  ///< px
  bool svg = true;                          ///< also write every figure as SVG

  template <class V>
  void fields(V& v) {
    v("viewer_script", viewer_script, "path of the bundled viewer script, empty for none");
    v("viewer_voxel", viewer_voxel, "m, voxel edge of the viewer's map decimation");
    v("viewer_max_points", viewer_max_points, "points per map in the viewer");
    v("figure_max_points", figure_max_points, "points per map figure");
    v("figure_width", figure_width, "px, width of every figure");
    v("figure_height", figure_height, "px, height of every figure");
    v("svg", svg, "also write SVG figures");
  }
  void validate() const;
};

/// How every number of the report is written: "n/a" for NaN or infinity; an integral value
/// below 1e15 exactly ("%.0f"); |v| >= 1e4 with one decimal ("%.1f"); |v| >= 1e-4 with four
/// significant digits ("%.4g"); smaller values as "%.3e".
[[nodiscard]] std::string format_number(double v);

/// Writes the report into `dir` (created if needed; files of an earlier report are replaced).
/// Throws ConfigError for a bad config, std::invalid_argument for inconsistent data (named:
/// e.g. "tracking.frame_times" of another length than the tracks) and std::runtime_error
/// naming the path when a file cannot be written.
void write_report(const RunReport& report, const std::filesystem::path& dir,
                  const ReportConfig& config = {}, const WarningSink& warnings = {});

}  // namespace liotrack::report
