#include "liotrack/report/index_map.hpp"

#include <array>
#include <cmath>
#include <set>
#include <string>

namespace liotrack::report {
namespace {

/// HSV (h, s, v in [0, 1]) to RGB, quantised to 8 bits so that the colour written to the
/// report's JSON is exactly the one cairo draws.
Color hsv8(double h, double s, double v) {
  const double c = v * s;
  const double hp = std::fmod(h, 1.0) * 6.0;
  const double x = c * (1.0 - std::fabs(std::fmod(hp, 2.0) - 1.0));
  std::array<double, 3> rgb{};
  switch (static_cast<int>(hp)) {
    case 0: rgb = {c, x, 0}; break;
    case 1: rgb = {x, c, 0}; break;
    case 2: rgb = {0, c, x}; break;
    case 3: rgb = {0, x, c}; break;
    case 4: rgb = {x, 0, c}; break;
    default: rgb = {c, 0, x}; break;
  }
  const double m = v - c;
  const auto q = [&](double u) { return std::round((u + m) * 255.0) / 255.0; };
  return {q(rgb[0]), q(rgb[1]), q(rgb[2]), 1.0};
}

std::array<int, 3> rgb8(const Color& c) {
  return {static_cast<int>(std::lround(c.r * 255)), static_cast<int>(std::lround(c.g * 255)),
          static_cast<int>(std::lround(c.b * 255))};
}

}  // namespace

std::map<int, Color> id_colors(const std::vector<int>& sorted_ids) {
  std::map<int, Color> out;
  std::set<std::array<int, 3>> used;
  std::size_t walk = 0;  // position on the golden-angle walk for ids past the palette
  for (std::size_t i = 0; i < sorted_ids.size(); ++i) {
    Color c;
    if (i < 20) {
      c = Color::categorical(static_cast<std::int64_t>(i));
    } else {
      do {  // saturation and value vary too, so that close hues stay apart
        const double h = std::fmod(0.1 + 0.6180339887498949 * static_cast<double>(walk), 1.0);
        const double s = 0.55 + 0.4 * static_cast<double>(walk % 3) / 2.0;
        const double v = 0.55 + 0.35 * static_cast<double>((walk / 3) % 3) / 2.0;
        c = hsv8(h, s, v);
        ++walk;
      } while (used.count(rgb8(c)) != 0);
    }
    used.insert(rgb8(c));
    out.emplace(sorted_ids[i], c);
  }
  return out;
}

IndexMap build_index_map(const std::vector<std::vector<Object3D>>& tracks) {
  IndexMap out;
  std::map<int, IndexMapTrack> by_id;
  for (std::size_t f = 0; f < tracks.size(); ++f) {
    const int frame = static_cast<int>(f);
    for (const Object3D& o : tracks[f]) {
      if (o.id < 0 || !o.box.center.head<2>().allFinite()) {
        ++out.skipped;
        continue;
      }
      IndexMapTrack& t = by_id[o.id];
      t.id = o.id;
      if (!t.frames.empty() && t.frames.back() == frame) continue;  // repeated id: first box
      if (t.frames.empty() || t.frames.back() != frame - 1) t.run_starts.push_back(t.points.size());
      t.frames.push_back(frame);
      t.points.push_back(o.box.center.head<2>());
    }
  }
  std::vector<int> ids;
  for (const auto& [id, t] : by_id) ids.push_back(id);
  const auto colors = id_colors(ids);
  for (auto& [id, t] : by_id) {
    t.color = colors.at(id);
    out.tracks.push_back(std::move(t));
  }
  return out;
}

std::vector<TextLabel> index_map_labels(const IndexMap& map) {
  std::vector<TextLabel> labels;
  for (const IndexMapTrack& t : map.tracks) {
    for (const std::size_t b : t.run_starts) {
      labels.push_back(TextLabel{.at = t.points[b], .text = std::to_string(t.id), .color = t.color, .size = 10.0});
    }
  }
  return labels;
}

Figure index_map_figure(const IndexMap& map, const std::vector<Vec2>& ego_path) {
  Figure fig("Index map: tracked objects' trajectories by id", "x [m]", "y [m]");
  fig.set_equal_aspect(true);
  fig.set_legend(!ego_path.empty());
  if (!ego_path.empty()) {
    fig.add(LineSeries{.xy = ego_path, .color = Color::gray(0.25), .width = 1.5, .dashed = true,
                       .label = "ego"});
  }
  for (const IndexMapTrack& t : map.tracks) {
    fig.add(ScatterSeries{.xy = t.points, .color = t.color, .size = 4.0, .circles = true});
    for (std::size_t r = 0; r < t.run_starts.size(); ++r) {
      const std::size_t b = t.run_starts[r];
      const std::size_t e = r + 1 < t.run_starts.size() ? t.run_starts[r + 1] : t.points.size();
      fig.add(LineSeries{.xy = std::vector<Vec2>(t.points.begin() + static_cast<std::ptrdiff_t>(b),
                                                 t.points.begin() + static_cast<std::ptrdiff_t>(e)),
                         .color = t.color, .width = 1.5});
    }
  }
  for (TextLabel& l : index_map_labels(map)) fig.add(std::move(l));
  return fig;
}

}  // namespace liotrack::report
