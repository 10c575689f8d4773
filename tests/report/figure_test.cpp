// The cairo figure: tick placement by hand, and pixels of a rendered PNG read back.
#include "liotrack/report/figure.hpp"

#include <cairo.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "testing/testing.hpp"

namespace liotrack::report {
namespace {

TEST(Figure, NiceTicks) {
  EXPECT_EQ(nice_ticks(0.0, 10.0, 5), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  const auto small = nice_ticks(-0.3, 0.3, 6);
  const std::vector<double> expected{-0.3, -0.2, -0.1, 0.0, 0.1, 0.2, 0.3};
  ASSERT_EQ(small.size(), expected.size());
  for (std::size_t i = 0; i < small.size(); ++i) EXPECT_NEAR(small[i], expected[i], 1e-12);
  const auto t = nice_ticks(13.0, 87.0, 4);  // step 20 -> 20 40 60 80
  EXPECT_EQ(t, (std::vector<double>{20, 40, 60, 80}));
  EXPECT_TRUE(nice_ticks(1.0, 1.0).empty());
  EXPECT_TRUE(nice_ticks(0.0, std::numeric_limits<double>::quiet_NaN()).empty());
}

TEST(Figure, EqualAspectGivesEqualScales) {
  Figure f("t", "x", "y");
  f.add(LineSeries{.xy = {Vec2(0, 0), Vec2(100, 10)}, .color = Color{1, 0, 0}});
  f.set_equal_aspect(true);
  const int w = 900, h = 600;
  const Eigen::Vector4d b = f.view_bounds(w, h);
  // Plot area is (w - 90) x (h - 86) px; metres per px must match on both axes.
  EXPECT_NEAR((b[1] - b[0]) / (w - 90.0), (b[3] - b[2]) / (h - 86.0), 1e-12);
  EXPECT_LE(b[0], 0.0);
  EXPECT_GE(b[1], 100.0);
}

TEST(Figure, PngHasTheLineWhereTheDataSaysAndSvgIsWritten) {
  const auto dir = liotrack::testing::temp_dir();
  Figure f("diagonal", "x [m]", "y [m]");
  f.set_x_range(0, 1);
  f.set_y_range(0, 1);
  f.set_legend(false);
  f.add(LineSeries{.xy = {Vec2(0, 0), Vec2(1, 1)}, .color = Color{1, 0, 0}, .width = 3.0});
  f.save(dir / "f.png", 400, 300);
  f.save(dir / "f.svg", 400, 300);

  cairo_surface_t* s = cairo_image_surface_create_from_png((dir / "f.png").c_str());
  ASSERT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  ASSERT_EQ(cairo_image_surface_get_width(s), 400);
  const unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  const auto pixel = [&](int x, int y) {  // ARGB32 little endian: B G R A
    const unsigned char* p = data + y * stride + 4 * x;
    return std::array<int, 3>{p[2], p[1], p[0]};
  };
  // Data (0.5, 0.5) maps to the middle of the plot area: x = 70 + 0.5 * 310, y = 36 + 0.5 * 214.
  const auto mid = pixel(70 + 155, 36 + 107);
  EXPECT_GT(mid[0], 200);
  EXPECT_LT(mid[1], 80);
  // A point off the diagonal stays white.
  const auto off = pixel(70 + 40, 36 + 30);
  EXPECT_EQ(off, (std::array<int, 3>{255, 255, 255}));
  cairo_surface_destroy(s);

  std::ifstream svg(dir / "f.svg");
  std::stringstream ss;
  ss << svg.rdbuf();
  EXPECT_NE(ss.str().find("<svg"), std::string::npos);
}

TEST(Figure, BadPathsThrow) {
  Figure f("t", "x", "y");
  EXPECT_THROW(f.save("/tmp/x.jpg"), std::invalid_argument);
  EXPECT_THROW(f.save("/nonexistent-dir/x.png"), std::runtime_error);
}

TEST(Color, PaletteAndViridis) {
  EXPECT_DOUBLE_EQ(Color::categorical(0).r, Color::categorical(20).r);
  EXPECT_DOUBLE_EQ(Color::categorical(-1).g, Color::categorical(19).g);
  EXPECT_NEAR(Color::viridis(0.0).r, 0.267, 1e-12);
  EXPECT_NEAR(Color::viridis(1.0).g, 0.906, 1e-12);
  EXPECT_NEAR(Color::viridis(2.0).b, 0.144, 1e-12);
}

}  // namespace
}  // namespace liotrack::report
