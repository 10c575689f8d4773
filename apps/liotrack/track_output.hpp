#pragma once
// Files written by `liotrack track`: tracks in the KITTI tracking format (label_02 with score),
// the LiDAR/world-frame CSV, the index map and the metric tables (JSON, Markdown, terminal).

#include <filesystem>
#include <string>
#include <vector>

#include "liotrack/eval/flat_metrics.hpp"
#include "track_eval.hpp"

namespace liotrack::cli {

/// label_02 layout with score, one line per reported track in the image: frame id type
/// truncated occluded alpha x1 y1 x2 y2 h w l x y z rotation_y score (camera-rect 3D box, the
/// 2D box its projection through P2 clipped to the image). Tracks outside the image (no
/// image box) are not written: the KITTI tools score the image only. Returns the lines written.
std::size_t write_tracks_kitti(const std::filesystem::path& path, const TrackRun& run, const Camera& camera);

/// CSV: frame,t,id,class,score,x,y,z,l,w,h,yaw,vx,vy,vz (LiDAR frame), x_world,y_world,z_world,
/// yaw_world,vx_world,vy_world,vz_world (tracking frame; empty when it is the LiDAR frame),
/// x1,y1,x2,y2 (image box; empty outside the image). m, rad, m/s, px.
void write_tracks_csv(const std::filesystem::path& path, const TrackInput& input, const TrackRun& run);

/// The index map of seed 000, Sec. IV-B (report::index_map_figure) of the tracking-frame tracks
/// with the ego path, as PNG and SVG.
void write_index_map(const std::filesystem::path& stem, const TrackInput& input, const TrackRun& run,
                     int width_px, int height_px);

/// One row of a results table: a method on a sequence (or "combined").
struct ResultRow {
  std::string sequence;
  std::string method;
  std::optional<MotResult> mot;
  ReferenceFreeResult reference_free;
  double seconds = 0.0;       ///< tracker wall time
  std::size_t frames = 0;
};

/// Per class: HOTA MOTA IDSW Frag IDF1 sAMOTA; then the reference-free metrics per row.
[[nodiscard]] std::string render_text(const std::vector<ResultRow>& rows);
[[nodiscard]] std::string render_markdown(const std::vector<ResultRow>& rows, const std::string& title);
/// {"rows": [{"sequence", "method", "frames", "seconds", "mot": {...}, "reference_free": {...}}]}
[[nodiscard]] std::string render_json(const std::vector<ResultRow>& rows);

/// Flat metrics of a row (the MOT ones under "mot.", the reference-free ones under "rf.").
[[nodiscard]] FlatMetrics flat_metrics(const ResultRow& row);

}  // namespace liotrack::cli
