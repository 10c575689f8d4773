// The free-space check on a ray-cast scene with known truth: a car seen by one sweep and
// gone in the others is removed, the wall, the ground and a parked car seen by every sweep
// stay; the votes and the ground grid worked out by hand; bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "liotrack/core/errors.hpp"
#include "liotrack/mapping/free_space_filter.hpp"

namespace liotrack {
namespace {

struct Aabb {
  Vec3 lo;
  Vec3 hi;
};

// Distance along the unit ray o + t d to the box, if it is hit in front of o.
std::optional<double> hit(const Aabb& b, const Vec3& o, const Vec3& d) {
  double t0 = 0.0;
  double t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12) {
      if (o[a] < b.lo[a] || o[a] > b.hi[a]) return std::nullopt;
      continue;
    }
    double ta = (b.lo[a] - o[a]) / d[a];
    double tb = (b.hi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::nullopt;
  }
  return t0;
}

enum Kind : int { kGround = 0, kWall = 1, kParked = 2, kCar = 3 };

struct Scene {
  std::vector<Vec3> map;   // world points of every sweep
  std::vector<double> times;  // s, their sweep's stamp
  std::vector<int> kind;
  std::vector<RangeView> views;
};

constexpr double kGroundZ = -1.7;  // the sensors are 1.7 m above a flat ground

// Sweeps from sensors at (x_i, 0, 0), looking over +-70 deg azimuth; the car stands at
// (12, 0) in the first sweep only.
Scene make_scene(const std::vector<double>& xs, const FreeSpaceConfig& cfg) {
  const Aabb wall{{30.0, -20.0, kGroundZ}, {30.3, 20.0, 3.0}};
  const Aabb parked{{10.0, 5.0, kGroundZ}, {14.0, 7.0, kGroundZ + 1.5}};
  const Aabb car{{10.0, -1.0, kGroundZ}, {14.0, 1.0, kGroundZ + 1.6}};
  Scene s;
  constexpr double kRad = std::numbers::pi / 180.0;
  for (std::size_t v = 0; v < xs.size(); ++v) {
    const Vec3 o(xs[v], 0.0, 0.0);
    std::vector<Vec3> sweep;
    for (double el = -24.0; el <= 2.0; el += 0.4) {
      for (double az = -70.0; az <= 70.0; az += 0.2) {
        const Vec3 d(std::cos(el * kRad) * std::cos(az * kRad), std::cos(el * kRad) * std::sin(az * kRad),
                     std::sin(el * kRad));
        double best = 100.0;
        int k = -1;
        if (d.z() < 0.0) {
          const double t = (kGroundZ - o.z()) / d.z();
          if (t < best) best = t, k = kGround;
        }
        for (const auto& [box, kind] : {std::pair{wall, kWall}, std::pair{parked, kParked}, std::pair{car, kCar}}) {
          if (kind == kCar && v != 0) continue;
          const auto t = hit(box, o, d);
          if (t && *t < best) best = *t, k = kind;
        }
        if (k < 0) continue;
        sweep.push_back(best * d);
        s.map.push_back(o + best * d);
        s.times.push_back(static_cast<double>(v));
        s.kind.push_back(k);
      }
    }
    s.views.push_back({SE3(SO3(), o), RangeImage(cfg.image, sweep), static_cast<double>(v)});
  }
  return s;
}

TEST(FreeSpaceFilter, RemovesTheCarThatLeftAndKeepsWhatStayed) {
  FreeSpaceConfig cfg;
  const Scene s = make_scene({0.0, 1.0, 2.0, 3.0, 4.0}, cfg);
  const std::vector<std::uint8_t> removed = free_space_removal(s.map, s.times, s.views, cfg);
  std::array<int, 4> total{};
  std::array<int, 4> gone{};
  int car_high = 0;
  int car_high_gone = 0;
  for (std::size_t i = 0; i < s.map.size(); ++i) {
    ++total[s.kind[i]];
    gone[s.kind[i]] += removed[i];
    if (s.kind[i] == kCar && s.map[i].z() >= kGroundZ + cfg.ground_clearance) {
      ++car_high;
      car_high_gone += removed[i];
    }
  }
  ASSERT_GT(total[kCar], 500);
  ASSERT_GT(total[kWall], 5000);
  ASSERT_GT(total[kParked], 500);
  // Nothing static goes; every car point above the ground clearance does: the other four
  // sweeps see the wall or the ground beyond each of them (front face and top alike).
  EXPECT_EQ(gone[kGround], 0);
  EXPECT_EQ(gone[kWall], 0);
  EXPECT_EQ(gone[kParked], 0);
  EXPECT_EQ(car_high_gone, car_high);
  EXPECT_GT(car_high, total[kCar] / 2);
}

TEST(FreeSpaceFilter, OnlyViewsWithinTheTimeOffsetVote) {
  // Sweeps at t = 0, 1, 2, 3, 4 s; the car is seen at t = 0. With max_time_offset 1.5 s the
  // views at 0 and 1 s vote (1 free: too few); with 2.5 s also the one at 2 s (2 free).
  FreeSpaceConfig cfg;
  const Scene s = make_scene({0.0, 1.0, 2.0, 3.0, 4.0}, cfg);
  const auto car_removed = [&](double offset) {
    FreeSpaceConfig c = cfg;
    c.max_time_offset = offset;
    const std::vector<std::uint8_t> removed = free_space_removal(s.map, s.times, s.views, c);
    int n = 0;
    for (std::size_t i = 0; i < s.map.size(); ++i) n += s.kind[i] == kCar && removed[i];
    return n;
  };
  EXPECT_EQ(car_removed(1.5), 0);
  EXPECT_GT(car_removed(2.5), 500);
  EXPECT_EQ(car_removed(2.5), car_removed(30.0));
}

TEST(FreeSpaceFilter, TheWindowKeepsGrazingRoofs) {
  // The parked car's roof, 0.2 m below the sensors, is seen at 0.8-1.5 deg: within one
  // 0.5-deg pixel the beams above the roof's far edge reach the wall. Alone, the pixel of a
  // roof point seen from another sensor position often holds only such a beam (a false free
  // vote); with the 3 x 3 window (the default) the roof's own returns are in it.
  FreeSpaceConfig cfg;
  ASSERT_EQ(cfg.window, 1);
  const Scene s = make_scene({0.0, 1.0, 2.0, 3.0, 4.0}, cfg);
  FreeSpaceConfig single = cfg;
  single.window = 0;
  const auto count_parked = [&](const std::vector<std::uint8_t>& removed) {
    int n = 0;
    for (std::size_t i = 0; i < s.map.size(); ++i) n += s.kind[i] == kParked && removed[i];
    return n;
  };
  EXPECT_GT(count_parked(free_space_removal(s.map, s.times, s.views, single)), 50);
  EXPECT_EQ(count_parked(free_space_removal(s.map, s.times, s.views, cfg)), 0);
}

TEST(FreeSpaceFilter, VotesOfAHandPickedPoint) {
  FreeSpaceConfig cfg;
  const Scene s = make_scene({0.0, 1.0, 2.0}, cfg);
  // The centre of the car's front face at x = 10, 0.8 m above the ground: the first sweep saw
  // it (occupied, range 10 m); the others saw the ground beyond it, 6-8 m farther (free).
  const FreeSpaceVotes v = free_space_votes(Vec3(10.0, 0.0, kGroundZ + 0.8), s.views, cfg);
  EXPECT_EQ(v.occupied, 1);
  EXPECT_EQ(v.free, 2);
  // A point on the wall is seen at its range by every sweep.
  const FreeSpaceVotes w = free_space_votes(Vec3(30.0, 3.0, 0.5), s.views, cfg);
  EXPECT_EQ(w.occupied, 3);
  EXPECT_EQ(w.free, 0);
  // Behind the wall: every sweep's return is nearer (occluded), no vote.
  const FreeSpaceVotes b = free_space_votes(Vec3(40.0, 3.0, 0.5), s.views, cfg);
  EXPECT_EQ(b.occupied + b.free, 0);
  // min_free: with 3 free votes required, the car (2 free votes) stays.
  FreeSpaceConfig strict = cfg;
  strict.min_free = 3;
  const std::vector<std::uint8_t> kept = free_space_removal(s.map, s.times, s.views, strict);
  for (std::size_t i = 0; i < s.map.size(); ++i) EXPECT_EQ(kept[i], 0) << i;
}

TEST(FreeSpaceFilter, GroundGridIsTheSmallestPercentileOfTheNeighbourCells) {
  // Cell (0, 0) holds z = 0, 1, ..., 9 (5th percentile: index round(0.05 * 9) = 0 -> 0);
  // cell (1, 0) holds z = 5 and 7 (-> 5); cell (3, 0) holds 2. With the 3x3 minimum: (0, 0)
  // and (1, 0) -> 0, (2, 0) (empty, neighbours (1, 0) and (3, 0)) -> 2, (3, 0) -> 2,
  // (5, 0) -> +inf.
  std::vector<Vec3> pts;
  for (int i = 0; i < 10; ++i) pts.emplace_back(0.5, 0.5, i);
  pts.emplace_back(1.5, 0.2, 5.0);
  pts.emplace_back(1.5, 0.7, 7.0);
  pts.emplace_back(3.5, 0.5, 2.0);
  const GroundHeightGrid g(pts, 1.0, 0.05);
  EXPECT_DOUBLE_EQ(g.height(Vec3(0.1, 0.1, 0.0)), 0.0);
  EXPECT_DOUBLE_EQ(g.height(Vec3(1.9, 0.9, 0.0)), 0.0);
  EXPECT_DOUBLE_EQ(g.height(Vec3(2.5, 0.5, 0.0)), 2.0);
  EXPECT_DOUBLE_EQ(g.height(Vec3(3.5, 0.5, 0.0)), 2.0);
  EXPECT_TRUE(std::isinf(g.height(Vec3(5.5, 0.5, 0.0))));
  // The median of cell (0, 0): index round(0.5 * 9) = 5 -> 5, but its neighbour (1, 0) -> 5 too.
  const GroundHeightGrid m(pts, 1.0, 0.5);
  EXPECT_DOUBLE_EQ(m.height(Vec3(0.5, 0.5, 0.0)), 5.0);
  // Added in two parts (the online check): the same heights.
  GroundHeightGrid parts(1.0, 0.05);
  parts.add(std::span<const Vec3>(pts).first(5));
  EXPECT_DOUBLE_EQ(parts.height(Vec3(1.5, 0.5, 0.0)), 0.0);  // cell (0, 0) so far: z 0..4
  EXPECT_TRUE(std::isinf(parts.height(Vec3(3.5, 0.5, 0.0))));
  parts.add(std::span<const Vec3>(pts).subspan(5));
  for (const double x : {0.5, 1.5, 2.5, 3.5, 4.5}) EXPECT_DOUBLE_EQ(parts.height(Vec3(x, 0.5, 0.0)), g.height(Vec3(x, 0.5, 0.0)));
  EXPECT_THROW(GroundHeightGrid(0.0, 0.05), std::invalid_argument);
  EXPECT_THROW(GroundHeightGrid(1.0, 1.5), std::invalid_argument);
}

TEST(FreeSpaceFilter, SkipFlagsAndBadInput) {
  FreeSpaceConfig cfg;
  const Scene s = make_scene({0.0, 1.0, 2.0}, cfg);
  std::vector<std::uint8_t> skip(s.map.size(), 1);
  const std::vector<std::uint8_t> none = free_space_removal(s.map, s.times, s.views, cfg, skip);
  for (const std::uint8_t f : none) EXPECT_EQ(f, 0);
  EXPECT_THROW((void)free_space_removal(s.map, s.times, s.views, cfg, std::vector<std::uint8_t>(3, 0)), std::invalid_argument);
  EXPECT_THROW((void)free_space_removal(s.map, std::vector<double>(3, 0.0), s.views, cfg), std::invalid_argument);
  std::vector<double> nan_times = s.times;
  nan_times[7] = std::nan("");
  EXPECT_THROW((void)free_space_removal(s.map, nan_times, s.views, cfg), std::invalid_argument);
  std::vector<RangeView> reversed(s.views.rbegin(), s.views.rend());
  EXPECT_THROW((void)free_space_removal(s.map, s.times, reversed, cfg), std::invalid_argument);
  // No views: nothing removed; NaN points are left alone.
  std::vector<Vec3> pts = s.map;
  std::vector<double> ts = s.times;
  pts.emplace_back(std::nan(""), 0.0, 0.0);
  ts.push_back(0.0);
  EXPECT_EQ(free_space_removal(pts, ts, {}, cfg).size(), pts.size());
  const std::vector<std::uint8_t> with_nan = free_space_removal(pts, ts, s.views, cfg);
  EXPECT_EQ(with_nan.back(), 0);
  const auto bad = [&](auto edit, const char* field) {
    FreeSpaceConfig c;
    edit(c);
    try {
      (void)free_space_removal(s.map, s.times, s.views, c);
      ADD_FAILURE() << "accepted " << field;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  bad([](FreeSpaceConfig& c) { c.keyframe_step = 0; }, "keyframe_step");
  bad([](FreeSpaceConfig& c) { c.max_time_offset = 0.0; }, "max_time_offset");
  bad([](FreeSpaceConfig& c) { c.min_free = 0; }, "min_free");
  bad([](FreeSpaceConfig& c) { c.min_free_ratio = 1.5; }, "min_free_ratio");
  bad([](FreeSpaceConfig& c) { c.margin = std::nan(""); }, "margin");
  bad([](FreeSpaceConfig& c) { c.ground_cell = 0.0; }, "ground_cell");
  bad([](FreeSpaceConfig& c) { c.window = -1; }, "window");
  bad([](FreeSpaceConfig& c) { c.image.azimuth_step = -1.0; }, "azimuth_step");
}

}  // namespace
}  // namespace liotrack
