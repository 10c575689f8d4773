#pragma once
// The index map of seed 000 (Sec. IV-B): "constructed by accumulating the trajectories of
// tracked objects over time, with their corresponding tracking indices attached to each
// trajectory point ... By assigning distinct colors to different indices, the index map can
// clearly illustrate whether the trajectory associated with each object remains continuous
// and unique". One colour per id (distinct for every id, see id_colors()), one polyline per
// run of consecutive frames, and the id written at the start of every run: a fragmented
// track shows its id twice, an id switch shows two colours on one path.

#include <cstddef>
#include <map>
#include <vector>

#include "liotrack/io/object.hpp"
#include "liotrack/report/figure.hpp"

namespace liotrack::report {

/// One id of the index map.
struct IndexMapTrack {
  int id = -1;
  Color color;
  std::vector<int> frames;             ///< frames in which the id is output, increasing
  std::vector<Vec2> points;            ///< m, box centre (x, y) in each of those frames
  std::vector<std::size_t> run_starts; ///< indices into points where a run of consecutive
                                       ///< frames begins (labelled there); run_starts[0] == 0
};

struct IndexMap {
  std::vector<IndexMapTrack> tracks;  ///< by increasing id
  std::size_t skipped = 0;            ///< objects without id (id < 0) or with a non-finite centre
};

/// Builds the index map from the tracker output per frame (world frame). Objects with a
/// negative id or a non-finite centre are skipped and counted; an id output twice in one frame
/// keeps its first box.
[[nodiscard]] IndexMap build_index_map(const std::vector<std::vector<Object3D>>& tracks);

/// A distinct colour per id: the sorted ids take Color::categorical(0..19) and then colours
/// from a golden-angle walk around the hue circle, all pairwise different (in 8-bit RGB).
[[nodiscard]] std::map<int, Color> id_colors(const std::vector<int>& sorted_ids);

/// The id labels of the index map: the id as text, in its colour, at the start of every run.
[[nodiscard]] std::vector<TextLabel> index_map_labels(const IndexMap& map);

/// The index map as a top view: ego path (gray, optional), each id's runs in its colour with
/// a dot per trajectory point, and index_map_labels().
[[nodiscard]] Figure index_map_figure(const IndexMap& map, const std::vector<Vec2>& ego_path = {});

}  // namespace liotrack::report
