// The index map (seed 000, Sec. IV-B): runs, skips, one distinct colour per id, every id
// labelled, and the colours really drawn in the PNG.
#include "liotrack/report/index_map.hpp"

#include <cairo.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <set>

#include "testing/testing.hpp"

namespace liotrack::report {
namespace {

Object3D obj(int frame, int id, double x, double y) {
  Object3D o;
  o.frame = frame;
  o.id = id;
  o.box.center = Vec3(x, y, 0.5);
  return o;
}

std::array<int, 3> rgb8(const Color& c) {
  return {static_cast<int>(std::lround(c.r * 255)), static_cast<int>(std::lround(c.g * 255)),
          static_cast<int>(std::lround(c.b * 255))};
}

TEST(IndexMap, RunsSkipsAndRepeatedIds) {
  std::vector<std::vector<Object3D>> tracks(6);
  for (int f = 0; f < 6; ++f) {
    if (f != 2 && f != 3) tracks[f].push_back(obj(f, 4, f, 1.0));  // id 4: frames 0 1 | 4 5
    tracks[f].push_back(obj(f, 9, f, -1.0));                      // id 9: every frame
  }
  tracks[1].push_back(obj(1, 9, 100.0, 100.0));  // repeated id in a frame: the first box stays
  tracks[2].push_back(obj(2, -1, 0.0, 0.0));     // a detection without id: skipped
  tracks[3].push_back(obj(3, 7, std::nan(""), 0.0));  // non-finite: skipped
  const IndexMap m = build_index_map(tracks);
  EXPECT_EQ(m.skipped, 2u);
  ASSERT_EQ(m.tracks.size(), 2u);
  const IndexMapTrack& a = m.tracks[0];
  EXPECT_EQ(a.id, 4);
  EXPECT_EQ(a.frames, (std::vector<int>{0, 1, 4, 5}));
  EXPECT_EQ(a.run_starts, (std::vector<std::size_t>{0, 2}));
  EXPECT_DOUBLE_EQ(a.points[2].x(), 4.0);
  const IndexMapTrack& b = m.tracks[1];
  EXPECT_EQ(b.id, 9);
  EXPECT_EQ(b.frames.size(), 6u);
  EXPECT_EQ(b.run_starts, (std::vector<std::size_t>{0}));
  EXPECT_DOUBLE_EQ(b.points[1].x(), 1.0);  // not the repeated (100, 100)
  EXPECT_TRUE(build_index_map({}).tracks.empty());
}

TEST(IndexMap, EveryIdIsLabelledAtEachRunStart) {
  std::vector<std::vector<Object3D>> tracks(8);
  for (int f = 0; f < 8; ++f) {
    tracks[f].push_back(obj(f, 2, f, 0.0));
    if (f < 3 || f > 5) tracks[f].push_back(obj(f, 11, f, 5.0));  // runs 0-2 and 6-7
    if (f == 4) tracks[f].push_back(obj(f, 30, 1.0, 9.0));        // a one-frame track
  }
  const IndexMap m = build_index_map(tracks);
  const std::vector<TextLabel> labels = index_map_labels(m);
  ASSERT_EQ(labels.size(), 4u);  // id 2 once, id 11 twice, id 30 once
  const std::vector<std::pair<std::string, Vec2>> expected{
      {"2", Vec2(0, 0)}, {"11", Vec2(0, 5)}, {"11", Vec2(6, 5)}, {"30", Vec2(1, 9)}};
  std::set<std::string> ids;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    EXPECT_EQ(labels[i].text, expected[i].first);
    EXPECT_EQ(labels[i].at, expected[i].second);
    ids.insert(labels[i].text);
  }
  EXPECT_EQ(ids, (std::set<std::string>{"2", "11", "30"}));  // every id labelled
  for (const auto& t : m.tracks) {
    for (const auto& l : labels) {
      if (l.text == std::to_string(t.id)) {
        EXPECT_EQ(rgb8(l.color), rgb8(t.color));
      }
    }
  }
}

TEST(IndexMap, OneDistinctColourPerId) {
  std::vector<int> ids;
  for (int i = 0; i < 400; ++i) ids.push_back(3 * i - 50);
  const auto colors = id_colors(ids);
  ASSERT_EQ(colors.size(), ids.size());
  std::set<std::array<int, 3>> seen;
  for (const int id : ids) seen.insert(rgb8(colors.at(id)));
  EXPECT_EQ(seen.size(), ids.size());  // pairwise different in 8-bit RGB
  // The first 20 ids take the categorical palette, in order.
  for (int i = 0; i < 20; ++i) EXPECT_EQ(rgb8(colors.at(ids[i])), rgb8(Color::categorical(i)));
  // Colours past the palette are 8-bit exact (what JSON says is what cairo draws).
  for (int i = 20; i < 400; ++i) {
    const Color c = colors.at(ids[i]);
    EXPECT_NEAR(c.r * 255, std::round(c.r * 255), 1e-9);
    EXPECT_NEAR(c.b * 255, std::round(c.b * 255), 1e-9);
  }
}

TEST(IndexMap, EveryIdIsDrawnInItsColour) {
  // 30 ids on parallel, well separated lines: every colour (palette and beyond) must appear.
  std::vector<std::vector<Object3D>> tracks(20);
  for (int f = 0; f < 20; ++f) {
    for (int id = 0; id < 30; ++id) {
      if (id == 5 && f == 10) continue;  // one fragmented track: labelled twice
      tracks[f].push_back(obj(f, 100 + id, 2.0 * f, 10.0 * id));
    }
  }
  const IndexMap m = build_index_map(tracks);
  ASSERT_EQ(m.tracks.size(), 30u);
  EXPECT_EQ(m.tracks[5].run_starts.size(), 2u);
  const auto dir = liotrack::testing::temp_dir();
  index_map_figure(m).save(dir / "index_map.png", 900, 1200);
  cairo_surface_t* s = cairo_image_surface_create_from_png((dir / "index_map.png").c_str());
  ASSERT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  const unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  std::map<std::array<int, 3>, int> counts;
  for (int y = 0; y < cairo_image_surface_get_height(s); ++y) {
    for (int x = 0; x < cairo_image_surface_get_width(s); ++x) {
      const unsigned char* p = data + y * stride + 4 * x;  // B G R A
      ++counts[{p[2], p[1], p[0]}];
    }
  }
  cairo_surface_destroy(s);
  for (const auto& t : m.tracks) {
    // A 40 m line of 1.5 px plus 20 dots of 4 px: well over 100 pixels of the exact colour.
    EXPECT_GT(counts[rgb8(t.color)], 100) << "id " << t.id;
  }
}

}  // namespace
}  // namespace liotrack::report
